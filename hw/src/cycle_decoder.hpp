#pragma once
// One read cycle of a candump log decoded as BarrettHand decodes it live: the group-3 position
// replies and the FULL frames of the four pucks; a pad counts only when all five of its FULL
// frames arrived within the cycle (nothing is stitched across cycles).
#include <array>
#include <cstddef>

#include "fingerbench/core/types.hpp"
#include "fingerbench/hw/candump.hpp"
#include "fingerbench/hw/decode_result.hpp"
#include "fingerbench/hw/tactile_protocol.hpp"

namespace fingerbench::hw::detail {

class CycleDecoder {
 public:
  enum class Kind : std::uint8_t { Other, Position, Tactile, HostReadStart };

  // Clears the pads (a new cycle).
  void begin();
  // Classifies and decodes one frame. A hand frame that does not decode is returned in `error`
  // (Kind Position/Tactile) and changes nothing; positions outside [min, max] likewise.
  Kind add(const CandumpRecord& r, DecodeError& error);
  bool pad_complete(std::size_t pad) const { return pads_[pad].complete(); }
  bool pad_touched(std::size_t pad) const { return !pads_[pad].empty(); }
  // Pressures of the complete pads into `pressures_kpa` (the bh8_280 layout: pad i = motor i).
  void write_pads(const std::array<bool, core::kMotorCount>& which,
                  std::vector<double>& pressures_kpa) const;
  // The last valid position of each motor (persisting across cycles, as the host's).
  const core::MotorCounts& positions() const { return positions_; }
  void set_position_range(const core::MotorCounts& min, const core::MotorCounts& max) {
    min_ = min;
    max_ = max;
  }

 private:
  std::array<FullPadAssembler, core::kMotorCount> pads_{};
  core::MotorCounts positions_{};
  core::MotorCounts min_{-(1 << 22), -(1 << 22), -(1 << 22), -(1 << 22)};
  core::MotorCounts max_{1 << 22, 1 << 22, 1 << 22, 1 << 22};
};

}  // namespace fingerbench::hw::detail
