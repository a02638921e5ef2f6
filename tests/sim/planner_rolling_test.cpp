// The rolling planner (grasp-physics.md 1.2-1.4): on a symmetric grasp of a round object a
// translation rolls every contact (sliding, measured independently, is second order), where the
// normal-only plan slides; a locked grasp slides to first order and is refused; the plan stops
// with a reason naming the step and the finger where a contact passes the fingertip or a finger
// reaches a joint limit. A finger that closes onto its other link wraps the object (both links
// stay on it), and in the physics the squeezing finger then keeps its margin to its target.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/sim/planner.hpp"
#include "fingerbench/sim/trial.hpp"
#include "planner_sliding.hpp"
#include "planner_test_objects.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

constexpr double kRollingSlideM = 0.05e-3;  // per 1 mm step: far below any first-order slide

ObjectPath translation(const Eigen::Vector3d& t, int steps) {
  ObjectPath path;
  path.translation_m = t;
  path.steps = steps;
  return path;
}

struct Grasped {
  objects::ObjectSpec object;
  Eigen::Isometry3d pose;
  double spread_rad;
  Grasp grasp() const { return {nominal_grasp(object, pose, spread_rad), pose}; }
};

// F1/F2 side by side opposite F3 (spread 0), the object centred: the planar, symmetric grasps
// whose contacts can all roll (grasp-physics.md 1.3, last row).
Grasped tin() { return {test::tin(), test::lying_along_x({0.0, 0.0, 0.113}), 0.0}; }
Grasped ball_at_spread_0() {
  const PlanSetup s = default_setup(test::ball(), {}, 0.0);
  return {test::ball(), s.object_pose, 0.0};
}

// What the normal-only planner did: the object moved by the desired translation alone, each
// finger at its first count touching it there.
Plan normal_only(const Grasped& s, const Eigen::Vector3d& step, int steps) {
  const ContactScene scene(s.object, kin::HandGeometry{});
  Plan plan;
  PlanWaypoint w;
  w.counts = s.grasp().counts;
  w.object_pose = s.pose;
  for (int i = 0; i <= steps; ++i) {
    w.object_pose.translation() = s.pose.translation() + i * step;
    for (int f = 1; f <= 3; ++f) {
      w.counts[static_cast<std::size_t>(f - 1)] =
          solve_touch(scene, f, w.counts, w.object_pose, PlannerOptions{}, i);
    }
    const kin::JointAngles q = kin::joint_angles(w.counts);
    for (int f = 1; f <= 3; ++f) {
      w.contacts[static_cast<std::size_t>(f - 1)] = scene.finger_contact(f, q, w.object_pose);
    }
    plan.waypoints.push_back(w);
  }
  return plan;
}

TEST(PlannerRolling, TranslationRollsEveryContactOfARoundObject) {
  const kin::HandGeometry hand{};
  const Eigen::Vector3d step(0.0, -0.001, 0.0);  // towards F1/F2
  for (const Grasped& s : {tin(), ball_at_spread_0()}) {
    const Plan plan = plan_path(s.object, s.grasp(), translation(8 * step, 8));
    ASSERT_FALSE(plan.truncated) << s.object.name << ": " << plan.truncation;
    ASSERT_EQ(plan.waypoints.size(), 9u);
    EXPECT_LT(test::max_sliding(hand, plan), kRollingSlideM) << s.object.name;
    EXPECT_LT(plan.max_slide_m, kRollingSlideM) << s.object.name;
    // The path's own component is the desired one; the object rolls, so it also turns.
    const Eigen::Isometry3d& last = plan.waypoints.back().object_pose;
    EXPECT_NEAR(last.translation().y(), s.pose.translation().y() - 0.008, 1e-12) << s.object.name;
    const Eigen::AngleAxisd turn(last.linear() * s.pose.linear().transpose());
    EXPECT_GT(turn.angle(), 0.01) << s.object.name;  // rolled over 8 mm of a 38-43 mm radius
    // The normal-only plan of the same motion slides at some contact.
    EXPECT_GT(test::max_sliding(hand, normal_only(s, step, 8)), 10 * kRollingSlideM)
        << s.object.name;
  }
}

TEST(PlannerRolling, ContactsAreTheNearestPointsOfLinkAndObject) {
  const Grasped s = tin();
  const Plan plan = plan_path(s.object, s.grasp(), translation({0.0, -0.004, 0.0}, 4));
  for (const PlanWaypoint& w : plan.waypoints) {
    for (const FingerContact& c : w.contacts) {
      const Eigen::Vector3d on_object_palm = w.object_pose * c.on_object;
      EXPECT_NEAR((c.on_link - on_object_palm).norm(), std::abs(c.distance_m), 1e-5);
      // On the object's surface: the tin's radius from its axis (object z).
      EXPECT_NEAR(c.on_object.head<2>().norm(), 0.0381, 1e-5);
    }
  }
}

