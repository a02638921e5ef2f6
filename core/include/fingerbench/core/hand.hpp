#pragma once
// The seam between the algorithm and a hand: the only things core knows about a hand. sim/
// implements it on Bullet, hw/ on SocketCAN. Calls are made from the 30 Hz loop and must not block
// without a bound; reading a frame or positions must not allocate.
#include <cstdint>

#include "fingerbench/core/tactile.hpp"
#include "fingerbench/core/types.hpp"

namespace fingerbench::core {

enum class HandFault : std::uint8_t {
  None,
  StaleTactile,     // no new tactile frame for too many cycles
  StalePosition,    // no new position reply for too many cycles
  PuckSilent,       // a puck stopped answering
  BusOff,           // the CAN controller went bus-off
  ValueOutOfRange,  // a decoded value makes no sense
  TorqueOverLimit,  // a commanded torque above the configured ceiling
  Other,
};
const char* to_string(HandFault f);

struct FaultStatus {
  HandFault fault = HandFault::None;
  int motor = -1;  // 0..3 in Motor order, or -1 when not tied to one motor
  explicit operator bool() const { return fault != HandFault::None; }
};

// Time source of the task loop: simulated time (stepping the physics until the deadline) or
// real time (sleeping on an absolute deadline).
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now_s() = 0;
  // Returns once now_s() >= t_s. A simulated clock advances its world to t_s.
  virtual void sleep_until(double t_s) = 0;
};

class Hand {
 public:
  virtual ~Hand() = default;
  virtual const TactileLayout& tactile_layout() const = 0;
  // Latest motor positions (counts, Motor order).
  virtual MotorCounts positions() = 0;
  // Latest tactile frame; the reference stays valid for the hand's lifetime and is overwritten
  // in place when a new frame arrives (its seq then changes).
  virtual const TactileFrame& tactile() = 0;
  // Position targets for the four motors (the puck's position mode: a PID on counts).
  virtual void command_positions(const MotorCounts& target) = 0;
  // Torque limit of finger f (1..3) at its proximal joint, N*m. The squeeze a blocked finger
  // applies equals its torque limit, so raising it raises the contact pressure.
  virtual void set_torque_limit(int finger, double torque_nm) = 0;
  virtual double torque_limit(int finger) const = 0;
  virtual void increment_torque(int finger, double delta_nm) {
    set_torque_limit(finger, torque_limit(finger) + delta_nm);
  }
  virtual FaultStatus fault() const = 0;
  // Called once when a task ends (any reason): hold position at a safe torque or go idle.
  virtual void make_safe() = 0;
};

}  // namespace fingerbench::core
