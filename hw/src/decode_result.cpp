#include "fingerbench/hw/decode_result.hpp"

#include <cstdio>

namespace fingerbench::hw {

const char* to_string(DecodeErrc e) {
  switch (e) {
    case DecodeErrc::None:
      return "ok";
    case DecodeErrc::WrongDlc:
      return "wrong DLC";
    case DecodeErrc::WrongKind:
      return "wrong message kind";
    case DecodeErrc::WrongSender:
      return "wrong sender";
    case DecodeErrc::WrongDestination:
      return "wrong destination";
    case DecodeErrc::UnknownSequence:
      return "unknown sequence number";
    case DecodeErrc::OutOfRange:
      return "value out of range";
  }
  return "unknown error";
}

std::string to_candump_text(const CanFrame& frame) {
  char buf[32];
  int n = std::snprintf(buf, sizeof buf, "%03X#", static_cast<unsigned>(frame.id & kCanSffMask));
  for (std::size_t i = 0; i < frame.dlc && i < frame.data.size(); ++i)
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "%02X",
                       static_cast<unsigned>(frame.data[i]));
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string describe(const DecodeError& e, const CanFrame& frame) {
  std::string s = to_candump_text(frame);
  s.append(": ").append(to_string(e.code));
  if (e.detail != nullptr && *e.detail != '\0') s.append(": ").append(e.detail);
  return s;
}

}  // namespace fingerbench::hw