TEST(PlannerRolling, ALockedGraspSlidesInProportionToTheStepAndIsRefused) {
  // Three fingers at 120 deg on a ball with the spread held: 9 rolling constraints against 8
  // unknowns (grasp-physics.md 1.3), so a translation slides to first order in the step.
  const PlanSetup ps = default_setup(test::ball());
  const Grasped s{test::ball(), ps.object_pose, ps.spread_rad};
  PlannerOptions lenient;
  lenient.max_slide_per_step_m = 1.0;
  const Eigen::Vector3d direction(0.0, -1.0, 0.0);
  const Plan half_mm = plan_path(s.object, s.grasp(), translation(0.002 * direction, 4), lenient);
  const Plan one_mm = plan_path(s.object, s.grasp(), translation(0.004 * direction, 4), lenient);
  EXPECT_GT(one_mm.max_slide_m, 4 * kRollingSlideM);
  EXPECT_NEAR(one_mm.max_slide_m / half_mm.max_slide_m, 2.0, 0.3);

  PlannerOptions strict;
  strict.max_slide_per_step_m = 2 * kRollingSlideM;
  strict.on_unreachable = UnreachablePolicy::Truncate;
  const Plan refused = plan_path(s.object, s.grasp(), translation(0.004 * direction, 4), strict);
  EXPECT_TRUE(refused.truncated);
  EXPECT_EQ(refused.waypoints.size(), 1u);
  EXPECT_NE(refused.truncation.find("at step 1, finger F"), std::string::npos)
      << refused.truncation;
  EXPECT_NE(refused.truncation.find("no rolling solution (residual"), std::string::npos)
      << refused.truncation;
}

TEST(PlannerRolling, ContactLeavingItsLinkStopsThePlan) {
  // Far across the hand: F3's contact rolls towards its fingertip (PAPER:126, the tin run), F1's
  // and F2's down their proximal links towards the knuckles; the first to reach an end stops it.
  const kin::HandGeometry hand{};
  for (const Grasped& s : {tin(), ball_at_spread_0()}) {
    const ObjectPath path = translation({0.0, -0.06, 0.0}, 60);
    PlannerOptions truncate;
    truncate.on_unreachable = UnreachablePolicy::Truncate;
    const Plan plan = plan_path(s.object, s.grasp(), path, truncate);
    ASSERT_TRUE(plan.truncated) << s.object.name;
    const int stop = static_cast<int>(plan.waypoints.size());
    EXPECT_GT(stop, 5) << s.object.name;
    EXPECT_NE(plan.truncation.find("leaves the link"), std::string::npos) << plan.truncation;
    EXPECT_LT(test::max_sliding(hand, plan), kRollingSlideM) << s.object.name;
    const FingerContact& f3 = plan.waypoints.back().contacts[2];
    EXPECT_EQ(f3.link, kin::Link::Distal) << s.object.name;
    EXPECT_GT(f3.along_link_m, plan.waypoints.front().contacts[2].along_link_m + 0.005)
        << s.object.name;
    try {
      plan_path(s.object, s.grasp(), path);
      FAIL() << "a path off the links was planned";
    } catch (const PlanError& e) {
      EXPECT_EQ(e.step(), stop) << s.object.name;
      const std::string at = "at step " + std::to_string(stop) + ", finger F" +
                             std::to_string(e.finger()) + ": the contact leaves the link";
      EXPECT_NE(plan.truncation.find(at), std::string::npos) << plan.truncation;
      // That finger's contact was on its way to the end it leaves by.
      const auto k = static_cast<std::size_t>(e.finger() - 1);
      const FingerContact& first = plan.waypoints.front().contacts[k];
      const FingerContact& last = plan.waypoints.back().contacts[k];
      if (plan.truncation.find("past the fingertip") != std::string::npos) {
        EXPECT_EQ(last.link, kin::Link::Distal);
        EXPECT_GT(last.along_link_m, hand.a3_m - 0.01);
      } else {
        EXPECT_NE(plan.truncation.find("knuckle end of the proximal link"), std::string::npos);
        EXPECT_EQ(last.link, kin::Link::Proximal);
        EXPECT_LT(last.along_link_m, first.along_link_m);
      }
    }
  }
}

TEST(PlannerRolling, JointLimitStopsThePlanNamingTheFinger) {
  // The tin close to F3's open position: moving it towards F3 opens F3 beyond fully open.
  Grasped s = tin();
  s.pose.translation() = Eigen::Vector3d(0.0, 0.05, 0.14);
  const ObjectPath path = translation({0.0, 0.02, 0.0}, 20);
  PlannerOptions truncate;
  truncate.on_unreachable = UnreachablePolicy::Truncate;
  const Plan plan = plan_path(s.object, s.grasp(), path, truncate);
  ASSERT_TRUE(plan.truncated);
  const int stop = static_cast<int>(plan.waypoints.size());
  EXPECT_NE(plan.truncation.find("at step " + std::to_string(stop) + ", finger F3"),
            std::string::npos)
      << plan.truncation;
  EXPECT_NE(plan.truncation.find("joint limit"), std::string::npos) << plan.truncation;
  EXPECT_LT(plan.waypoints.back().counts[2], plan.waypoints.front().counts[2]);  // F3 opened
  try {
    plan_path(s.object, s.grasp(), path);
    FAIL() << "a path beyond F3's joint range was planned";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.finger(), 3);
  }
}

