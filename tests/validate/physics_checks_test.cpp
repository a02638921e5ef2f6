// The physics checks of the fidelity suite (coulomb, graspable, grip-monotone, perfect-planner)
// can fail: each is fed a deliberately broken configuration through CheckContext::extra, which
// reaches the physics but not what the check computes its goal from, and must report the failure
// with its number.
#include <gtest/gtest.h>

#include <string>

#include "fingerbench/validate/check.hpp"
#include "run_check.hpp"

namespace fingerbench::validate {
namespace {

using test_support::any_failure_mentions;

CheckResult run_tiny(std::string_view name, Overrides extra) {
  return test_support::run_scoped(name, std::move(extra));
}

// The simulated tin weighs twice what the catalogue says: its lightest holding squeeze is about
// twice Coulomb's for the catalogue's mass.
TEST(PhysicsChecks, CoulombFailsWhenTheObjectIsHeavierThanItsGoalSays) {
  const CheckResult r = run_tiny("coulomb", {{"object.mass", "0.88"}});
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.measured, 1.5) << r.measured_text;
  EXPECT_TRUE(any_failure_mentions(r, "tin mu 0.50")) << r.measured_text;
}

// The wooden block at mu 0.8 wedges between the fingers: with the worm's lock on (the check's
// back-drivable drive overridden) it is held even at the feather touch, so the bisection finds no
// boundary; with the check's own back-drivable drive the motors' squeeze decides and it does.
TEST(PhysicsChecks, CoulombBisectsTheSqueezeNotTheWormOnAWedgedObject) {
  const Overrides wedged = {{"object", "wooden-block"}, {"object.friction", "0.8"}};
  const CheckResult own = run_tiny("coulomb", wedged);
  EXPECT_TRUE(own.error.empty()) << own.error;
  EXPECT_FALSE(any_failure_mentions(own, "held even at the feather touch")) << own.measured_text;
  EXPECT_FALSE(any_failure_mentions(own, "never holds")) << own.measured_text;

  Overrides worm_locked = wedged;
  worm_locked.emplace_back("hand.worm_holding_torque_nm", "10");
  const CheckResult locked = run_tiny("coulomb", worm_locked);
  EXPECT_TRUE(any_failure_mentions(locked, "held even at the feather touch"))
      << locked.measured_text;
}

TEST(PhysicsChecks, GraspableFailsOnAFrictionlessObject) {
  const CheckResult r = run_tiny("graspable", {{"object.friction", "0.02"}});
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.measured, 0.0);
  EXPECT_TRUE(any_failure_mentions(r, "tin:")) << r.measured_text;
}

// A P loop (no integral) whose targets are only 100 counts past the stalled fingers (0.25 N*m of
// error at the puck's gain): a blocked finger cannot push with its limit, so the grip stops
// following the limit (or, this weak, the tin is not even lifted).
TEST(PhysicsChecks, GripMonotoneFailsWhenTheDriveDoesNotReachItsLimit) {
  const CheckResult r = run_tiny(
      "grip-monotone", {{"grasp.close_overshoot_counts", "100"}, {"hand.integral_time_s", "0"}});
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(any_failure_mentions(r, "against a limit of") ||
              any_failure_mentions(r, "tin: no finger is blocked"))
      << r.measured_text;
}

// A planner that opens every finger 400 counts per step is not a perfect planner.
TEST(PhysicsChecks, PerfectPlannerFailsWhenThePlanOpensTheFingers) {
  const CheckResult r = run_tiny("perfect-planner", {{"planner.bias_counts", "-400"}});
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_GE(r.measured, 1.0) << r.measured_text;
  EXPECT_TRUE(any_failure_mentions(r, "tin mu 0.5: ")) << r.measured_text;
}

TEST(PhysicsChecks, EveryCheckIsRegisteredOnceByName) {
  std::vector<std::string> names;
  for (const CheckInfo& c : all_checks()) {
    EXPECT_EQ(find_check(c.name), &c);
    names.emplace_back(c.name);
  }
  EXPECT_EQ(names.size(), 10u);
  EXPECT_EQ(find_check("no-such-check"), nullptr);
}

}  // namespace
}  // namespace fingerbench::validate
