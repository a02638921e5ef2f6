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

namespace {

// A header of more than three words in three unbreakable groups (no-break spaces inside a
// group), as even as their lengths allow: however narrow its column, it wraps over three lines
// at most.
std::string in_three_lines(const std::string& text) {
  std::vector<std::string> words;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find(' ', start), text.size());
    if (end > start) words.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  const std::size_t n = words.size();
  if (n <= 3) return text;
  auto length = [&](std::size_t from, std::size_t to) {  // words [from, to) joined
    std::size_t l = to - from - 1;
    for (std::size_t i = from; i < to; ++i) l += words[i].size();
    return l;
  };
  std::size_t best_i = 1, best_j = 2, best = text.size();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const std::size_t longest = std::max({length(0, i), length(i, j), length(j, n)});
      if (longest < best) {
        best = longest;
        best_i = i;
        best_j = j;
      }
    }
  }
  std::string out;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) out += k == best_i || k == best_j ? " " : "\u00a0";
    out += words[k];
  }
  return out;
}

}  // namespace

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
    out += open("th", i) + html_escape(in_three_lines(header[i])) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    out += "<tr>";
    for (std::size_t i = 0; i < r.size(); ++i) out += open("td", i) + html_escape(r[i]) + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace fingerbench::bench
