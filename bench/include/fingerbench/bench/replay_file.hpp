#pragma once
// replay.bin: a trial's 3-D replay (sim/replay.hpp) as one file, a JSON header and a float32
// array, so that a viewer maps the frames without parsing text:
//
//   bytes 0-7    "FBREPLAY"
//   bytes 8-11   format version, uint32 little-endian (kReplayFormatVersion)
//   bytes 12-15  N, the header's length in bytes, uint32 little-endian
//   16 .. 16+N   the header, UTF-8 JSON (below)
//   then         zero bytes up to a multiple of 4 from the file's start
//   then         frame_count * frame_size float32 little-endian, frame-major
//
// The header: rate_hz, frame_count, frame_size, channels [{name, offset, count}] (one frame's
// layout), phases (a frame's "phase" value indexes it), scene (bodies with their link boxes, pads
// with their tactel grids on their bodies, the object's primitives and inner masses, the table),
// events (every decision but advance, accept and skip: time_s, seq, waypoint, finger, action,
// reason, value, pressures_kpa) and trial (scenario, object, policy, seed, outcome, stop_finger,
// thresholds, timeline).
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

inline constexpr std::uint32_t kReplayFormatVersion = 1;

// The bytes of replay.bin for a trial recorded with TrialRequest::record_replay.
// Throws std::invalid_argument when the trial has no replay.
std::string encode_replay(const sim::TrialResult& result);

// One decision as JSON (time_s, seq, waypoint, finger, action, reason, pressures_kpa, value): the
// replay header's events and `replay --json`'s event lines.
nlohmann::json event_json(const core::Event& e);

struct ReplayFile {
  nlohmann::json header;
  std::string frames;  // the float32 array's bytes (frame_count * frame_size * 4)
};

// Reads and checks replay.bin (magic, version, header, array size). Throws io::FileError
// ("PATH: ...") naming what is wrong.
ReplayFile read_replay(const std::filesystem::path& path);

}  // namespace fingerbench::bench
