#include "fingerbench/hw/puck_protocol.hpp"

#include <stdexcept>
#include <string>

namespace fingerbench::hw {
namespace {

constexpr std::uint32_t kGroupBit = 0x400;
constexpr std::uint32_t kFromMask = 0x3E0;
constexpr std::uint32_t kToMask = 0x01F;

void check_prop_id(int prop_id) {
  if (prop_id < 0 || prop_id > 127)
    throw std::invalid_argument("property id " + std::to_string(prop_id) + " outside 0..127");
}

bool from_hand_puck(std::uint8_t from) {
  return from >= kFirstHandPuck && from < kFirstHandPuck + core::kMotorCount;
}

}  // namespace

std::uint32_t encode_id(const CanId& id) {
  if (id.from > 31 || id.to > 31)
    throw std::invalid_argument("CAN id fields: from " + std::to_string(id.from) + ", to " +
                                std::to_string(id.to) + " must be 0..31");
  return (id.group ? kGroupBit : 0U) | (std::uint32_t{id.from} << 5) | id.to;
}

Decoded<CanId> decode_id(std::uint32_t raw) {
  if (raw > kCanSffMask)
    return Decoded<CanId>::fail(DecodeErrc::OutOfRange, "identifier above 0x7FF");
  CanId id;
  id.group = (raw & kGroupBit) != 0;
  id.from = static_cast<std::uint8_t>((raw & kFromMask) >> 5);
  id.to = static_cast<std::uint8_t>(raw & kToMask);
  return {id, {}};
}

std::uint32_t host_to_node(std::uint8_t to) { return encode_id({false, kHostId, to}); }
std::uint32_t host_to_group(std::uint8_t group) { return encode_id({true, kHostId, group}); }
std::uint32_t puck_to_group(std::uint8_t puck, std::uint8_t group) {
  return encode_id({true, puck, group});
}

std::uint8_t puck_of(core::Motor m) {
  return static_cast<std::uint8_t>(kFirstHandPuck + static_cast<std::uint8_t>(m));
}

bool motor_of_puck(std::uint8_t puck, core::Motor& out) {
  if (!from_hand_puck(puck)) return false;
  out = static_cast<core::Motor>(puck - kFirstHandPuck);
  return true;
}

CanFrame encode_get(std::uint32_t can_id, int prop_id) {
  check_prop_id(prop_id);
  CanFrame f;
  f.id = can_id & kCanSffMask;
  f.dlc = 1;
  f.data[0] = static_cast<std::uint8_t>(prop_id);
  return f;
}

CanFrame encode_set(std::uint32_t can_id, int prop_id, std::int32_t value, SetWidth width) {
  check_prop_id(prop_id);
  if (width == SetWidth::Bits16 && (value < -32768 || value > 65535))
    throw std::invalid_argument("SET property " + std::to_string(prop_id) + ": value " +
                                std::to_string(value) + " does not fit 16 bits");
  CanFrame f;
  f.id = can_id & kCanSffMask;
  f.dlc = width == SetWidth::Bits16 ? 4 : 6;
  f.data[0] = static_cast<std::uint8_t>(0x80 | prop_id);
  f.data[1] = 0;
  const auto u = static_cast<std::uint32_t>(value);
  for (int i = 0; i < f.dlc - 2; ++i)
    f.data[static_cast<std::size_t>(2 + i)] = static_cast<std::uint8_t>(u >> (8 * i));
  return f;
}

Decoded<PropertyMessage> decode_property(const CanFrame& frame) {
  using R = Decoded<PropertyMessage>;
  const auto id = decode_id(frame.id);
  if (!id) return R::fail(id.error.code, id.error.detail);
  PropertyMessage m;
  m.id = id.value;
  if (frame.dlc != 1 && frame.dlc != 4 && frame.dlc != 6)
    return R::fail(DecodeErrc::WrongDlc, "property message needs 1, 4 or 6 data bytes");
  m.is_set = (frame.data[0] & 0x80) != 0;
  m.prop_id = frame.data[0] & 0x7F;
  if (frame.dlc == 1) {
    if (m.is_set) return R::fail(DecodeErrc::WrongKind, "SET flag on a 1-byte GET");
    return {m, {}};
  }
  if (!m.is_set) return R::fail(DecodeErrc::WrongKind, "value without the SET/reply flag 0x80");
  // Byte 1 is 0 in every source; it is not checked so that a puck using it is not rejected.
  m.has_value = true;
  if (frame.dlc == 4) {
    const auto u = static_cast<std::uint16_t>(frame.data[2] | (frame.data[3] << 8));
    m.value = static_cast<std::int16_t>(u);
  } else {
    const std::uint32_t u = std::uint32_t{frame.data[2]} | (std::uint32_t{frame.data[3]} << 8) |
                            (std::uint32_t{frame.data[4]} << 16) |
                            (std::uint32_t{frame.data[5]} << 24);
    m.value = static_cast<std::int32_t>(u);
  }
  return {m, {}};
}

Decoded<PropertyMessage> decode_property_reply(const CanFrame& frame) {
  using R = Decoded<PropertyMessage>;
  auto m = decode_property(frame);
  if (!m) return m;
  if (!m.value.id.group || m.value.id.to != kGroupPropertyReply)
    return R::fail(DecodeErrc::WrongDestination, "property reply must go to group 6");
  if (m.value.id.from == kHostId)
    return R::fail(DecodeErrc::WrongSender, "property reply from the host id 0");
  if (!m.value.has_value) return R::fail(DecodeErrc::WrongKind, "GET where a reply was expected");
  return m;
}

void pack_position22(std::int32_t value, std::uint8_t flags, std::uint8_t* out3) {
  if (value < kPosition22Min || value > kPosition22Max)
    throw std::out_of_range("position " + std::to_string(value) + " does not fit 22 bits");
  const auto u = static_cast<std::uint32_t>(value) & 0x3FFFFF;
  out3[0] = static_cast<std::uint8_t>((flags & 0xC0) | ((u >> 16) & 0x3F));
  out3[1] = static_cast<std::uint8_t>(u >> 8);
  out3[2] = static_cast<std::uint8_t>(u);
}

std::int32_t unpack_position22(const std::uint8_t* in3) {
  const std::uint32_t u =
      (std::uint32_t{in3[0] & 0x3FU} << 16) | (std::uint32_t{in3[1]} << 8) | in3[2];
  // Sign-extend from bit 21.
  return (u & 0x200000U) != 0 ? static_cast<std::int32_t>(u) - (1 << 22)
                              : static_cast<std::int32_t>(u);
}

CanFrame encode_position_reply(const PositionReply& r) {
  CanFrame f;
  f.id = puck_to_group(r.puck, kGroupPosition);
  f.dlc = r.has_secondary ? 6 : 3;
  pack_position22(r.primary, r.flags, f.data.data());
  if (r.has_secondary) pack_position22(r.secondary, r.flags, f.data.data() + 3);
  return f;
}

Decoded<PositionReply> decode_position_reply(const CanFrame& frame) {
  using R = Decoded<PositionReply>;
  const auto id = decode_id(frame.id);
  if (!id) return R::fail(id.error.code, id.error.detail);
  if (!id.value.group || id.value.to != kGroupPosition)
    return R::fail(DecodeErrc::WrongDestination, "position reply must go to group 3");
  if (!from_hand_puck(id.value.from))
    return R::fail(DecodeErrc::WrongSender, "position reply not from a hand puck 11..14");
  if (frame.dlc != 3 && frame.dlc != 6)
    return R::fail(DecodeErrc::WrongDlc, "position reply needs 3 or 6 data bytes");
  PositionReply r;
  r.puck = id.value.from;
  r.flags = frame.data[0] & 0xC0;
  r.primary = unpack_position22(frame.data.data());
  if (frame.dlc == 6) {
    r.has_secondary = true;
    r.secondary = unpack_position22(frame.data.data() + 3);
  }
  return {r, {}};
}

CanFrame encode_packed_torque(std::uint32_t can_id, int torque_prop_id, const PackedTorques& t) {
  check_prop_id(torque_prop_id);
  CanFrame f;
  f.id = can_id & kCanSffMask;
  f.dlc = 8;
  f.data[0] = static_cast<std::uint8_t>(0x80 | torque_prop_id);
  std::uint64_t bits = 0;  // 56 bits, slot 1 in the most significant 14
  for (const std::int32_t v : t) {
    const std::int32_t s = v > kPackedTorqueMax    ? kPackedTorqueMax
                           : v < -kPackedTorqueMax ? -kPackedTorqueMax
                                                   : v;
    bits = (bits << 14) | (static_cast<std::uint32_t>(s) & 0x3FFFU);
  }
  for (int i = 0; i < 7; ++i)
    f.data[static_cast<std::size_t>(1 + i)] = static_cast<std::uint8_t>(bits >> (8 * (6 - i)));
  return f;
}

Decoded<PackedTorques> decode_packed_torque(const CanFrame& frame, int torque_prop_id) {
  using R = Decoded<PackedTorques>;
  if (frame.dlc != 8) return R::fail(DecodeErrc::WrongDlc, "packed torque needs 8 data bytes");
  if (frame.data[0] != (0x80 | (torque_prop_id & 0x7F)))
    return R::fail(DecodeErrc::WrongKind, "byte 0 is not 0x80 | T");
  std::uint64_t bits = 0;
  for (int i = 1; i < 8; ++i) bits = (bits << 8) | frame.data[static_cast<std::size_t>(i)];
  PackedTorques t{};
  for (int slot = 0; slot < 4; ++slot) {
    const auto u = static_cast<std::uint32_t>((bits >> (14 * (3 - slot))) & 0x3FFFU);
    const std::int32_t v = (u & 0x2000U) != 0 ? static_cast<std::int32_t>(u) - (1 << 14)
                                              : static_cast<std::int32_t>(u);
    // -8192 is encodable but libbarrett never sends it (saturates at +-8191).
    if (v < -kPackedTorqueMax)
      return R::fail(DecodeErrc::OutOfRange, "torque -8192 outside the +-8191 range");
    t[static_cast<std::size_t>(slot)] = v;
  }
  return {t, {}};
}

}  // namespace fingerbench::hw
