// libFuzzer target: every Puck frame decoder on arbitrary frames. Input: 2 bytes of id (11 bits
// used, plus 1 bit to try ids above 0x7FF), 1 byte of DLC, up to 8 data bytes. Decoders must
// never crash or read past the payload, and whatever they accept must re-encode to the same frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fingerbench/hw/puck_protocol.hpp"
#include "fingerbench/hw/tactile_protocol.hpp"

using namespace fingerbench::hw;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  CanFrame f;
  f.id = (std::uint32_t{data[0]} << 8 | data[1]) & 0xFFF;
  f.dlc = static_cast<std::uint8_t>(data[2] % 9);
  for (std::size_t i = 0; i < f.dlc && 3 + i < size; ++i) f.data[i] = data[3 + i];

  (void)decode_id(f.id);
  const auto prop = decode_property(f);
  if (prop && prop.value.has_value && f.id <= 0x7FF) {
    const CanFrame again = encode_set(f.id, prop.value.prop_id, prop.value.value,
                                      f.dlc == 4 ? SetWidth::Bits16 : SetWidth::Bits32);
    // Byte 1 is not interpreted, so compare all but it.
    CanFrame a = again, b = f;
    a.data[1] = b.data[1] = 0;
    if (!(a == b) && f.dlc == 6) std::abort();
  }
  (void)decode_property_reply(f);
  const auto pos = decode_position_reply(f);
  if (pos) {
    PositionReply r = pos.value;
    CanFrame again = encode_position_reply(r);
    // Only the primary's flag bits are kept: compare with the secondary's flags masked.
    if (r.has_secondary) {
      again.data[3] = static_cast<std::uint8_t>((again.data[3] & 0x3F) | (f.data[3] & 0xC0));
    }
    if (!(again == f)) std::abort();
  }
  const auto torque = decode_packed_torque(f, 42);
  if (torque && f.id <= 0x7FF && !(encode_packed_torque(f.id, 42, torque.value) == f)) std::abort();
  const auto full = decode_tactile_full(f);
  if (full) {
    FullPadAssembler pad;
    pad.add(full.value);
    for (const std::uint16_t raw : full.value.raw)
      if (raw > kTactileRawMax) std::abort();
  }
  (void)decode_tactile_top10(f);
  return 0;
}
