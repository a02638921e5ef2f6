#pragma once
// Result of a frame decoder: a value or an error code with a fixed explanation. Decoders run in
// the 30 Hz loop, so errors carry static text (no allocation); describe() adds the frame.
#include <cstdint>
#include <string>

#include "fingerbench/hw/can_bus.hpp"

namespace fingerbench::hw {

enum class DecodeErrc : std::uint8_t {
  None,
  WrongDlc,          // payload length not allowed for this message
  WrongKind,         // e.g. a GET where a reply was expected, missing 0x80 flag, wrong property
  WrongSender,       // FROM field not a puck of this hand
  WrongDestination,  // directed where a group was expected, or the wrong group
  UnknownSequence,   // tactile frame number outside 0..4
  OutOfRange,        // a field outside its encodable or plausible range
};
const char* to_string(DecodeErrc e);

struct DecodeError {
  DecodeErrc code = DecodeErrc::None;
  const char* detail = "";  // static text
};

template <class T>
struct Decoded {
  T value{};
  DecodeError error{};
  explicit operator bool() const { return error.code == DecodeErrc::None; }
  static Decoded fail(DecodeErrc c, const char* detail) { return {T{}, DecodeError{c, detail}}; }
};

// "583#81 86: wrong DLC: position reply needs 3 or 6 data bytes" (allocates; not for the loop).
std::string describe(const DecodeError& e, const CanFrame& frame);
// candump notation of a frame's id and data: "583#8186A0809C40".
std::string to_candump_text(const CanFrame& frame);

}  // namespace fingerbench::hw
