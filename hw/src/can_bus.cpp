#include "fingerbench/hw/can_bus.hpp"

namespace fingerbench::hw {

CanFrame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  if (bytes.size() > 8) throw std::invalid_argument("make_frame: more than 8 data bytes");
  CanFrame f;
  f.id = id & kCanSffMask;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (const std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

bool passes(std::span<const CanFilter> filters, std::uint32_t frame_id) {
  if (filters.empty()) return true;
  for (const CanFilter& f : filters)
    if (f.matches(frame_id)) return true;
  return false;
}

const char* to_string(BusState s) {
  switch (s) {
    case BusState::Active:
      return "error-active";
    case BusState::Warning:
      return "error-warning";
    case BusState::Passive:
      return "error-passive";
    case BusState::BusOff:
      return "bus-off";
  }
  return "unknown";
}

}  // namespace fingerbench::hw
