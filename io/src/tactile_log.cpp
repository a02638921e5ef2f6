#include "fingerbench/io/tactile_log.hpp"

#include <optional>

#include "fingerbench/io/csv.hpp"
#include "fingerbench/io/files.hpp"

namespace fingerbench::io {

std::vector<std::pair<std::string, core::TactileLayout>> known_tactile_layouts() {
  std::vector<std::pair<std::string, core::TactileLayout>> out;
  out.emplace_back("pps_robotouch", core::TactileLayout::pps_robotouch());
  out.emplace_back("bh8_280", core::TactileLayout::bh8_280());
  return out;
}

std::vector<std::string> tactel_column_names(const core::TactileLayout& layout) {
  std::vector<std::string> names;
  names.reserve(layout.tactel_count());
  for (const core::PadSpec& pad : layout.pads())
    for (int i = 0; i < pad.tactel_count(); ++i)
      names.push_back(pad.name + "[" + std::to_string(i) + "]");
  return names;
}

TactileLog parse_tactile_log(std::string_view text, std::string name) {
  CsvReader csv{std::string(text), std::move(name)};
  const std::vector<std::string>& header = csv.read_header();
  if (header.empty() || header[0] != "time_s")
    csv.fail_cell(0, "the first column of a tactile log must be 'time_s'");
  const bool has_seq = header.size() > 1 && header[1] == "seq";
  const std::size_t first_tactel = has_seq ? 2 : 1;
  const std::size_t tactels = header.size() - first_tactel;

  // The tactel count picks the candidate layout; every column name must then match it.
  std::optional<TactileLog> log;
  std::string counts;
  for (auto& [layout_name, layout] : known_tactile_layouts()) {
    counts += (counts.empty() ? "" : " or ") + std::to_string(layout.tactel_count()) + " (" +
              layout_name + ")";
    if (layout.tactel_count() == tactels && !log)
      log.emplace(TactileLog{layout_name, std::move(layout), {}});
  }
  if (!log)
    csv.fail_row("the header has " + std::to_string(tactels) +
                 " tactel columns; a tactile log needs " + counts);
  const std::vector<std::string> expected = tactel_column_names(log->layout);
  for (std::size_t i = 0; i < tactels; ++i) {
    if (header[first_tactel + i] != expected[i])
      csv.fail_cell(first_tactel + i, "expected column '" + expected[i] + "' of the " +
                                          log->layout_name + " layout, got '" +
                                          header[first_tactel + i] + "'");
  }

  while (csv.next_row()) {
    core::TactileFrame frame(tactels);
    frame.time_s = csv.number(0);
    if (has_seq) {
      const std::int64_t seq = csv.integer(1);
      if (seq < 0) csv.fail_cell(1, "seq must be >= 0");
      frame.seq = static_cast<std::uint64_t>(seq);
    } else {
      frame.seq = log->frames.size();
    }
    if (!log->frames.empty()) {
      const core::TactileFrame& prev = log->frames.back();
      if (!(frame.time_s > prev.time_s))
        csv.fail_cell(0,
                      "time_s must increase (previous frame: " + format_number(prev.time_s) + ")");
      if (has_seq && !(frame.seq > prev.seq))
        csv.fail_cell(1, "seq must increase (previous frame: " + std::to_string(prev.seq) + ")");
    }
    for (std::size_t i = 0; i < tactels; ++i) {
      const double p = csv.number(first_tactel + i);
      if (p < 0.0) csv.fail_cell(first_tactel + i, "pressure must be >= 0 kPa");
      frame.pressures_kpa[i] = p;
    }
    log->frames.push_back(std::move(frame));
  }
  return std::move(*log);
}

TactileLog read_tactile_log(const std::filesystem::path& path) {
  return parse_tactile_log(read_text_file(path), path.string());
}

std::string format_tactile_log(const core::TactileLayout& layout,
                               const std::vector<core::TactileFrame>& frames) {
  std::string out = "time_s,seq";
  for (const std::string& column : tactel_column_names(layout)) {
    out += ',';
    out += column;
  }
  out += '\n';
  for (const core::TactileFrame& f : frames) {
    if (f.pressures_kpa.size() != layout.tactel_count())
      throw std::invalid_argument("tactile log: a frame has " +
                                  std::to_string(f.pressures_kpa.size()) + " tactels, the layout " +
                                  std::to_string(layout.tactel_count()));
    out += format_number(f.time_s);
    out += ',';
    out += std::to_string(f.seq);
    for (const double p : f.pressures_kpa) {
      out += ',';
      out += format_number(p);
    }
    out += '\n';
  }
  return out;
}

void write_tactile_log(const std::filesystem::path& path, const core::TactileLayout& layout,
                       const std::vector<core::TactileFrame>& frames) {
  write_text_file_atomically(path, format_tactile_log(layout, frames));
}

}  // namespace fingerbench::io
