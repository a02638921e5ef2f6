// The planner a step at a time (PathPlanner) and the ramp a trial's task reads from it
// (PlannedRamp): step by step the same plan as plan_path's, bit for bit, with nothing planned
// past the step asked for; the ramp's frames are those of the whole plan's ramp, and reading
// frame j plans only the planner steps frame j lies between.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/sim/planned_ramp.hpp"
#include "fingerbench/sim/planner.hpp"
#include "planner_test_objects.hpp"

namespace fingerbench::sim {
namespace {

// The tin in the rolling grasp, moved far across the hand so that F3's contact leaves its
// fingertip (the plan truncates part way), with a noisy, biased planner.
struct Case {
  objects::ObjectSpec object = test::tin();
  Grasp grasp;
  ObjectPath path;
  PlannerOptions options;
  PlannerErrorModel errors;
};

Case truncating_tin() {
  Case c;
  const Eigen::Isometry3d pose = test::lying_along_x({0.0, 0.0, 0.113});
  c.grasp = {nominal_grasp(c.object, pose, 0.0), pose};
  c.path.translation_m = Eigen::Vector3d(0.0, -0.06, 0.0);
  c.path.steps = 60;
  c.options.on_unreachable = UnreachablePolicy::Truncate;
  c.errors.bias_counts = 3.0;
  c.errors.noise_counts = 20.0;
  c.errors.seed = 11;
  return c;
}

PathPlanner planner_of(const Case& c) {
  return PathPlanner(c.object, c.grasp, c.path, c.options, c.errors);
}
Plan plan_of(const Case& c) { return plan_path(c.object, c.grasp, c.path, c.options, c.errors); }

void expect_same_waypoint(const PlanWaypoint& a, const PlanWaypoint& b, std::size_t i) {
  EXPECT_EQ(a.counts, b.counts) << i;
  EXPECT_EQ(a.touch_counts, b.touch_counts) << i;
  EXPECT_TRUE(a.object_pose.matrix() == b.object_pose.matrix()) << i;  // bit for bit
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_EQ(a.contacts[k].link, b.contacts[k].link) << i;
    EXPECT_EQ(a.contacts[k].along_link_m, b.contacts[k].along_link_m) << i;
    EXPECT_EQ(a.contacts[k].distance_m, b.contacts[k].distance_m) << i;
    EXPECT_EQ(a.contacts[k].slide_m, b.contacts[k].slide_m) << i;
  }
}

TEST(PathPlanner, StepByStepIsPlanPathsPlan) {
  const Case c = truncating_tin();
  const Plan whole = plan_of(c);
  ASSERT_TRUE(whole.truncated);
  ASSERT_GT(whole.waypoints.size(), 5u);
  EXPECT_EQ(whole.planned_through, static_cast<int>(whole.waypoints.size()));  // the failing step

  PathPlanner planner = planner_of(c);
  EXPECT_EQ(planner.plan().planned_steps, 60);  // known before any step is planned
  EXPECT_EQ(planner.plan().planned_through, 0);
  std::size_t step = 0;
  while (planner.reach(step)) {
    EXPECT_EQ(planner.plan().waypoints.size(), step + 1);
    EXPECT_EQ(planner.plan().planned_through, static_cast<int>(step));
    ++step;
  }
  EXPECT_EQ(step, whole.waypoints.size());
  EXPECT_TRUE(planner.finished());
  EXPECT_FALSE(planner.reach(step + 10));  // nothing past a truncation
  const Plan& stepped = planner.plan();
  ASSERT_EQ(stepped.waypoints.size(), whole.waypoints.size());
  for (std::size_t i = 0; i < whole.waypoints.size(); ++i)
    expect_same_waypoint(stepped.waypoints[i], whole.waypoints[i], i);
  EXPECT_TRUE(stepped.truncated);
  EXPECT_EQ(stepped.truncation, whole.truncation);
  EXPECT_EQ(stepped.planned_through, whole.planned_through);
  EXPECT_EQ(stepped.fcl_queries, whole.fcl_queries);
  EXPECT_EQ(stepped.max_slide_m, whole.max_slide_m);
}

TEST(PathPlanner, PlansNothingPastTheStepAskedFor) {
  const Case c = truncating_tin();
  const Plan whole = plan_of(c);
  PathPlanner planner = planner_of(c);
  ASSERT_TRUE(planner.reach(3));
  const Plan& part = planner.plan();
  EXPECT_EQ(part.waypoints.size(), 4u);
  EXPECT_EQ(part.planned_through, 3);
  EXPECT_FALSE(part.truncated);  // the truncation lies beyond what was planned
  EXPECT_TRUE(part.truncation.empty());
  EXPECT_FALSE(planner.finished());
  EXPECT_LT(part.fcl_queries, whole.fcl_queries);
  for (std::size_t i = 0; i < part.waypoints.size(); ++i)
    expect_same_waypoint(part.waypoints[i], whole.waypoints[i], i);
  EXPECT_TRUE(planner.reach(2));  // planned already
  EXPECT_EQ(planner.plan().planned_through, 3);
}

TEST(PathPlanner, ThrowsAtTheInfeasibleStepAsPlanPathDoes) {
  Case c = truncating_tin();
  c.options.on_unreachable = UnreachablePolicy::Throw;
  int plan_path_step = 0;
  try {
    plan_of(c);
    FAIL() << "the path off F3's fingertip was planned";
  } catch (const PlanError& e) {
    plan_path_step = e.step();
  }
  PathPlanner planner = planner_of(c);
  ASSERT_TRUE(planner.reach(static_cast<std::size_t>(plan_path_step - 1)));
  try {
    planner.reach(static_cast<std::size_t>(plan_path_step));
    FAIL() << "the infeasible step was planned";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.step(), plan_path_step);
  }
}

