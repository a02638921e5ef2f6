#include "fingerbench/hw/watchdog.hpp"

#include <stdexcept>

namespace fingerbench::hw {

Watchdog::Watchdog(const WatchdogConfig& config) : config_(config) {
  if (config.stale_position_cycles < 1 || config.stale_tactile_cycles < 1 ||
      config.silent_puck_cycles < 1)
    throw std::invalid_argument("watchdog: every threshold must be at least 1 cycle");
}

void Watchdog::reset() {
  fault_ = {};
  silent_.fill(0);
  position_missed_.fill(0);
  pad_missed_.fill(0);
}

void Watchdog::raise(core::HandFault f, int motor) {
  if (!fault_) fault_ = {f, motor};
}

core::FaultStatus Watchdog::update(const CycleObservation& c) {
  for (std::size_t m = 0; m < silent_.size(); ++m) {
    silent_[m] = c.heard[m] ? 0 : silent_[m] + 1;
    position_missed_[m] = c.position_fresh[m] ? 0 : position_missed_[m] + 1;
    pad_missed_[m] = (!c.pad_expected[m] || c.pad_fresh[m]) ? 0 : pad_missed_[m] + 1;
  }
  if (fault_) return fault_;
  // Most fundamental first: with the bus off every puck also looks silent.
  if (c.bus_off) return fault_ = {core::HandFault::BusOff, -1};
  if (c.out_of_range_motor != -2)
    return fault_ = {core::HandFault::ValueOutOfRange, c.out_of_range_motor};
  if (c.torque_over_motor != -2)
    return fault_ = {core::HandFault::TorqueOverLimit, c.torque_over_motor};
  for (std::size_t m = 0; m < silent_.size(); ++m)
    if (silent_[m] > config_.silent_puck_cycles)
      return fault_ = {core::HandFault::PuckSilent, static_cast<int>(m)};
  for (std::size_t m = 0; m < silent_.size(); ++m) {
    if (silent_[m] > 0) continue;  // a silent puck is reported as such once its threshold passes
    if (position_missed_[m] > config_.stale_position_cycles)
      return fault_ = {core::HandFault::StalePosition, static_cast<int>(m)};
    if (pad_missed_[m] > config_.stale_tactile_cycles)
      return fault_ = {core::HandFault::StaleTactile, static_cast<int>(m)};
  }
  return fault_;
}

}  // namespace fingerbench::hw
