#pragma once
// The decision table and outcome that `fingerbench replay` and `fingerbench hw replay` print,
// as text or one JSON object per line (--json).
#include <cstddef>
#include <memory>

#include "fingerbench/core/events.hpp"
#include "fingerbench/io/replay.hpp"

namespace fingerbench::cli {

// Prints every decision as it is taken (text: a table with its header, printed at once).
std::unique_ptr<core::EventSink> make_event_printer(bool json);
// The outcome after the table: waypoint_count and log_frames as the replay counted them.
void print_replay_outcome(const io::ReplayResult& r, std::size_t waypoint_count,
                          std::size_t log_frames, bool json);

}  // namespace fingerbench::cli
