#pragma once
// A minimal CSV reader for numeric tables (trajectories, tactile logs): comma-separated cells, no
// quoting, surrounding spaces ignored, blank lines and lines starting with '#' skipped. Every
// error names FILE:LINE:COLUMN (COLUMN = 1-based character position of the cell) and the column's
// header name.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fingerbench/io/files.hpp"

namespace fingerbench::io {

class CsvReader {
 public:
  // `name` is used in messages (usually the file path).
  CsvReader(std::string text, std::string name);

  // Reads the header row; throws when the file has none.
  const std::vector<std::string>& read_header();
  const std::vector<std::string>& header() const { return header_; }
  // Advances to the next data row; false at the end. A row whose cell count differs from the
  // header's is an error.
  bool next_row();

  int line() const { return line_no_; }
  std::size_t cell_count() const { return cells_.size(); }
  std::string_view cell(std::size_t i) const { return cells_[i].text; }
  double number(std::size_t i) const;  // finite
  std::int64_t integer(std::size_t i) const;

  // "FILE:LINE:COLUMN: column 'NAME': what" for cell i of the current row (or of the header).
  [[noreturn]] void fail_cell(std::size_t i, std::string_view what) const;
  // "FILE:LINE: what" for the current row.
  [[noreturn]] void fail_row(std::string_view what) const;
  const std::string& name() const { return name_; }

 private:
  struct Cell {
    std::string_view text;
    int column = 1;
  };
  bool next_line();  // splits the next non-blank, non-comment line into cells_

  std::string text_;
  std::string name_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
  int header_line_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::string> header_;
};

// Shortest text that reads back to exactly `v` (std::to_chars), for bit-exact round trips.
std::string format_number(double v);

}  // namespace fingerbench::io
