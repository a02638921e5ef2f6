#pragma once
// One step of a plan (internal to the planner): the rolled waypoint and whether the step is
// feasible (joint limits, contacts on their links, rolling without more than the allowed slide).
#include <array>
#include <cstdint>
#include <string>

#include "fingerbench/sim/planner.hpp"
#include "planner_rolling.hpp"

namespace fingerbench::sim::detail {

std::string mm(double m);  // "1.234 mm"

// The waypoint's touch counts with its spread.
core::MotorCounts touch_counts_of(const PlanWaypoint& w);
// Every finger's contact at the waypoint's touch counts and object pose.
void find_contacts(const ContactScene& scene, PlanWaypoint& w);

// The waypoint after one step from `previous` (whose fingers `wrapped_before` wrap the object,
// see wrapping()) with the spread at `spread_counts`: the rolling
// solution's object pose, each finger's first count at -squeeze on it, the contacts there
// (commanded counts are left to the caller, only the spread is set). `increments` warm-starts
// the solver with the previous step's and is updated to this step's. Throws PlanError on a
// joint limit.
PlanWaypoint roll_step(const ContactScene& scene, const PlanWaypoint& previous,
                       const std::array<bool, core::kFingerCount>& wrapped_before,
                       std::int32_t spread_counts, const StepMotion& motion,
                       RollingGuess& increments, const PlannerOptions& options, int step);

// Fills each contact's slide_m from `previous` to `w` and throws PlanError where a contact
// leaves its link or slides more than options.max_slide_per_step_m; returns the largest slide.
// Fingers that `wraps` are exempt from the slide limit: two contacts on one finger cannot both
// roll, and the squeeze makes them slide (planner_rolling).
double check_step(const PlannerOptions& options, const PlanWaypoint& previous, PlanWaypoint& w,
                  int step, const std::array<bool, core::kFingerCount>& wraps);
// Which fingers touch the object with both links at w (within a few um of target_m).
std::array<bool, core::kFingerCount> wrapping(const ContactScene& scene, const PlanWaypoint& w,
                                              double target_m);

}  // namespace fingerbench::sim::detail
