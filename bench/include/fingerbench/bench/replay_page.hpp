#pragma once
// The replay page: one self-contained HTML file that draws a trial's replay.bin
// (replay_file.hpp) in a browser from file://, offline. It inlines three.js and its
// OrbitControls from Debian's libjs-three, the viewer (results/viewer/replay.js and .html) and
// the replay itself (header as JSON, frames as base64).
#include <filesystem>
#include <string>

#include "fingerbench/bench/replay_file.hpp"

namespace fingerbench::bench {

// Where three.min.js and examples/js/controls/OrbitControls.js are: $FINGERBENCH_THREE_DIR if
// set, else the directory CMake found at configure time (libjs-three's
// /usr/share/javascript/three).
std::filesystem::path three_js_dir();
// results/viewer under $FINGERBENCH_DATA_DIR if set, else under the source tree.
std::filesystem::path viewer_assets_dir();

// The page's HTML for one replay. Throws io::FileError naming a missing asset (with the package
// that provides it).
std::string replay_page_html(const ReplayFile& replay);

// Reads DIR/replay.bin and writes the page to `out` atomically (default DIR/replay.html).
// Returns the path written.
std::filesystem::path write_replay_page(const std::filesystem::path& trial_dir,
                                        const std::filesystem::path& out = {});

// The report's hook (report_figures.cpp): for a chosen trial's folder holding a replay.bin, writes
// its replay.html and returns the caption's sentence pointing to it; "" when the trial has no
// replay, or the page could not be written (the sentence then says why).
std::string write_figure_replay(const std::filesystem::path& trial_dir);

}  // namespace fingerbench::bench
