#include "fingerbench/sim/planned_ramp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace fingerbench::sim {

PlannedRamp::PlannedRamp(PathPlanner& planner, int executed_steps)
    : planner_(planner),
      planned_steps_(std::max(1, planner.plan().planned_steps)),
      executed_steps_(executed_steps) {
  if (executed_steps_ <= 0) throw std::invalid_argument("ramp: executed_steps must be > 0");
  frames_.reserve(static_cast<std::size_t>(executed_steps_));
}

bool PlannedRamp::has(std::size_t i) {
  while (frames_.size() <= i && !ended_) {
    const int j = static_cast<int>(frames_.size()) + 1;
    if (j > executed_steps_) {
      ended_ = true;
      break;
    }
    // u is a whole number or at least 1 / executed_steps from one (an exact integer division),
    // so a fractional u needs the next planner waypoint and a whole one only its own.
    const double u = static_cast<double>(j) * planned_steps_ / executed_steps_;
    const auto i0 = static_cast<std::size_t>(std::floor(u));
    const double w = u - static_cast<double>(i0);
    const std::size_t i1 = w > 0.0 ? i0 + 1 : i0;
    if (!planner_.reach(i1)) {
      ended_ = true;  // the plan is truncated before it
      break;
    }
    const std::vector<PlanWaypoint>& waypoints = planner_.plan().waypoints;
    core::MotorCounts c{};
    for (std::size_t m = 0; m < c.size(); ++m) {
      const double a = waypoints[i0].counts[m];
      const double b = waypoints[i1].counts[m];
      c[m] = static_cast<std::int32_t>(std::lround(a + w * (b - a)));
    }
    frames_.push_back(c);
  }
  return i < frames_.size();
}

}  // namespace fingerbench::sim
