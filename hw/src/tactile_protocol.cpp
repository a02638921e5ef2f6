#include "fingerbench/hw/tactile_protocol.hpp"

#include <cmath>
#include <stdexcept>

#include "fingerbench/hw/puck_protocol.hpp"

namespace fingerbench::hw {
namespace {

// 12-bit cell k (0..4) of a FULL frame: the cells start at bit 4 of the 64-bit big-endian payload
// (after SSSS) and follow each other MSB-first.
constexpr int cell_shift(int k) { return 64 - 4 - 12 * (k + 1); }

std::uint64_t big_endian64(const CanFrame& f) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v = (v << 8) | f.data[i];
  return v;
}

template <class T>
Decoded<T> check_tactile_id(const CanFrame& frame, std::uint8_t group, std::uint8_t& puck) {
  const auto id = decode_id(frame.id);
  if (!id) return Decoded<T>::fail(id.error.code, id.error.detail);
  if (!id.value.group || id.value.to != group)
    return Decoded<T>::fail(DecodeErrc::WrongDestination,
                            group == kGroupTactFull ? "FULL tactile frame must go to group 9"
                                                    : "TOP10 tactile frame must go to group 8");
  core::Motor m{};
  if (!motor_of_puck(id.value.from, m))
    return Decoded<T>::fail(DecodeErrc::WrongSender, "tactile frame not from a hand puck 11..14");
  if (frame.dlc != 8) return Decoded<T>::fail(DecodeErrc::WrongDlc, "tactile frame needs 8 bytes");
  puck = id.value.from;
  return {};
}

}  // namespace

std::uint16_t tactile_kpa_to_raw(double kpa) {
  if (!(kpa > 0.0)) return 0;  // also NaN
  const double raw = std::round(kpa / kKpaPerNcm2 * kTactileRawPerNcm2);
  return raw >= kTactileRawMax ? kTactileRawMax : static_cast<std::uint16_t>(raw);
}

Decoded<TactileFullFrame> decode_tactile_full(const CanFrame& frame) {
  TactileFullFrame out;
  auto check = check_tactile_id<TactileFullFrame>(frame, kGroupTactFull, out.puck);
  if (!check) return check;
  out.seq = static_cast<std::uint8_t>(frame.data[0] >> 4);
  if (out.seq >= kFullFramesPerPad)
    return Decoded<TactileFullFrame>::fail(DecodeErrc::UnknownSequence,
                                           "FULL frame number (high nibble of byte 0) above 4");
  const std::uint64_t bits = big_endian64(frame);
  for (int k = 0; k < kCellsPerFullFrame; ++k)
    out.raw[static_cast<std::size_t>(k)] =
        static_cast<std::uint16_t>((bits >> cell_shift(k)) & 0xFFFU);
  // Frame 4's fifth cell is padding (RCPRG reads it into a 25th element; fact sheet 6.6): zero it.
  if (out.valid_cells() == 4) out.raw[4] = 0;
  return {out, {}};
}

CanFrame encode_tactile_full(const TactileFullFrame& f) {
  if (f.seq >= kFullFramesPerPad) throw std::out_of_range("FULL frame number above 4");
  std::uint64_t bits = std::uint64_t{f.seq} << 60;
  for (int k = 0; k < f.valid_cells(); ++k) {
    const std::uint16_t raw = f.raw[static_cast<std::size_t>(k)];
    if (raw > kTactileRawMax) throw std::out_of_range("tactile cell above 4095");
    bits |= std::uint64_t{raw} << cell_shift(k);
  }
  CanFrame out;
  out.id = puck_to_group(f.puck, kGroupTactFull);
  out.dlc = 8;
  for (std::size_t i = 0; i < 8; ++i) out.data[i] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
  return out;
}

Decoded<TactileTop10> decode_tactile_top10(const CanFrame& frame) {
  TactileTop10 out;
  auto check = check_tactile_id<TactileTop10>(frame, kGroupTactTop10, out.puck);
  if (!check) return check;
  const std::uint32_t map =
      (std::uint32_t{frame.data[0]} << 16) | (std::uint32_t{frame.data[1]} << 8) | frame.data[2];
  int set_bits = 0;
  for (int b = 0; b < 24; ++b) set_bits += static_cast<int>((map >> b) & 1U);
  if (set_bits != 10)
    return Decoded<TactileTop10>::fail(DecodeErrc::OutOfRange,
                                       "TOP10 map must have exactly ten bits set");
  int value = 0;
  for (int cell = 0; cell < kCellsPerPad; ++cell) {
    if (((map >> (23 - cell)) & 1U) == 0) continue;
    const std::uint8_t byte = frame.data[static_cast<std::size_t>(3 + value / 2)];
    out.ncm2[static_cast<std::size_t>(cell)] =
        static_cast<std::uint8_t>(value % 2 == 0 ? byte >> 4 : byte & 0x0F);
    ++value;
  }
  return {out, {}};
}

void FullPadAssembler::add(const TactileFullFrame& f) {
  if (f.seq >= kFullFramesPerPad) return;
  const int first = kCellsPerFullFrame * f.seq;
  for (int k = 0; k < f.valid_cells(); ++k)
    raw_[static_cast<std::size_t>(first + k)] = f.raw[static_cast<std::size_t>(k)];
  received_.set(f.seq);
}

}  // namespace fingerbench::hw
