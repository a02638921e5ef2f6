#include "fingerbench/io/csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

namespace fingerbench::io {
namespace {

std::string_view trim(std::string_view s, int& column) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
    ++column;
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

}  // namespace

CsvReader::CsvReader(std::string text, std::string name)
    : text_(std::move(text)), name_(std::move(name)) {}

bool CsvReader::next_line() {
  while (pos_ < text_.size()) {
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    const std::string_view line(text_.data() + pos_, end - pos_);
    pos_ = end + 1;
    ++line_no_;
    int ignored = 1;
    const std::string_view content = trim(line, ignored);
    if (content.empty() || content.front() == '#') continue;
    cells_.clear();
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::size_t stop = comma == std::string_view::npos ? line.size() : comma;
      int column = static_cast<int>(start) + 1;
      const std::string_view cell = trim(line.substr(start, stop - start), column);
      cells_.push_back({cell, column});
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return true;
  }
  return false;
}

const std::vector<std::string>& CsvReader::read_header() {
  if (!next_line()) throw FileError(name_ + ": empty file (expected a header row)");
  header_.clear();
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i].text.empty()) fail_cell(i, "empty column name in the header");
    header_.emplace_back(cells_[i].text);
  }
  header_line_ = line_no_;
  return header_;
}

bool CsvReader::next_row() {
  if (!next_line()) return false;
  if (cells_.size() != header_.size())
    fail_row("expected " + std::to_string(header_.size()) + " columns (as in the header), got " +
             std::to_string(cells_.size()));
  return true;
}

double CsvReader::number(std::size_t i) const {
  const std::string_view s = cell(i);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range)
    fail_cell(i, "number '" + std::string(s) + "' is out of range");
  if (ec != std::errc{} || end != s.data() + s.size() || s.empty())
    fail_cell(i, "expected a number, got '" + std::string(s) + "'");
  if (!std::isfinite(v)) fail_cell(i, "expected a finite number, got '" + std::string(s) + "'");
  return v;
}

std::int64_t CsvReader::integer(std::size_t i) const {
  const std::string_view s = cell(i);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range)
    fail_cell(i, "integer '" + std::string(s) + "' is out of range");
  if (ec != std::errc{} || end != s.data() + s.size() || s.empty())
    fail_cell(i, "expected an integer, got '" + std::string(s) + "'");
  return v;
}

void CsvReader::fail_cell(std::size_t i, std::string_view what) const {
  std::string msg =
      name_ + ":" + std::to_string(line_no_) + ":" + std::to_string(cells_[i].column) + ": ";
  if (line_no_ != header_line_ && i < header_.size()) msg += "column '" + header_[i] + "': ";
  msg += what;
  throw FileError(msg);
}

void CsvReader::fail_row(std::string_view what) const {
  throw FileError(name_ + ":" + std::to_string(line_no_) + ": " + std::string(what));
}

std::string format_number(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc{}) return "nan";  // cannot happen for a double in 32 characters
  return std::string(buf.data(), end);
}

}  // namespace fingerbench::io
