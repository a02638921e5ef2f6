#include "fingerbench/hw/can_log_replay.hpp"

#include <array>
#include <cstdio>

#include "cycle_decoder.hpp"
#include "fingerbench/hw/puck_protocol.hpp"

namespace fingerbench::hw {
namespace {

constexpr int kPositionProp = 48;  // P: the same id for every firmware VERS >= 64
constexpr double kGapCycles = 10.0;

[[noreturn]] void fail(std::string_view source, const CandumpRecord& r, const DecodeError& e) {
  const std::size_t column = r.id_column;
  throw CandumpError(std::string(source) + ":" + std::to_string(r.line) + ":" +
                     std::to_string(column) + ": " + describe(e, r.frame));
}

bool is_set_p(const CandumpRecord& r, core::Motor& m) {
  if (r.extended || r.rtr || r.error_frame) return false;
  const auto id = decode_id(r.frame.id);
  return id && !id.value.group && id.value.from == kHostId && motor_of_puck(id.value.to, m) &&
         r.frame.dlc >= 4 && (r.frame.data[0] & 0x7F) == kPositionProp &&
         (r.frame.data[0] & 0x80) != 0;
}

// The cycles of the log: [begin, end) index ranges of records, each starting at a host GET P.
std::vector<std::pair<std::size_t, std::size_t>> find_cycles(
    std::span<const CandumpRecord> records) {
  std::vector<std::pair<std::size_t, std::size_t>> cycles;
  detail::CycleDecoder probe;
  DecodeError ignored{};
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (probe.add(records[i], ignored) != detail::CycleDecoder::Kind::HostReadStart) continue;
    if (!cycles.empty()) cycles.back().second = i;
    cycles.emplace_back(i, records.size());
  }
  return cycles;
}

}  // namespace

std::string cycle_gap_warning(const CandumpRecord& previous, const CandumpRecord& next,
                              double rate_hz, std::string_view source) {
  const double gap = next.time_s() - previous.time_s();
  if (!(gap > kGapCycles / rate_hz)) return {};
  char text[160];
  std::snprintf(text, sizeof text,
                ":%zu:2: warning: %.3f s since the read cycle at line %zu (%.0f cycles at %g Hz)",
                next.line, gap, previous.line, gap * rate_hz, rate_hz);
  return std::string(source) + text;
}

DecodedCanLog decode_can_log(std::span<const CandumpRecord> records, std::string_view source,
                             double rate_hz) {
  DecodedCanLog out;
  out.frames = records.size();
  const auto cycles = find_cycles(records);
  out.cycles = cycles.size();
  // Pass 1: the pads in use are those that complete within some cycle; every hand frame is
  // checked here, so a corrupt one is an error wherever it is.
  std::array<bool, core::kMotorCount> in_use{};
  {
    detail::CycleDecoder d;
    std::size_t next_cycle = 0;
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (next_cycle < cycles.size() && cycles[next_cycle].first == i) {
        d.begin();
        ++next_cycle;
      }
      DecodeError e{};
      const auto kind = d.add(records[i], e);
      if (kind == detail::CycleDecoder::Kind::Tactile && e.code != DecodeErrc::None)
        fail(source, records[i], e);
      if (next_cycle == 0) continue;  // start-up
      for (std::size_t m = 0; m < in_use.size(); ++m) in_use[m] = in_use[m] || d.pad_complete(m);
    }
  }
  // Pass 2: one tactile frame per complete cycle.
  detail::CycleDecoder d;
  double last_time = -1.0;
  for (std::size_t c = 0; c < cycles.size(); ++c) {
    const auto [begin, end] = cycles[c];
    if (c > 0) {
      std::string w =
          cycle_gap_warning(records[cycles[c - 1].first], records[begin], rate_hz, source);
      if (!w.empty()) out.warnings.push_back(std::move(w));
    }
    d.begin();
    for (std::size_t i = begin; i < end; ++i) {
      DecodeError e{};
      if (d.add(records[i], e) != detail::CycleDecoder::Kind::Tactile) continue;
      core::Motor m{};
      const auto id = decode_id(records[i].frame.id);
      if (id && motor_of_puck(id.value.from, m) && !in_use[static_cast<std::size_t>(m)])
        ++out.stray_frames;
    }
    bool complete = false;
    for (std::size_t m = 0; m < in_use.size(); ++m) {
      if (!in_use[m]) continue;
      complete = d.pad_complete(m);
      if (!complete) break;
    }
    if (!complete) {
      ++out.incomplete_cycles;
      continue;
    }
    core::TactileFrame frame(out.tactile.layout.tactel_count());
    d.write_pads(in_use, frame.pressures_kpa);
    // Frames must be strictly increasing in time: equal stamps (coarse clocks) are nudged.
    const double t = records[begin].time_s();
    frame.time_s = t > last_time ? t : last_time + 1e-6;
    last_time = frame.time_s;
    frame.seq = out.tactile.frames.size();
    out.tactile.frames.push_back(std::move(frame));
    out.positions.push_back(d.positions());
  }
  // The commanded targets, one waypoint per round of SET P.
  core::MotorCounts target{};
  std::array<bool, core::kMotorCount> target_set{};
  bool have_target = false;
  for (const CandumpRecord& r : records) {
    core::Motor m{};
    if (!is_set_p(r, m)) continue;
    const auto p = decode_property(r.frame);
    if (!p) fail(source, r, p.error);
    const auto i = static_cast<std::size_t>(m);
    if (target_set[i]) {  // a second target for the same motor starts the next waypoint
      out.commanded.push_back(target);
      target_set.fill(false);
    }
    target[i] = p.value.value;
    target_set[i] = true;
    have_target = true;
  }
  if (have_target) out.commanded.push_back(target);
  std::size_t hand_frames = 0;
  {
    detail::CycleDecoder probe;
    for (const CandumpRecord& r : records) {
      DecodeError e{};
      core::Motor m{};
      const auto kind = probe.add(r, e);
      if (kind == detail::CycleDecoder::Kind::Position ||
          kind == detail::CycleDecoder::Kind::Tactile || is_set_p(r, m))
        ++hand_frames;
    }
  }
  out.ignored = out.frames - hand_frames;
  return out;
}

}  // namespace fingerbench::hw
