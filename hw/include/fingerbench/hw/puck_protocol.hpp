#pragma once
// The Barrett Puck CAN protocol as pure functions (no I/O): identifiers, property GET/SET,
// group-3 packed positions, packed torque. Fact sheet shared/reference/barrett-hand.md section 2.
#include <array>
#include <cstdint>

#include "fingerbench/core/types.hpp"
#include "fingerbench/hw/can_bus.hpp"
#include "fingerbench/hw/decode_result.hpp"

namespace fingerbench::hw {

// ---- identifiers: [G FFFFF TTTTT] (bit 10 .. bit 0) ----
inline constexpr std::uint8_t kHostId = 0;
inline constexpr std::uint8_t kFirstHandPuck = 11;  // F1 = 11, F2 = 12, F3 = 13, spread = 14
inline constexpr std::uint8_t kHandGroup = 5;       // host -> all four hand pucks (0x405)
inline constexpr std::uint8_t kGroupEveryone = 0;
inline constexpr std::uint8_t kGroupPosition = 3;       // P replies
inline constexpr std::uint8_t kGroupPropertyReply = 6;  // GET replies
inline constexpr std::uint8_t kGroupJointPosition = 7;  // secondary position (per libbarrett)
inline constexpr std::uint8_t kGroupTactTop10 = 8;
inline constexpr std::uint8_t kGroupTactFull = 9;

struct CanId {
  bool group = false;     // G: destination is a group
  std::uint8_t from = 0;  // 0..31
  std::uint8_t to = 0;    // node id (G = 0) or group (G = 1), 0..31
  friend bool operator==(const CanId&, const CanId&) = default;
};

// Throws std::invalid_argument when from or to exceed 5 bits.
std::uint32_t encode_id(const CanId& id);
// Every 11-bit value is a valid identifier; ids above 0x7FF are an error.
Decoded<CanId> decode_id(std::uint32_t raw);
// host -> node `to` (e.g. 0x00B for F1); host -> group (e.g. 0x405).
std::uint32_t host_to_node(std::uint8_t to);
std::uint32_t host_to_group(std::uint8_t group);
// What a puck sends to a group (e.g. 0x583 = puck 12 -> group 3).
std::uint32_t puck_to_group(std::uint8_t puck, std::uint8_t group);

std::uint8_t puck_of(core::Motor m);
// Motor of a hand puck 11..14; false when `puck` is not a hand puck.
bool motor_of_puck(std::uint8_t puck, core::Motor& out);

// ---- properties ----
// Payload width of a SET: DLC 4 carries 16 bits (manual, pyHand), DLC 6 carries 32 (libbarrett
// always sends 6). Both are accepted by pucks (fact sheet section 6.10).
enum class SetWidth : std::uint8_t { Bits16, Bits32 };

// GET: DLC 1, [0 ppppppp]. Throws std::invalid_argument for prop_id outside 0..127.
CanFrame encode_get(std::uint32_t can_id, int prop_id);
// SET: [1 ppppppp] 00 value little-endian. Throws std::invalid_argument when the value does not
// fit the width (16-bit: -32768..65535) or prop_id is outside 0..127.
CanFrame encode_set(std::uint32_t can_id, int prop_id, std::int32_t value, SetWidth width);

struct PropertyMessage {
  CanId id;
  int prop_id = 0;
  bool is_set = false;     // bit 7 of byte 0 (replies carry the SET layout, so they have it too)
  bool has_value = false;  // DLC 4 or 6
  std::int32_t value = 0;  // sign-extended from bit 15 (DLC 4) or bit 31 (DLC 6)
};
// Any property frame: DLC 1 (GET), 4 or 6 (SET / reply). Other lengths are errors.
Decoded<PropertyMessage> decode_property(const CanFrame& frame);
// A reply to a GET as a puck sends it: group 6, from a puck (1..31), with a value.
Decoded<PropertyMessage> decode_property_reply(const CanFrame& frame);

// ---- group-3 positions: 22-bit two's complement, [f f m5..m0] [mid] [low] ----
inline constexpr std::int32_t kPosition22Min = -(1 << 21);
inline constexpr std::int32_t kPosition22Max = (1 << 21) - 1;

struct PositionReply {
  std::uint8_t puck = 0;
  std::int32_t primary = 0;    // motor encoder counts
  bool has_secondary = false;  // DLC 6
  std::int32_t secondary = 0;  // worm-shaft (joint) encoder counts
  std::uint8_t flags = 0;      // bits 7-6 of byte 0 of the primary value
};
// Writes 3 bytes; `flags` goes to bits 7-6 (real pucks set bit 7). Throws std::out_of_range when
// the value does not fit 22 bits.
void pack_position22(std::int32_t value, std::uint8_t flags, std::uint8_t* out3);
// Reads 3 bytes, ignoring bits 7-6 of the first (fact sheet section 6.4: masking is the safe
// reading) and sign-extending from bit 21 (6.5: libbarrett/OWD, not RCPRG's 0x3FFFFF - p).
std::int32_t unpack_position22(const std::uint8_t* in3);
CanFrame encode_position_reply(const PositionReply& r);
Decoded<PositionReply> decode_position_reply(const CanFrame& frame);

// ---- packed torque: byte 0 = 0x80 | T, then four 14-bit values MSB-first ----
inline constexpr std::int32_t kPackedTorqueMax = 8191;
using PackedTorques = std::array<std::int32_t, 4>;  // slot PIDX 1..4 -> index 0..3
// Saturates each value to +-8191 (as libbarrett does).
CanFrame encode_packed_torque(std::uint32_t can_id, int torque_prop_id, const PackedTorques& t);
Decoded<PackedTorques> decode_packed_torque(const CanFrame& frame, int torque_prop_id);

}  // namespace fingerbench::hw
