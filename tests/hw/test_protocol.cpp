// Puck protocol vectors worked out by hand from shared/reference/barrett-hand.md section 2-3.
// Each expectation says how its bytes follow from the fact sheet, not from the implementation.
#include <gtest/gtest.h>

#include "fingerbench/hw/property_table.hpp"
#include "fingerbench/hw/puck_protocol.hpp"
#include "fingerbench/hw/tactile_protocol.hpp"

namespace fingerbench::hw {
namespace {

CanFrame frame_of(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  return make_frame(id, bytes);
}

TEST(PuckIds, LayoutGFromTo) {
  // host -> F1 (11): G=0, FROM=0, TO=11 -> 0x00B.
  EXPECT_EQ(host_to_node(11), 0x00Bu);
  // host -> hand group 5: 0x400 | 5 = 0x405.
  EXPECT_EQ(host_to_group(kHandGroup), 0x405u);
  // F2 (12) -> group 3: 0x400 | 12<<5 (0x180) | 3 = 0x583.
  EXPECT_EQ(puck_to_group(12, kGroupPosition), 0x583u);
  // spread (14) -> group 9: 0x400 | 0x1C0 | 9 = 0x5C9 (palm pad).
  EXPECT_EQ(puck_to_group(14, kGroupTactFull), 0x5C9u);
  const auto id = decode_id(0x5A6);  // 101 1010 0110: G=1, FROM=01101=13, TO=00110=6
  ASSERT_TRUE(id);
  EXPECT_TRUE(id.value.group);
  EXPECT_EQ(id.value.from, 13);
  EXPECT_EQ(id.value.to, 6);
  EXPECT_FALSE(decode_id(0x800));
  EXPECT_THROW(encode_id({false, 32, 0}), std::invalid_argument);
}

TEST(PuckProperties, WakePuck11) {
  // SET STAT(5) = 2, 16-bit: byte0 = 0x80|5 = 0x85, byte1 = 0, value LE 02 00 -> 00B#85000200.
  EXPECT_EQ(encode_set(host_to_node(11), 5, 2, SetWidth::Bits16),
            frame_of(0x00B, {0x85, 0x00, 0x02, 0x00}));
}

TEST(PuckProperties, HiToF1) {
  // SET CMD(29) = HI(13), 32-bit as libbarrett: 0x80|29 = 0x9D, 00, 0D 00 00 00.
  EXPECT_EQ(encode_set(host_to_node(11), 29, cmd::kHi, SetWidth::Bits32),
            frame_of(0x00B, {0x9D, 0x00, 0x0D, 0x00, 0x00, 0x00}));
}

TEST(PuckProperties, GetPFromHand) {
  // GET P(48 = 0x30) to group 5: one byte, bit 7 clear -> 405#30.
  EXPECT_EQ(encode_get(host_to_group(kHandGroup), 48), frame_of(0x405, {0x30}));
}

TEST(PuckProperties, FullTactileRequest) {
  // SET TACT(106 = 0x6A) = FULL(2), 32-bit: 0x80|0x6A = 0xEA -> 405#EA0002000000.
  EXPECT_EQ(encode_set(host_to_group(kHandGroup), 106, tact::kFull, SetWidth::Bits32),
            frame_of(0x405, {0xEA, 0x00, 0x02, 0x00, 0x00, 0x00}));
}

TEST(PuckProperties, ReplyModeFromF3) {
  // F3 (13) -> group 6 = 0x5A6; 0x88 = reply flag | MODE(8); value 3 (PID) LE.
  const auto r = decode_property_reply(frame_of(0x5A6, {0x88, 0x00, 0x03, 0x00}));
  ASSERT_TRUE(r) << describe(r.error, frame_of(0x5A6, {0x88, 0x00, 0x03, 0x00}));
  EXPECT_EQ(r.value.id.from, 13);
  EXPECT_EQ(r.value.prop_id, 8);
  EXPECT_EQ(r.value.value, mode::kPid);
}

TEST(PuckProperties, SignExtension) {
  // IVEL(73 = 0x49) = -75 as 16 bits: -75 = 0xFFB5 -> bytes B5 FF; reply byte0 0xC9.
  const auto a = decode_property_reply(frame_of(0x566, {0xC9, 0x00, 0xB5, 0xFF}));
  ASSERT_TRUE(a);
  EXPECT_EQ(a.value.value, -75);
  // Only bit 15 makes a 16-bit value negative: 0x7FFF stays positive.
  const auto b = decode_property_reply(frame_of(0x566, {0xC9, 0x00, 0xFF, 0x7F}));
  ASSERT_TRUE(b);
  EXPECT_EQ(b.value.value, 32767);
  // P(48) = -5 as 32 bits: 0xFFFFFFFB -> FB FF FF FF.
  const auto c = decode_property_reply(frame_of(0x566, {0xB0, 0x00, 0xFB, 0xFF, 0xFF, 0xFF}));
  ASSERT_TRUE(c);
  EXPECT_EQ(c.value.value, -5);
  // 200000 = 0x00030D40 -> 40 0D 03 00.
  EXPECT_EQ(encode_set(host_to_node(12), 48, 200000, SetWidth::Bits32),
            frame_of(0x00C, {0xB0, 0x00, 0x40, 0x0D, 0x03, 0x00}));
}

TEST(PuckProperties, RejectsNonsense) {
  EXPECT_EQ(decode_property(frame_of(0x566, {0x88, 0x00, 0x03})).error.code, DecodeErrc::WrongDlc);
  EXPECT_EQ(decode_property(frame_of(0x566, {})).error.code, DecodeErrc::WrongDlc);
  // A value without the 0x80 flag.
  EXPECT_EQ(decode_property(frame_of(0x566, {0x08, 0x00, 0x03, 0x00})).error.code,
            DecodeErrc::WrongKind);
  // A reply addressed to group 3 instead of 6.
  EXPECT_EQ(decode_property_reply(frame_of(0x563, {0x88, 0x00, 0x03, 0x00})).error.code,
            DecodeErrc::WrongDestination);
  // From the host (FROM = 0): 0x406.
  EXPECT_EQ(decode_property_reply(frame_of(0x406, {0x88, 0x00, 0x03, 0x00})).error.code,
            DecodeErrc::WrongSender);
  EXPECT_THROW(encode_set(0x00B, 43, 70000, SetWidth::Bits16), std::invalid_argument);
  EXPECT_THROW(encode_get(0x00B, 128), std::invalid_argument);
}

TEST(PuckPositions, F2ReplyWithSecondary) {
  // P = 100000 = 0x0186A0 -> 01 86 A0, bit 7 set by the puck -> 81 86 A0.
  // JP = 40000 = 0x009C40 -> 00 9C 40 -> 80 9C 40. 583#8186A0809C40.
  const CanFrame f = frame_of(0x583, {0x81, 0x86, 0xA0, 0x80, 0x9C, 0x40});
  const auto r = decode_position_reply(f);
  ASSERT_TRUE(r) << describe(r.error, f);
  EXPECT_EQ(r.value.puck, 12);
  EXPECT_EQ(r.value.primary, 100000);
  ASSERT_TRUE(r.value.has_secondary);
  EXPECT_EQ(r.value.secondary, 40000);
  EXPECT_EQ(r.value.flags, 0x80);
  EXPECT_EQ(encode_position_reply(r.value), f);
}

TEST(PuckPositions, Negative22Bit) {
  // -100000 + 2^22 = 4094304 = 0x3E7960; with bit 7 set: BE 79 60. F1 -> group 3 = 0x563.
  const auto a = decode_position_reply(frame_of(0x563, {0xBE, 0x79, 0x60}));
  ASSERT_TRUE(a);
  EXPECT_EQ(a.value.primary, -100000);
  EXPECT_FALSE(a.value.has_secondary);
  // -1 = 0x3FFFFF; both flag bits set must not change the value: FF FF FF.
  const auto b = decode_position_reply(frame_of(0x563, {0xFF, 0xFF, 0xFF}));
  ASSERT_TRUE(b);
  EXPECT_EQ(b.value.primary, -1);
  EXPECT_EQ(b.value.flags, 0xC0);
  // The extremes: 0x200000 = -2^21, 0x1FFFFF = 2^21 - 1.
  const std::uint8_t lo[3] = {0x20, 0x00, 0x00};
  const std::uint8_t hi[3] = {0x1F, 0xFF, 0xFF};
  EXPECT_EQ(unpack_position22(lo), -2097152);
  EXPECT_EQ(unpack_position22(hi), 2097151);
  std::uint8_t out[3];
  pack_position22(-100000, 0x80, out);
  EXPECT_EQ(out[0], 0xBE);
  EXPECT_EQ(out[1], 0x79);
  EXPECT_EQ(out[2], 0x60);
  EXPECT_THROW(pack_position22(2097152, 0, out), std::out_of_range);
}

TEST(PuckPositions, RejectsNonsense) {
  EXPECT_EQ(decode_position_reply(frame_of(0x583, {0x81, 0x86})).error.code, DecodeErrc::WrongDlc);
  // Puck 10 (the safety module) is not a hand puck: 0x400 | 10<<5 | 3 = 0x543.
  EXPECT_EQ(decode_position_reply(frame_of(0x543, {0x81, 0x86, 0xA0})).error.code,
            DecodeErrc::WrongSender);
  EXPECT_EQ(decode_position_reply(frame_of(0x586, {0x81, 0x86, 0xA0})).error.code,
            DecodeErrc::WrongDestination);
}

TEST(PackedTorque, HandBuiltFrame) {
  // Slots 1, -1, 8191, -8191 as 14 bits: 0x0001, 0x3FFF, 0x1FFF, 0x2001. MSB-first:
  // 00000000 00000111 11111111 11110111 11111111 11100000 00000001 -> 00 07 FF F7 FF E0 01,
  // after 0x80 | T(42) = 0xAA.
  const CanFrame expected = frame_of(0x405, {0xAA, 0x00, 0x07, 0xFF, 0xF7, 0xFF, 0xE0, 0x01});
  EXPECT_EQ(encode_packed_torque(0x405, 42, {1, -1, 8191, -8191}), expected);
  const auto d = decode_packed_torque(expected, 42);
  ASSERT_TRUE(d);
  EXPECT_EQ(d.value, (PackedTorques{1, -1, 8191, -8191}));
  // Saturation at +-8191, as libbarrett.
  EXPECT_EQ(encode_packed_torque(0x405, 42, {20000, -20000, 0, 0}),
            encode_packed_torque(0x405, 42, {8191, -8191, 0, 0}));
  EXPECT_EQ(decode_packed_torque(frame_of(0x405, {0xAA, 0}), 42).error.code, DecodeErrc::WrongDlc);
}

TEST(TactileFull, HandBuiltFrame) {
  // Puck 13 -> group 9 = 0x5A9. Frame 1 (cells 5..9) = 0x123 0x456 0x789 0xABC 0xDEF; nibbles
  // 1 | 1 2 3 | 4 5 6 | 7 8 9 | A B C | D E F -> 11 23 45 67 89 AB CD EF.
  const CanFrame f = frame_of(0x5A9, {0x11, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF});
  const auto d = decode_tactile_full(f);
  ASSERT_TRUE(d) << describe(d.error, f);
  EXPECT_EQ(d.value.puck, 13);
  EXPECT_EQ(d.value.seq, 1);
  EXPECT_EQ(d.value.raw, (std::array<std::uint16_t, 5>{0x123, 0x456, 0x789, 0xABC, 0xDEF}));
  EXPECT_EQ(encode_tactile_full(d.value), f);
  // 0x123 = 291 -> 291/256 N/cm^2 = 1.13671875 N/cm^2 = 11.3671875 kPa.
  EXPECT_DOUBLE_EQ(tactile_raw_to_kpa(0x123), 11.3671875);
  // Full scale 4095/256*10 = 159.9609375 kPa.
  EXPECT_DOUBLE_EQ(tactile_raw_to_kpa(4095), 159.9609375);
}

TEST(TactileFull, AssemblesPadAndIgnoresPadding) {
  FullPadAssembler pad;
  for (std::uint8_t seq = 0; seq < 5; ++seq) {
    EXPECT_FALSE(pad.complete());
    // Frame seq carries cells 5*seq..; value = cell index + 1, padding cell 24 = 0xFFF.
    std::uint64_t bits = std::uint64_t{seq} << 60;
    for (int k = 0; k < 5; ++k) {
      const int cell = 5 * seq + k;
      const std::uint64_t raw = cell < 24 ? static_cast<std::uint64_t>(cell + 1) : 0xFFF;
      bits |= raw << (48 - 12 * k);
    }
    CanFrame f;
    f.id = 0x569;  // F1 -> group 9
    f.dlc = 8;
    for (std::size_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
    const auto d = decode_tactile_full(f);
    ASSERT_TRUE(d);
    if (seq == 4) {
      EXPECT_EQ(d.value.raw[4], 0) << "padding cell must be dropped";
    }
    pad.add(d.value);
  }
  ASSERT_TRUE(pad.complete());
  for (int c = 0; c < 24; ++c) EXPECT_EQ(pad.raw()[static_cast<std::size_t>(c)], c + 1);
}

TEST(TactileFull, RejectsNonsense) {
  // Sequence 5 (high nibble of byte 0) does not exist.
  EXPECT_EQ(decode_tactile_full(frame_of(0x569, {0x50, 0, 0, 0, 0, 0, 0, 0})).error.code,
            DecodeErrc::UnknownSequence);
  EXPECT_EQ(decode_tactile_full(frame_of(0x569, {0x00, 0, 0, 0})).error.code, DecodeErrc::WrongDlc);
  // Puck 9 -> group 9 (0x400 | 9<<5 | 9 = 0x529) is not a hand puck.
  EXPECT_EQ(decode_tactile_full(frame_of(0x529, {0x00, 0, 0, 0, 0, 0, 0, 0})).error.code,
            DecodeErrc::WrongSender);
  EXPECT_EQ(decode_tactile_full(frame_of(0x568, {0x00, 0, 0, 0, 0, 0, 0, 0})).error.code,
            DecodeErrc::WrongDestination);
}

TEST(TactileTop10, OwdBitOrder) {
  // Map with cells 0..9 set, MSB of byte 0 = cell 0: 1111 1111 1100 0000 0000 0000 = FF C0 00.
  // Values 1..10 would need 0xA for the tenth: 12 34 56 78 9A.
  const auto d =
      decode_tactile_top10(frame_of(0x568, {0xFF, 0xC0, 0x00, 0x12, 0x34, 0x56, 0x78, 0x9A}));
  ASSERT_TRUE(d);
  for (int c = 0; c < 10; ++c) EXPECT_EQ(d.value.ncm2[static_cast<std::size_t>(c)], c + 1);
  for (int c = 10; c < 24; ++c) EXPECT_EQ(d.value.ncm2[static_cast<std::size_t>(c)], 0);
  // Nine bits set is not a TOP10 frame.
  EXPECT_EQ(decode_tactile_top10(frame_of(0x568, {0xFF, 0x80, 0, 0, 0, 0, 0, 0})).error.code,
            DecodeErrc::OutOfRange);
}

TEST(PropertyTables, ByFirmwareVersion) {
  const auto v175 = PropertyTable::for_version(175);
  EXPECT_EQ(v175.id(Prop::P), 48);
  EXPECT_EQ(v175.id(Prop::MT), 43);
  EXPECT_EQ(v175.id(Prop::HOLD), 77);
  EXPECT_EQ(v175.id(Prop::TACT), 106);
  EXPECT_EQ(v175.id(Prop::TACTID), 107);
  EXPECT_EQ(v175.id(Prop::IPNM), 86);
  const auto v140 = PropertyTable::for_version(140);
  EXPECT_EQ(v140.id(Prop::HOLD), 77);
  EXPECT_FALSE(v140.has(Prop::TACT));  // TACT only from 142
  const auto v100 = PropertyTable::for_version(100);
  EXPECT_EQ(v100.id(Prop::HOLD), 94);
  EXPECT_FALSE(v100.has(Prop::JP));  // JP only from 125
  EXPECT_EQ(PropertyTable::for_version(116).id(Prop::V), 106);
  const auto v64 = PropertyTable::for_version(64);
  EXPECT_FALSE(v64.has(Prop::HOLD));
  EXPECT_EQ(v64.id(Prop::CTS), 66);
  EXPECT_EQ(v64.id(Prop::IPNM), 83);
  EXPECT_EQ(v64.id(Prop::M), 96);
  EXPECT_THROW(PropertyTable::for_version(63), UnsupportedFirmware);
  EXPECT_THROW(v100.require(Prop::TACT), std::runtime_error);
  EXPECT_EQ(v175.find(106), Prop::TACT);
  EXPECT_EQ(v175.find(127), Prop::Count);
}

// The README's manual stop after a killed host: SET MODE = IDLE to F1, as make_safe sends it.
TEST(PuckProtocol, ManualIdleFrameOfTheReadme) {
  const CanFrame f =
      encode_set(host_to_node(puck_of(core::Motor::F1)), 8, mode::kIdle, SetWidth::Bits32);
  EXPECT_EQ(f, make_frame(0x00B, {0x88, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

}  // namespace
}  // namespace fingerbench::hw