// The ramp as the trial built it from the whole plan before it planned lazily: frame j at
// u = j * planned / executed, linear between the planner waypoints around u, up to the plan's
// last waypoint.
std::vector<core::MotorCounts> whole_plan_ramp(const Plan& plan, int executed_steps) {
  std::vector<core::MotorCounts> out;
  const auto last = static_cast<double>(plan.waypoints.size() - 1);
  for (int j = 1; j <= executed_steps; ++j) {
    const double u = static_cast<double>(j) * plan.planned_steps / executed_steps;
    if (u > last + 1e-9) break;
    const auto i0 = static_cast<std::size_t>(std::floor(u));
    const std::size_t i1 = std::min(i0 + 1, plan.waypoints.size() - 1);
    const double w = u - static_cast<double>(i0);
    core::MotorCounts c{};
    for (std::size_t m = 0; m < c.size(); ++m) {
      const double a = plan.waypoints[i0].counts[m];
      const double b = plan.waypoints[i1].counts[m];
      c[m] = static_cast<std::int32_t>(std::lround(a + w * (b - a)));
    }
    out.push_back(c);
  }
  return out;
}

TEST(PlannedRamp, FramesAreTheWholePlansRampEndingAtItsTruncation) {
  const Case c = truncating_tin();
  const Plan whole = plan_of(c);
  // Fewer frames than steps, as many, a multiple, and a ratio that is no whole number.
  for (const int executed : {25, 60, 180, 97}) {
    PathPlanner planner = planner_of(c);
    PlannedRamp ramp(planner, executed);
    const std::vector<core::MotorCounts> frames = core::all_waypoints(ramp);
    const std::vector<core::MotorCounts> expected = whole_plan_ramp(whole, executed);
    EXPECT_EQ(frames, expected) << executed;
    EXPECT_FALSE(frames.empty()) << executed;
    EXPECT_LT(frames.size(), static_cast<std::size_t>(executed)) << executed;  // truncated
    EXPECT_TRUE(planner.plan().truncated) << executed;
  }
}

TEST(PlannedRamp, AFramePlansOnlyTheStepsItLiesBetween) {
  const Case c = truncating_tin();
  constexpr int kExecuted = 97;  // 60 planner steps
  PathPlanner planner = planner_of(c);
  PlannedRamp ramp(planner, kExecuted);
  EXPECT_EQ(planner.plan().planned_through, 0);  // nothing before the task asks
  for (const std::size_t frame : {0u, 1u, 8u, 15u}) {
    ASSERT_TRUE(ramp.has(frame));
    const int j = static_cast<int>(frame) + 1;
    const int needed = static_cast<int>(std::ceil(j * 60.0 / kExecuted));
    EXPECT_EQ(planner.plan().planned_through, needed) << frame;
    EXPECT_EQ(ramp.known_count(), frame + 1);
  }
}

}  // namespace
}  // namespace fingerbench::sim
