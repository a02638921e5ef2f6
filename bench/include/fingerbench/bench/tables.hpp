#pragma once
// Tables for the reports (sweep report, validation report): Markdown and HTML.
#include <string>
#include <vector>

namespace fingerbench::bench {

// A Markdown table; the columns named in text_columns are left-aligned, the others right-aligned
// (numbers). '|' in a cell becomes '/'.
std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows,
                           const std::vector<std::string>& text_columns = {"policy", "object"});

std::string html_escape(const std::string& s);

// An HTML <table> with a header row; every cell is escaped. Cells of the columns named in
// text_columns get class="text" (for left alignment). A header of more than three words is
// kept to three lines by no-break spaces.
std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows,
                       const std::vector<std::string>& text_columns = {});

}  // namespace fingerbench::bench
