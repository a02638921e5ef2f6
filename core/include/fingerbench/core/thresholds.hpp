#pragma once
// Per-finger thresholds of the finger readjustment algorithm (paper section 4) and the
// algorithm's other parameters, with validation that says which value is wrong and why.
#include <array>
#include <stdexcept>
#include <string>

#include "fingerbench/core/types.hpp"

namespace fingerbench::core {

struct FingerThresholds {
  double readjust_kpa = 0.0;  // below it the finger is readjusted (upper bound of the band)
  double safety_kpa = 0.0;    // below it, after the readjustments are spent, the task stops
  double change_kpa = 0.0;    // a jump larger than this since the previous check stops the task
};

struct Thresholds {
  std::array<FingerThresholds, kFingerCount> finger{};
  int max_readjustments = 10;         // torque increments per finger per planner step
  double torque_increment_nm = 0.02;  // raise of the finger's torque limit per increment
  // A finger whose maximum pressure is below this floor is "not in contact" and is skipped, as
  // the paper checks only contacting fingers. Must be below every safety threshold.
  double contact_floor_kpa = 1.0;
};

class InvalidThresholds : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Empty when valid; otherwise one sentence naming the field, e.g.
// "F3 safety_kpa = 25 exceeds readjust_kpa = 20 (safety must be <= readjustment)".
std::string threshold_error(const Thresholds& t);
// Throws InvalidThresholds with threshold_error's message.
void validate(const Thresholds& t);

}  // namespace fingerbench::core
