// Tables for reports: Markdown and HTML, with HTML escaping.
#include "fingerbench/bench/tables.hpp"

#include <algorithm>

namespace fingerbench::bench {

std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows,
                           const std::vector<std::string>& text_columns) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) {
      std::string cell = c;
      std::replace(cell.begin(), cell.end(), '|', '/');
      s += " " + cell + " |";
    }
    return s + "\n";
  };
  // Text columns left, numbers right.
  std::string out = line(header) + "|";
  for (const auto& h : header)
    out += std::find(text_columns.begin(), text_columns.end(), h) != text_columns.end() ? " --- |"
                                                                                        : " ---: |";
  out += "\n";
  for (const auto& r : rows) out += line(r);
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows,
                       const std::vector<std::string>& text_columns) {
  std::vector<bool> text(header.size());
  for (std::size_t i = 0; i < header.size(); ++i)
    text[i] = std::find(text_columns.begin(), text_columns.end(), header[i]) != text_columns.end();
  auto open = [&](const char* tag, std::size_t column) {
    return std::string("<") + tag +
           (column < text.size() && text[column] ? " class=\"text\">" : ">");
  };
  std::string out = "<table>\n<thead><tr>";
  for (std::size_t i = 0; i < header.size(); ++i)
    out += open("th", i) + html_escape(header[i]) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    out += "<tr>";
    for (std::size_t i = 0; i < r.size(); ++i) out += open("td", i) + html_escape(r[i]) + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace fingerbench::bench
