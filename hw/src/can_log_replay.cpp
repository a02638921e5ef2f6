#include "fingerbench/hw/can_log_replay.hpp"

#include <array>
#include <optional>

#include "fingerbench/hw/puck_protocol.hpp"
#include "fingerbench/hw/tactile_protocol.hpp"

namespace fingerbench::hw {
namespace {

constexpr int kPositionProp = 48;  // P: the same id for every firmware VERS >= 64

[[noreturn]] void fail(std::string_view source, const CandumpRecord& r, const DecodeError& e) {
  throw CandumpError(std::string(source) + ":" + std::to_string(r.line) + ": " +
                     describe(e, r.frame));
}

}  // namespace

DecodedCanLog decode_can_log(std::span<const CandumpRecord> records, std::string_view source) {
  DecodedCanLog out;
  // Pads that appear anywhere in the log are the ones a complete hand frame must contain.
  std::array<bool, 4> pad_present{};
  for (const CandumpRecord& r : records) {
    if (r.extended || r.rtr || r.error_frame) continue;
    const auto id = decode_id(r.frame.id);
    core::Motor m{};
    if (id && id.value.group && id.value.to == kGroupTactFull && motor_of_puck(id.value.from, m))
      pad_present[static_cast<std::size_t>(m)] = true;
  }
  std::array<FullPadAssembler, 4> pads{};
  core::MotorCounts target{};
  std::array<bool, 4> target_set{};
  bool have_target = false;
  const auto flush_target = [&] {
    if (have_target) out.commanded.push_back(target);
    target_set.fill(false);
    have_target = false;
  };
  double last_time = -1.0;
  for (const CandumpRecord& r : records) {
    ++out.frames;
    if (r.extended || r.rtr || r.error_frame) {
      ++out.ignored;
      continue;
    }
    const auto id = decode_id(r.frame.id);
    core::Motor m{};
    if (id && id.value.group && id.value.to == kGroupTactFull && motor_of_puck(id.value.from, m)) {
      const auto t = decode_tactile_full(r.frame);
      if (!t) fail(source, r, t.error);
      auto& pad = pads[static_cast<std::size_t>(m)];
      pad.add(t.value);
      bool all = true;
      for (std::size_t i = 0; i < pads.size(); ++i)
        if (pad_present[i] && !pads[i].complete()) all = false;
      if (!all) continue;
      core::TactileFrame frame(out.tactile.layout.tactel_count());
      for (std::size_t i = 0; i < pads.size(); ++i) {
        const core::TactelRange range = out.tactile.layout.pad_range(i);
        for (std::size_t k = 0; k < range.end - range.begin; ++k)
          frame.pressures_kpa[range.begin + k] = tactile_raw_to_kpa(pads[i].raw()[k]);
        pads[i].reset();
      }
      // Frames must be strictly increasing in time: equal stamps (coarse clocks) are nudged.
      frame.time_s = r.time_s() > last_time ? r.time_s() : last_time + 1e-6;
      last_time = frame.time_s;
      frame.seq = out.tactile.frames.size();
      out.tactile.frames.push_back(std::move(frame));
    } else if (id && !id.value.group && id.value.from == kHostId && motor_of_puck(id.value.to, m) &&
               r.frame.dlc >= 4 && (r.frame.data[0] & 0x7F) == kPositionProp &&
               (r.frame.data[0] & 0x80) != 0) {
      const auto p = decode_property(r.frame);
      if (!p) fail(source, r, p.error);
      const auto i = static_cast<std::size_t>(m);
      // A second target for the same motor starts the next waypoint.
      if (target_set[i]) flush_target();
      target[i] = p.value.value;
      target_set[i] = true;
      have_target = true;
    } else {
      ++out.ignored;
    }
  }
  flush_target();
  return out;
}

}  // namespace fingerbench::hw