// The trial's tin grasp (F1/F2 opposite F3) moved towards F1/F2: F3 closes, and its contact
// reaches its distal link within the first millimetre. Squeezing, it presses the tin into the
// crook between its links (as the physics does: both links stay on the tin), so its proximal
// stays on the surface instead of lifting off while the distal alone rolls.
TEST(PlannerRolling, AClosingFingerThatReachesItsOtherLinkWrapsTheObject) {
  const objects::ObjectSpec object = test::tin();
  // Where the physical grasp leaves the tin: the torque-limited close presses it 3.4 mm deeper
  // than the planner's default pose (measured in the trial), so F3 touches with its proximal.
  Eigen::Isometry3d pose = default_setup(object).object_pose;
  pose.translation().z() -= 0.0034;
  const Grasp grasp{nominal_grasp(object, pose, 0.0), pose};
  ASSERT_EQ(plan_path(object, grasp, translation(Eigen::Vector3d::Zero(), 1))
                .waypoints[0]
                .contacts[2]
                .link,
            kin::Link::Proximal);
  const Plan plan = plan_path(object, grasp, translation({0.0, -0.002, 0.0}, 2));
  ASSERT_FALSE(plan.truncated) << plan.truncation;
  const ContactScene scene(object, kin::HandGeometry{});
  bool reached_distal = false;
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    const PlanWaypoint& w = plan.waypoints[i];
    EXPECT_GT(w.touch_counts[2], plan.waypoints[i - 1].touch_counts[2]) << "F3 closes, step " << i;
    if (w.contacts[2].link != kin::Link::Distal) continue;
    reached_distal = true;
    core::MotorCounts at = w.counts;
    for (std::size_t k = 0; k < 3; ++k) at[k] = w.touch_counts[k];
    const kin::JointAngles q = kin::joint_angles(at);
    // Both links at the surface, to a few counts (~2 um each).
    EXPECT_NEAR(scene.link_distance(3, kin::Link::Proximal, q, w.object_pose), 0.0, 2e-5)
        << "step " << i;
    EXPECT_NEAR(scene.link_distance(3, kin::Link::Distal, q, w.object_pose), 0.0, 2e-5)
        << "step " << i;
  }
  EXPECT_TRUE(reached_distal);
}

// Issue 11: with an exact plan and no noise, open loop completes a short path. The physics
// closes F3 as far per millimetre as the plan commands only if the plan models the wrap; a plan
// that lets F3's proximal lift off commands too little, F3 catches up with its target, stops
// squeezing and the tin falls. So F3's margin to its target never falls below the overshoot it
// started the task with.
TEST(PlannerRolling, ExactPlanKeepsTheSqueezingFingerBehindItsTargetInThePhysics) {
  TrialRequest request;
  request.scenario = "default";
  request.record_series = true;
  request.overrides = {{"object", "tin"},
                       {"policy", "open-loop"},
                       {"planner.bias_counts", "0"},
                       {"sensor.noise_std_kpa", "0"},
                       {"object.friction", "0.5"},
                       {"path.translate_m", "[0,-0.002,0]"},
                       {"path.steps", "60"}};
  const TrialResult r = run_trial(request);
  EXPECT_EQ(r.outcome, TrialOutcome::Completed) << to_string(r.outcome);
  const double overshoot = r.params["grasp"]["close_overshoot_counts"].get<double>();
  double least_margin = std::numeric_limits<double>::infinity();
  for (const SeriesSample& s : r.series) {
    if (s.phase == "task") {
      least_margin = std::min(least_margin, static_cast<double>(s.target_counts[2] - s.counts[2]));
    }
  }
  EXPECT_GE(least_margin, overshoot);
}

TEST(PlannerRolling, SamePlanTwiceIsBitIdentical) {
  const Grasped s = tin();
  const ObjectPath path = translation({0.0, -0.005, 0.0}, 5);
  const Plan a = plan_path(s.object, s.grasp(), path);
  const Plan b = plan_path(s.object, s.grasp(), path);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    EXPECT_EQ(a.waypoints[i].counts, b.waypoints[i].counts);
    EXPECT_TRUE(a.waypoints[i].object_pose.matrix() == b.waypoints[i].object_pose.matrix());
  }
}

}  // namespace
}  // namespace fingerbench::sim
