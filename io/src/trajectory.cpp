#include "fingerbench/io/trajectory.hpp"

#include <array>
#include <limits>

#include "fingerbench/io/csv.hpp"
#include "fingerbench/io/files.hpp"

namespace fingerbench::io {
namespace {

constexpr std::array<std::string_view, core::kMotorCount> kColumns{"F1", "F2", "F3", "SPREAD"};

}  // namespace

Trajectory parse_trajectory(std::string_view text, std::string name) {
  CsvReader csv{std::string(text), std::move(name)};
  const std::vector<std::string>& header = csv.read_header();
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    if (i >= header.size() || header[i] != kColumns[i])
      throw FileError(csv.name() + ":" + std::to_string(csv.line()) +
                      ": trajectory header must be F1,F2,F3,SPREAD");
  }
  if (header.size() != kColumns.size())
    csv.fail_cell(kColumns.size(), "unexpected column (trajectory header must be F1,F2,F3,SPREAD)");
  Trajectory waypoints;
  while (csv.next_row()) {
    core::MotorCounts w{};
    for (std::size_t i = 0; i < kColumns.size(); ++i) {
      const std::int64_t v = csv.integer(i);
      if (v < std::numeric_limits<std::int32_t>::min() ||
          v > std::numeric_limits<std::int32_t>::max())
        csv.fail_cell(i, "count " + std::to_string(v) + " does not fit a 32-bit motor position");
      w[i] = static_cast<std::int32_t>(v);
    }
    waypoints.push_back(w);
  }
  return waypoints;
}

Trajectory read_trajectory(const std::filesystem::path& path) {
  return parse_trajectory(read_text_file(path), path.string());
}

std::string format_trajectory(std::span<const core::MotorCounts> waypoints) {
  std::string out = "F1,F2,F3,SPREAD\n";
  for (const core::MotorCounts& w : waypoints) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (i > 0) out += ',';
      out += std::to_string(w[i]);
    }
    out += '\n';
  }
  return out;
}

void write_trajectory(const std::filesystem::path& path,
                      std::span<const core::MotorCounts> waypoints) {
  write_text_file_atomically(path, format_trajectory(waypoints));
}

}  // namespace fingerbench::io
