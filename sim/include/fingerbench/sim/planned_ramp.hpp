#pragma once
// The trajectory a trial's task runs: the planner's waypoints (at its own resolution) executed as
// linear ramps of counts over `executed_steps` frames for the whole path, planned as the task
// gets to them. Frame j (1-based) lies between planner waypoints floor(u) and ceil(u), u = j *
// planned_steps / executed_steps, so the planner is asked for step ceil(u) only when the task
// loop asks for frame j; a task that stops early leaves the rest of the path unplanned. A
// truncated plan ends the ramp where it ends. Waypoint 0 (the grasp itself) is not repeated.
#include <cstddef>
#include <vector>

#include "fingerbench/core/types.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/sim/planner.hpp"

namespace fingerbench::sim {

class PlannedRamp final : public core::Waypoints {
 public:
  // `planner` must outlive the ramp; executed_steps > 0.
  PlannedRamp(PathPlanner& planner, int executed_steps);

  bool has(std::size_t i) override;
  const core::MotorCounts& at(std::size_t i) const override { return frames_[i]; }
  std::size_t known_count() const override { return frames_.size(); }

 private:
  PathPlanner& planner_;
  int planned_steps_;
  int executed_steps_;
  std::vector<core::MotorCounts> frames_;  // reserved for every frame: no allocation per frame
  bool ended_ = false;                     // every frame is known
};

}  // namespace fingerbench::sim
