#pragma once
// Tactile puck frames (fact sheet section 3): FULL format (5 frames per pad, 12-bit cells,
// raw / 256 = N/cm^2) and TOP10, plus an assembler that collects the 5 FULL frames of one pad.
#include <array>
#include <bitset>
#include <cstdint>

#include "fingerbench/hw/can_bus.hpp"
#include "fingerbench/hw/decode_result.hpp"

namespace fingerbench::hw {

inline constexpr int kCellsPerPad = 24;
inline constexpr int kFullFramesPerPad = 5;
inline constexpr int kCellsPerFullFrame = 5;  // the last frame carries 4 valid cells
inline constexpr std::uint16_t kTactileRawMax = 4095;
inline constexpr double kTactileRawPerNcm2 = 256.0;
inline constexpr double kKpaPerNcm2 = 10.0;  // 1 N/cm^2 = 10 kPa

inline double tactile_raw_to_kpa(std::uint16_t raw) {
  return raw / kTactileRawPerNcm2 * kKpaPerNcm2;
}
// Nearest raw value (clamped to 0..4095) for a pressure; for emulators and tests.
std::uint16_t tactile_kpa_to_raw(double kpa);

struct TactileFullFrame {
  std::uint8_t puck = 0;
  std::uint8_t seq = 0;  // 0..4; first cell = 5 * seq
  std::array<std::uint16_t, kCellsPerFullFrame> raw{};
  int valid_cells() const { return seq == kFullFramesPerPad - 1 ? 4 : 5; }
};

// From puck 11..14 to group 9, DLC 8, SSSS in 0..4.
Decoded<TactileFullFrame> decode_tactile_full(const CanFrame& frame);
// Throws std::out_of_range for seq > 4 or raw > 4095. The unused fifth cell of frame 4 is sent 0.
CanFrame encode_tactile_full(const TactileFullFrame& f);

// TOP10: a 24-bit map (bytes 0..2) with exactly ten bits set and ten 4-bit values (bytes 3..7,
// high nibble first, integer N/cm^2) assigned to the set cells in ascending cell order.
// The bit order is disputed (fact sheet 6.6): OWD maps the MSB of byte 0 to cell 0, pyHand the
// LSB. We follow OWD, the only source that decodes all ten values; treat TOP10 as unverified.
struct TactileTop10 {
  std::uint8_t puck = 0;
  std::array<std::uint8_t, kCellsPerPad> ncm2{};  // 0 for cells not in the top ten
};
Decoded<TactileTop10> decode_tactile_top10(const CanFrame& frame);

// Collects the five FULL frames of one pad. A frame repeated before the pad completes replaces
// the earlier one (a newer reading).
class FullPadAssembler {
 public:
  void reset() { received_.reset(); }
  void add(const TactileFullFrame& f);
  bool complete() const { return received_.all(); }
  bool empty() const { return received_.none(); }
  const std::array<std::uint16_t, kCellsPerPad>& raw() const { return raw_; }

 private:
  std::array<std::uint16_t, kCellsPerPad> raw_{};
  std::bitset<kFullFramesPerPad> received_;
};

}  // namespace fingerbench::hw
