#pragma once
// How far a finger may be told to move in one loop cycle. The pucks' maximum close and open
// velocities (MCV, MOV; 200 counts/ms on a BH8-280, fact sheet 2.8) bound each cycle's step of
// the position target: a trajectory that steps further is refused before anything moves, and the
// first waypoint is approached from where the fingers are in steps within the bound.
#include <span>
#include <stdexcept>
#include <string_view>

#include "fingerbench/core/types.hpp"

namespace fingerbench::hw {

struct StepLimits {
  core::MotorCounts close{};  // largest increase of a target per cycle, counts (> 0)
  core::MotorCounts open{};   // largest decrease
};

// From velocities in counts/ms at a loop rate: counts per cycle = v * 1000 / rate_hz (rounded
// down, at least 1). Throws std::invalid_argument for a velocity <= 0 or a rate <= 0.
StepLimits step_limits(int close_counts_per_ms, int open_counts_per_ms, double rate_hz);

class TrajectoryRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws TrajectoryRefused "SOURCE: waypoint N (line N+1): F2 steps +8000 counts in one cycle,
// more than the 6666 its close velocity allows" for the first step between successive
// waypoints beyond the limits (line: the CSV's, after its header).
void check_trajectory_steps(std::span<const core::MotorCounts> trajectory, const StepLimits& limits,
                            std::string_view source);

// `to`, moved no further than the limits allow from `from`.
core::MotorCounts limit_step(const core::MotorCounts& from, const core::MotorCounts& to,
                             const StepLimits& limits);

}  // namespace fingerbench::hw
