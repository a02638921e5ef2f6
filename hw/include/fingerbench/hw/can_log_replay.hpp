#pragma once
// Turning a candump log of a hardware run back into what the core needs to replay it offline:
// the tactile frames (FULL replies of pucks 11..14, assembled per pad, one hand frame per complete
// set of pads, mapped onto TactileLayout::bh8_280()) and the position targets the host commanded
// (SET P to pucks 11..14, one waypoint per round of targets). io::replay_log then runs a policy on
// them (fingerbench hw replay).
#include <span>
#include <string_view>

#include "fingerbench/hw/candump.hpp"
#include "fingerbench/io/tactile_log.hpp"
#include "fingerbench/io/trajectory.hpp"

namespace fingerbench::hw {

struct DecodedCanLog {
  io::TactileLog tactile{"bh8_280", core::TactileLayout::bh8_280(), {}};
  io::Trajectory commanded;  // waypoints (counts, Motor order) as the host sent them
  std::size_t frames = 0;
  std::size_t ignored = 0;  // frames that are neither tactile replies nor SET P targets
};

// Throws CandumpError "SOURCE:LINE: 5A9#70...: unknown sequence number ..." for a hand frame
// that does not decode.
DecodedCanLog decode_can_log(std::span<const CandumpRecord> records, std::string_view source);

}  // namespace fingerbench::hw
