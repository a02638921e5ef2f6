#pragma once
// Turning a candump log of a hardware run back into what the core needs to replay it offline,
// for a log without the host's marks (one taken with candump beside any host): the read cycles
// are found from the host's group GET P (BarrettHand::read_cycle's first frame); a cycle gives a
// tactile frame (mapped onto TactileLayout::bh8_280()) when every pad in use delivered all five
// FULL frames within it, else it is dropped and counted (pads are never stitched across cycles).
// A pad is in use when it completed in some cycle, so a stray frame of another pad is ignored.
// Frames before the first cycle (the start-up's) are not tactile frames. The position targets the
// host commanded (SET P to pucks 11..14, one waypoint per round of targets) include its squeezes
// and make_safe; a log with marks replays exactly instead (task_log_replay.hpp).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fingerbench/hw/candump.hpp"
#include "fingerbench/io/tactile_log.hpp"
#include "fingerbench/io/trajectory.hpp"

namespace fingerbench::hw {

struct DecodedCanLog {
  io::TactileLog tactile{"bh8_280", core::TactileLayout::bh8_280(), {}};
  io::Trajectory commanded;  // waypoints (counts, Motor order) as the host sent them
  std::vector<core::MotorCounts> positions;  // measured, one per tactile frame
  std::size_t frames = 0;
  std::size_t ignored = 0;            // frames that are neither hand replies nor SET P targets
  std::size_t cycles = 0;             // read cycles found
  std::size_t incomplete_cycles = 0;  // dropped: a pad in use missed a FULL frame
  std::size_t stray_frames = 0;       // FULL frames of pads not in use
  // "SOURCE:LINE:COLUMN: warning: ..." (a gap of more than 10 cycles between two cycles).
  std::vector<std::string> warnings;
};

// Throws CandumpError "SOURCE:LINE:COLUMN: 5A9#70...: unknown sequence number ..." for a hand
// frame that does not decode. `rate_hz` is the loop's rate (for the gap warning).
DecodedCanLog decode_can_log(std::span<const CandumpRecord> records, std::string_view source,
                             double rate_hz = 30.0);

// The warning for a gap between two read cycles longer than 10 periods, or empty.
std::string cycle_gap_warning(const CandumpRecord& previous, const CandumpRecord& next,
                              double rate_hz, std::string_view source);

}  // namespace fingerbench::hw
