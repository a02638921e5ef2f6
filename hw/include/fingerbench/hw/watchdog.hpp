#pragma once
// Safety watchdog of the hardware loop: fed once per cycle with what arrived, it latches the
// first fault (core::HandFault) and the motor it concerns. Thresholds are in cycles: a fault is
// raised when data has been missing for MORE than N consecutive cycles, i.e. on the (N+1)-th.
// A puck that sends nothing at all is PuckSilent (after silent_puck_cycles); StalePosition and
// StaleTactile are for pucks that still talk but miss that one kind of reply.
#include <array>

#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/types.hpp"

namespace fingerbench::hw {

struct WatchdogConfig {
  int stale_position_cycles = 3;
  int stale_tactile_cycles = 3;
  int silent_puck_cycles = 3;
};

// What one cycle brought, per motor / puck in Motor order (the palm pad is on the spread puck).
struct CycleObservation {
  std::array<bool, core::kMotorCount> heard{};           // any frame at all from the puck
  std::array<bool, core::kMotorCount> position_fresh{};  // a valid position reply
  std::array<bool, core::kMotorCount> pad_expected{};    // the puck has a pad we read
  std::array<bool, core::kMotorCount> pad_fresh{};       // its 5 FULL frames arrived
  bool bus_off = false;
  int out_of_range_motor = -2;  // -2 none, -1 not tied to a motor, else the motor
  int torque_over_motor = -2;   // same convention
};

class Watchdog {
 public:
  explicit Watchdog(const WatchdogConfig& config = {});
  // Returns the latched fault (None while healthy). Once latched it never changes until reset().
  core::FaultStatus update(const CycleObservation& cycle);
  core::FaultStatus fault() const { return fault_; }
  void reset();
  // Latches a fault found outside update() (e.g. a torque request between cycles).
  void raise(core::HandFault f, int motor);
  const WatchdogConfig& config() const { return config_; }

 private:
  WatchdogConfig config_;
  core::FaultStatus fault_{};
  std::array<int, core::kMotorCount> silent_{};
  std::array<int, core::kMotorCount> position_missed_{};
  std::array<int, core::kMotorCount> pad_missed_{};
};

}  // namespace fingerbench::hw
