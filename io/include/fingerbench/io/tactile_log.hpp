#pragma once
// Recorded tactile frames as CSV, one row per frame:
//   time_s,seq,F1-inner[0],F1-inner[1],...,palm[23]
// `seq` is optional (absent: the row index from 0). The tactel columns are named PAD[i] in the
// layout's order and must be exactly those of a known layout, which identifies it: the paper's
// PPS RoboTouch set (162 tactels) or the BH8-280's own pads (96). Pressures are in kPa, finite and
// >= 0; time is in seconds and strictly increasing, as is seq. Errors name FILE:LINE:COLUMN.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fingerbench/core/tactile.hpp"

namespace fingerbench::io {

struct TactileLog {
  std::string layout_name;  // "pps_robotouch" or "bh8_280"
  core::TactileLayout layout;
  std::vector<core::TactileFrame> frames;
};

// The layouts a log can name, with the names used in messages and in TactileLog::layout_name.
std::vector<std::pair<std::string, core::TactileLayout>> known_tactile_layouts();
// The tactel column names of a layout: PAD[i] for every pad and tactel, in layout order.
std::vector<std::string> tactel_column_names(const core::TactileLayout& layout);

TactileLog parse_tactile_log(std::string_view text, std::string name = "<string>");
TactileLog read_tactile_log(const std::filesystem::path& path);
// Writes time_s and seq, then every tactel; numbers in their shortest exact form.
std::string format_tactile_log(const core::TactileLayout& layout,
                               const std::vector<core::TactileFrame>& frames);
void write_tactile_log(const std::filesystem::path& path, const core::TactileLayout& layout,
                       const std::vector<core::TactileFrame>& frames);

}  // namespace fingerbench::io
