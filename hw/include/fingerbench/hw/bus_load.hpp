#pragma once
// CAN bus load arithmetic. A standard data frame costs 47 bits of overhead plus 8 per data byte
// (WAM manual p.46, fact sheet section 4); bit stuffing can add up to ~20 % more and is not
// counted, so real loads are somewhat higher than these figures.
#include <cstdint>

namespace fingerbench::hw {

inline constexpr double kBarrettBitrate = 1e6;  // bit/s
inline constexpr int kFrameOverheadBits = 47;

constexpr int frame_bits(int dlc) { return kFrameOverheadBits + 8 * dlc; }

// Frames and bits one loop cycle put on the bus (both directions).
struct CycleTraffic {
  std::uint32_t frames_sent = 0;
  std::uint32_t frames_received = 0;
  std::uint64_t bits = 0;
  void add(int dlc, bool sent) {
    (sent ? frames_sent : frames_received) += 1;
    bits += static_cast<std::uint64_t>(frame_bits(dlc));
  }
  std::uint32_t frames() const { return frames_sent + frames_received; }
  double bus_time_s(double bitrate = kBarrettBitrate) const {
    return static_cast<double>(bits) / bitrate;
  }
  // Share of the bus at `rate_hz` cycles per second.
  double share(double rate_hz, double bitrate = kBarrettBitrate) const {
    return static_cast<double>(bits) * rate_hz / bitrate;
  }
  // Highest cycle rate the bus could carry at `utilisation` (1.0 = every bit time used).
  double max_rate_hz(double utilisation = 1.0, double bitrate = kBarrettBitrate) const {
    return bits == 0 ? 0.0 : utilisation * bitrate / static_cast<double>(bits);
  }
};

// The traffic of one cycle of BarrettHand as planned: GET P to the group and 4 replies (6 bytes
// with the secondary encoder), GET TACT and 5 FULL frames per pad, 4 SET P and `mt_sets` SET MT.
CycleTraffic planned_cycle_traffic(int pads, bool secondary_encoder, int mt_sets);

}  // namespace fingerbench::hw
