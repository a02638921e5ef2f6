#include "cycle_decoder.hpp"

#include "fingerbench/core/tactile.hpp"
#include "fingerbench/hw/puck_protocol.hpp"

namespace fingerbench::hw::detail {
namespace {

constexpr int kPositionProp = 48;  // P: the same id for every firmware VERS >= 64

}  // namespace

void CycleDecoder::begin() {
  for (FullPadAssembler& p : pads_) p.reset();
}

CycleDecoder::Kind CycleDecoder::add(const CandumpRecord& r, DecodeError& error) {
  error = {};
  if (r.extended || r.rtr || r.error_frame) return Kind::Other;
  const auto id = decode_id(r.frame.id);
  if (!id) return Kind::Other;
  // The host's group GET P opens BarrettHand::read_cycle's window.
  if (id.value.group && id.value.from == kHostId && id.value.to == kHandGroup && r.frame.dlc == 1 &&
      r.frame.data[0] == kPositionProp)
    return Kind::HostReadStart;
  core::Motor motor{};
  if (!id.value.group || !motor_of_puck(id.value.from, motor)) return Kind::Other;
  const auto m = static_cast<std::size_t>(motor);
  if (id.value.to == kGroupPosition) {
    const auto p = decode_position_reply(r.frame);
    if (!p)
      error = p.error;
    else if (p.value.primary < min_[m] || p.value.primary > max_[m])
      error = {DecodeErrc::OutOfRange, "position outside the configured plausible range"};
    else
      positions_[m] = p.value.primary;
    return Kind::Position;
  }
  if (id.value.to == kGroupTactFull) {
    const auto t = decode_tactile_full(r.frame);
    if (!t)
      error = t.error;
    else
      pads_[m].add(t.value);
    return Kind::Tactile;
  }
  return Kind::Other;
}

void CycleDecoder::write_pads(const std::array<bool, core::kMotorCount>& which,
                              std::vector<double>& pressures_kpa) const {
  const core::TactileLayout& layout = core::TactileLayout::bh8_280();
  for (std::size_t m = 0; m < pads_.size(); ++m) {
    if (!which[m]) continue;
    const core::TactelRange range = layout.pad_range(m);
    for (std::size_t k = 0; k < range.end - range.begin; ++k)
      pressures_kpa[range.begin + k] = tactile_raw_to_kpa(pads_[m].raw()[k]);
  }
}

}  // namespace fingerbench::hw::detail
