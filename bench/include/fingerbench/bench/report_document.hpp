#pragma once
// A report as a list of blocks (headings, paragraphs, tables, images, lists), rendered once as
// Markdown and once as HTML, so that both show the same content in the same order. Paragraphs,
// captions and list items are Markdown inline text: `code` and **bold** are written as such in
// Markdown and become <code> and <b> in HTML (never shown literally).
#include <string>
#include <vector>

namespace fingerbench::bench {

struct ReportBlock {
  enum class Kind { Section, Subsection, Paragraph, Table, Image, Bullets };
  Kind kind = Kind::Paragraph;
  std::string text;     // heading, paragraph, or an image's title (its alt text)
  std::string file;     // Image: relative to the report
  std::string caption;  // Image, may be empty
  std::string link;     // Image: a page to open from its caption (relative to the report), or empty
  std::string link_text;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> text_columns;  // Table: columns aligned left
  std::vector<std::string> items;         // Bullets
};

struct ReportDocument {
  std::string title;
  std::vector<ReportBlock> blocks;

  void section(std::string heading);
  void subsection(std::string heading);
  void paragraph(std::string text);
  void table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows,
             std::vector<std::string> text_columns = {"policy", "object"});
  void image(std::string file, std::string alt, std::string caption = {}, std::string link = {},
             std::string link_text = {});
  void bullets(std::vector<std::string> items);
};

// Tables longer than this scroll inside a box of their own in HTML, their header kept in view.
inline constexpr std::size_t kLongTableRows = 20;

std::string render_markdown(const ReportDocument& doc);
// A standalone page: a contents list of the sections first; tables scroll sideways in a box of
// their own instead of widening the page, their cells never wrap; images shrink to the page.
std::string render_html(const ReportDocument& doc);

// Markdown inline text as HTML: escaped, `x` -> <code>x</code>, **x** -> <b>x</b>. An unpaired
// mark is kept as it is.
std::string markdown_inline_html(const std::string& text);

}  // namespace fingerbench::bench
