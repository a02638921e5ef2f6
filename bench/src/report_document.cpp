#include "fingerbench/bench/report_document.hpp"

#include <cctype>
#include <set>
#include <sstream>

#include "fingerbench/bench/tables.hpp"

namespace fingerbench::bench {
namespace {

using Kind = ReportBlock::Kind;

ReportBlock block(Kind kind, std::string text) {
  ReportBlock b;
  b.kind = kind;
  b.text = std::move(text);
  return b;
}

// Wide tables scroll sideways within the page; the cells stay on one line (an interval never
// wraps), headers wrap between words. Images shrink with the page, never beyond it.
constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:1320px;margin:2em auto;padding:0 1em;color:#222;"
    "line-height:1.35}\n"
    "p,li,figcaption{overflow-wrap:break-word}\ncode{overflow-wrap:anywhere}\n"
    "nav ul{columns:2;padding-left:1.2em}\n"
    ".table-scroll{overflow-x:auto;max-width:100%;margin:1em 0}\n"
    ".table-scroll.long{max-height:36em;overflow-y:auto}\n"
    ".table-scroll.long thead th{position:sticky;top:0}\n"
    "table{border-collapse:collapse;font-size:90%}\n"
    "th,td{border:1px solid #ccc;padding:3px 8px;text-align:right}\n"
    "td{white-space:nowrap}\nth{background:#eee;vertical-align:bottom;min-width:3em}\n"
    "th.text,td.text{text-align:left}\n"
    "figure{margin:1em 0}\nimg{max-width:100%;height:auto;border:1px solid #ddd}\n"
    "figcaption{font-size:90%;color:#444;max-width:60em}\n";

std::string slug(const std::string& heading, std::set<std::string>& used) {
  std::string s;
  for (const char c : heading) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) != 0) {
      s += static_cast<char>(std::tolower(u));
    } else if (!s.empty() && s.back() != '-') {
      s += '-';
    }
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  if (s.empty()) s = "section";
  std::string id = s;
  for (int k = 2; !used.insert(id).second; ++k) id = s + "-" + std::to_string(k);
  return id;
}

}  // namespace

void ReportDocument::section(std::string heading) {
  blocks.push_back(block(Kind::Section, std::move(heading)));
}
void ReportDocument::subsection(std::string heading) {
  blocks.push_back(block(Kind::Subsection, std::move(heading)));
}
void ReportDocument::paragraph(std::string text) {
  blocks.push_back(block(Kind::Paragraph, std::move(text)));
}
void ReportDocument::table(std::vector<std::string> header,
                           std::vector<std::vector<std::string>> rows,
                           std::vector<std::string> text_columns) {
  ReportBlock b = block(Kind::Table, {});
  b.header = std::move(header);
  b.rows = std::move(rows);
  b.text_columns = std::move(text_columns);
  blocks.push_back(std::move(b));
}
void ReportDocument::image(std::string file, std::string alt, std::string caption, std::string link,
                           std::string link_text) {
  ReportBlock b = block(Kind::Image, std::move(alt));
  b.file = std::move(file);
  b.caption = std::move(caption);
  b.link = std::move(link);
  b.link_text = std::move(link_text);
  blocks.push_back(std::move(b));
}
void ReportDocument::bullets(std::vector<std::string> items) {
  ReportBlock b = block(Kind::Bullets, {});
  b.items = std::move(items);
  blocks.push_back(std::move(b));
}

std::string markdown_inline_html(const std::string& text) {
  std::string out;
  bool code = false, bold = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '`' && (code || text.find('`', i + 1) != std::string::npos)) {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && c == '*' && i + 1 < text.size() && text[i + 1] == '*' &&
               (bold || text.find("**", i + 2) != std::string::npos)) {
      out += bold ? "</b>" : "<b>";
      bold = !bold;
      ++i;
    } else {
      out += html_escape(std::string(1, c));
    }
  }
  return out;
}

std::string render_markdown(const ReportDocument& doc) {
  std::ostringstream out;
  out << "# " << doc.title << "\n";
  for (const auto& b : doc.blocks) {
    switch (b.kind) {
      case Kind::Section:
        out << "\n## " << b.text << "\n";
        break;
      case Kind::Subsection:
        out << "\n### " << b.text << "\n";
        break;
      case Kind::Paragraph:
        out << "\n" << b.text << "\n";
        break;
      case Kind::Table:
        out << "\n" << markdown_table(b.header, b.rows, b.text_columns);
        break;
      case Kind::Image:
        out << "\n![" << b.text << "](" << b.file << ")\n";
        if (!b.caption.empty()) out << "\n" << b.caption << "\n";
        if (!b.link.empty()) out << "\n[" << b.link_text << "](" << b.link << ")\n";
        break;
      case Kind::Bullets:
        out << "\n";
        for (const auto& item : b.items) out << "* " << item << "\n";
        break;
    }
  }
  return out.str();
}

std::string render_html(const ReportDocument& doc) {
  std::set<std::string> used;
  std::vector<std::string> ids;  // one per section, in order
  for (const auto& b : doc.blocks)
    if (b.kind == Kind::Section) ids.push_back(slug(b.text, used));

  std::ostringstream out;
  const auto title = html_escape(doc.title);
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
      << title << "</title>\n<style>\n"
      << kStyle << "</style>\n</head>\n<body>\n<h1>" << title << "</h1>\n";
  if (!ids.empty()) {
    out << "<nav>\n<ul>\n";
    std::size_t k = 0;
    for (const auto& b : doc.blocks) {
      if (b.kind != Kind::Section) continue;
      out << "<li><a href=\"#" << ids[k++] << "\">" << markdown_inline_html(b.text)
          << "</a></li>\n";
    }
    out << "</ul>\n</nav>\n";
  }
  std::size_t section = 0;
  for (const auto& b : doc.blocks) {
    switch (b.kind) {
      case Kind::Section:
        out << "<h2 id=\"" << ids[section++] << "\">" << markdown_inline_html(b.text) << "</h2>\n";
        break;
      case Kind::Subsection:
        out << "<h3>" << markdown_inline_html(b.text) << "</h3>\n";
        break;
      case Kind::Paragraph:
        out << "<p>" << markdown_inline_html(b.text) << "</p>\n";
        break;
      case Kind::Table:
        out << "<div class=\"table-scroll" << (b.rows.size() > kLongTableRows ? " long" : "")
            << "\">\n"
            << html_table(b.header, b.rows, b.text_columns) << "</div>\n";
        break;
      case Kind::Image:
        out << "<figure><img src=\"" << html_escape(b.file) << "\" alt=\"" << html_escape(b.text)
            << "\">";
        if (!b.caption.empty() || !b.link.empty()) {
          out << "<figcaption>" << markdown_inline_html(b.caption);
          if (!b.link.empty()) {
            out << (b.caption.empty() ? "" : " ") << "<a href=\"" << html_escape(b.link) << "\">"
                << html_escape(b.link_text) << "</a>";
          }
          out << "</figcaption>";
        }
        out << "</figure>\n";
        break;
      case Kind::Bullets:
        out << "<ul>\n";
        for (const auto& item : b.items) out << "<li>" << markdown_inline_html(item) << "</li>\n";
        out << "</ul>\n";
        break;
    }
  }
  out << "</body>\n</html>\n";
  return out.str();
}

}  // namespace fingerbench::bench
