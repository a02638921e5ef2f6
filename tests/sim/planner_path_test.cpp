// The planner: waypoints keep every finger on the nominal surface at the solved (rolling) object
// pose, the signs of the finger motions follow the object, the error model is exact at zero and
// deterministic, infeasible paths fail as documented. Rolling itself: planner_rolling_test.cpp.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/sim/planner.hpp"
#include "planner_sliding.hpp"
#include "planner_test_objects.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;
constexpr double kTouchTolM = 1e-5;  // one count moves a fingertip by ~2 um

struct Scenario {
  objects::ObjectSpec object;
  Eigen::Isometry3d pose;
  double spread_rad;
};

// The tin standing in a side grasp: F1/F2 on -y, F3 on +y.
Scenario tin_scenario() { return {test::tin(), test::lying_along_x({0.0, 0.0, 0.113}), 0.0}; }
Scenario ball_scenario() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.0, 0.0144, 0.1175);
  return {test::ball(), pose, std::numbers::pi / 3.0};
}

Grasp nominal(const Scenario& s, const PlannerOptions& options = {}) {
  return {nominal_grasp(s.object, s.pose, s.spread_rad, options), s.pose};
}

ObjectPath translation(const Eigen::Vector3d& t, int steps) {
  ObjectPath path;
  path.translation_m = t;
  path.steps = steps;
  return path;
}

// Every finger of every waypoint is at the target distance, and one count more open it is not.
void expect_on_surface(const Scenario& s, const Plan& plan, double squeeze_m = 0.0) {
  const ContactScene scene(s.object, kin::HandGeometry{});
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const PlanWaypoint& w = plan.waypoints[i];
    for (int f = 1; f <= 3; ++f) {
      const auto k = static_cast<std::size_t>(f - 1);
      const double d = scene.finger_distance(f, kin::joint_angles(w.counts), w.object_pose);
      EXPECT_NEAR(d, -squeeze_m, kTouchTolM) << "waypoint " << i << " F" << f;
      core::MotorCounts more_open = w.counts;
      more_open[k] -= 1;
      EXPECT_GT(scene.finger_distance(f, kin::joint_angles(more_open), w.object_pose), -squeeze_m)
          << "waypoint " << i << " F" << f;
    }
  }
}

TEST(Planner, NominalGraspTouchesWithEveryFinger) {
  for (const Scenario& s : {tin_scenario(), ball_scenario()}) {
    const Grasp g = nominal(s);
    EXPECT_EQ(g.counts[3], kin::spread_counts(s.spread_rad));
    Plan only_grasp;
    only_grasp.waypoints.push_back({g.counts, s.pose, {}, {}});
    expect_on_surface(s, only_grasp);
  }
}

TEST(Planner, WaypointsTouchTheNominalSurfaceAtTheSolvedPose) {
  const Scenario tin = tin_scenario();
  const Plan tin_plan = plan_path(tin.object, nominal(tin), translation({0.0, -0.012, 0.0}, 12));
  ASSERT_EQ(tin_plan.waypoints.size(), 13u);
  EXPECT_FALSE(tin_plan.truncated);
  expect_on_surface(tin, tin_plan);
  EXPECT_NEAR(tin_plan.waypoints.back().object_pose.translation().y(), -0.012, 1e-12);

  // The ball with F1/F2 opposite F3 (at 120 deg it cannot roll: planner_rolling_test.cpp).
  const PlanSetup ball_setup = default_setup(test::ball(), {}, 0.0);
  const Scenario ball{test::ball(), ball_setup.object_pose, 0.0};
  const Plan ball_plan =
      plan_path(ball.object, nominal(ball), translation({0.0, -0.008, 0.002}, 8));
  EXPECT_FALSE(ball_plan.truncated) << ball_plan.truncation;
  expect_on_surface(ball, ball_plan);
}

TEST(Planner, SqueezeKeepsTheFingersPressingIn) {
  const Scenario s = tin_scenario();
  PlannerOptions options;
  options.squeeze_m = 0.0005;
  const Plan plan =
      plan_path(s.object, nominal(s, options), translation({0.0, -0.01, 0.0}, 5), options);
  expect_on_surface(s, plan, options.squeeze_m);
}

TEST(Planner, ZeroPathReturnsTheGrasp) {
  const Scenario s = tin_scenario();
  Grasp g = nominal(s);
  // Also a grasp that squeezes beyond the nominal surface: the plan keeps its squeeze.
  for (std::int32_t extra : {0, 800}) {
    Grasp squeezed = g;
    for (int k = 0; k < 3; ++k) squeezed.counts[static_cast<std::size_t>(k)] += extra;
    const Plan plan = plan_path(s.object, squeezed, translation(Eigen::Vector3d::Zero(), 7));
    ASSERT_EQ(plan.waypoints.size(), 8u);
    for (const PlanWaypoint& w : plan.waypoints) EXPECT_EQ(w.counts, squeezed.counts);
  }
}

TEST(Planner, RotatingACylinderAboutItsAxisRollsItAcrossTheHand) {
  // Turning the tin about its own axis between opposed pads is rolling only if it also moves
  // across them (by ~R per radian): the fingers follow, nothing slides.
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  ObjectPath path;
  path.rotation_rad = 0.03;
  path.rotation_axis = Eigen::Vector3d(2.0, 0.0, 0.0);  // palm x = the tin's axis
  path.max_step_rad = 0.005;
  const Plan plan = plan_path(s.object, g, path);
  ASSERT_EQ(plan.waypoints.size(), 7u);  // 0.03 rad in 0.005 rad steps
  expect_on_surface(s, plan);
  EXPECT_LT(test::max_sliding(kin::HandGeometry{}, plan), 0.01e-3);
  const PlanWaypoint& last = plan.waypoints.back();
  const double radius = 0.0381;
  EXPECT_GT(std::abs(last.object_pose.translation().y() - s.pose.translation().y()),
            0.5 * radius * path.rotation_rad);
  EXPECT_GT(std::abs(last.counts[2] - g.counts[2]), 100);
  const Eigen::AngleAxisd turn(last.object_pose.linear() * s.pose.linear().transpose());
  EXPECT_NEAR(turn.angle(), path.rotation_rad, 1e-9);
}

TEST(Planner, MovingTowardsF3OpensF3AndClosesF1F2) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  for (double sign : {1.0, -1.0}) {
    const Plan plan = plan_path(s.object, g, translation({0.0, sign * 0.006, 0.0}, 6));
    for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
      const auto& now = plan.waypoints[i].counts;
      const auto& before = plan.waypoints[i - 1].counts;
      // +y is towards F3: F3 opens (fewer counts), F1 and F2 close.
      EXPECT_LT(sign * (now[2] - before[2]), 0) << "step " << i << " sign " << sign;
      EXPECT_GT(sign * (now[0] - before[0]), 0) << "step " << i << " sign " << sign;
      EXPECT_GT(sign * (now[1] - before[1]), 0) << "step " << i << " sign " << sign;
      EXPECT_EQ(now[3], g.counts[3]);  // the spread stays
    }
  }
}

TEST(Planner, F3ContactMovesTowardsItsFingertipOnTheAcrossTranslation) {
  const Scenario s = tin_scenario();
  // 14 mm: at 15 mm F3's contact ends within 0.1 mm of the fingertip, where the path is
  // infeasible.
  const Plan plan = plan_path(s.object, nominal(s), translation({0.0, -0.014, 0.0}, 14));
  const FingerContact& first = plan.waypoints.front().contacts[2];
  const FingerContact& last = plan.waypoints.back().contacts[2];
  EXPECT_EQ(last.link, kin::Link::Distal);
  EXPECT_GT(last.along_link_m, first.along_link_m + 0.005);
}

TEST(Planner, MirrorFingersStayMirroredThroughAChangeOfLink) {
  // The tin 3.2 mm nearer the palm than nominal, where a physical grasp seats it: F1 and F2 roll
  // from their distal links onto their proximal ones in the first step. They mirror each other
  // about the tin's mid-plane, so a grasp pose 20 um off that plane may part their plans by
  // about that much, not more: 10 counts (~15 um at the contact). Holding the object to the
  // distal links' old points instead tilted it about the palm normal: 85 counts apart at step 4.
  Scenario s = tin_scenario();
  s.pose.translation() = Eigen::Vector3d(2e-5, 1.3e-4, 0.10978);
  const Grasp g = nominal(s);
  const Plan plan = plan_path(s.object, g, translation({0.0, -0.004, 0.0}, 4));
  ASSERT_EQ(plan.waypoints.size(), 5u) << plan.truncation;
  ASSERT_EQ(plan.waypoints.front().contacts[0].link, kin::Link::Distal);
  ASSERT_EQ(plan.waypoints.back().contacts[0].link, kin::Link::Proximal);
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    const core::MotorCounts& c = plan.waypoints[i].counts;
    EXPECT_NEAR(c[0] - g.counts[0], c[1] - g.counts[1], 10) << "waypoint " << i;
  }
}

TEST(Planner, ErrorModelAtZeroIsExact) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  const ObjectPath path = translation({0.0, -0.01, 0.0}, 10);
  PlannerErrorModel zero;
  zero.seed = 1234;  // a seed alone changes nothing
  const Plan exact = plan_path(s.object, g, path);
  const Plan with_zero = plan_path(s.object, g, path, {}, zero);
  EXPECT_EQ(exact.trajectory(), with_zero.trajectory());
}

TEST(Planner, BiasShiftsEveryStepByTheBias) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  const ObjectPath path = translation({0.0, -0.01, 0.0}, 10);
  const Plan exact = plan_path(s.object, g, path);
  PlannerErrorModel biased;
  biased.bias_counts = -37.0;
  const Plan plan = plan_path(s.object, g, path, {}, biased);
  ASSERT_EQ(plan.waypoints.size(), exact.waypoints.size());
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(plan.waypoints[i].counts[k] - exact.waypoints[i].counts[k],
                -37 * static_cast<int>(i))
          << "waypoint " << i << " F" << k + 1;
    }
    EXPECT_EQ(plan.waypoints[i].counts[3], exact.waypoints[i].counts[3]);
  }
}

TEST(Planner, FingerBiasShiftsOnlyItsFingerOnTopOfTheCommonBias) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  const ObjectPath path = translation({0.0, -0.01, 0.0}, 10);
  const Plan exact = plan_path(s.object, g, path);
  PlannerErrorModel biased;
  biased.bias_counts = 5.0;
  biased.finger_bias_counts = {-40.0, 0.0, 12.0};
  EXPECT_FALSE(biased.is_exact());
  const Plan plan = plan_path(s.object, g, path, {}, biased);
  ASSERT_EQ(plan.waypoints.size(), exact.waypoints.size());
  const std::array<int, 3> per_step = {-35, 5, 17};
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(plan.waypoints[i].counts[k] - exact.waypoints[i].counts[k],
                per_step[k] * static_cast<int>(i))
          << "waypoint " << i << " F" << k + 1;
    }
  }
}

TEST(Planner, NoiseIsSeededAndHasTheRequestedSize) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  const ObjectPath path = translation(Eigen::Vector3d::Zero(), 400);  // increments = pure noise
  PlannerErrorModel noisy;
  noisy.noise_counts = 50.0;
  noisy.seed = 7;
  const Plan a = plan_path(s.object, g, path, {}, noisy);
  const Plan b = plan_path(s.object, g, path, {}, noisy);
  EXPECT_EQ(a.trajectory(), b.trajectory());
  noisy.seed = 8;
  const Plan c = plan_path(s.object, g, path, {}, noisy);
  EXPECT_NE(a.trajectory(), c.trajectory());

  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (std::size_t i = 1; i < a.waypoints.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      const double step = a.waypoints[i].counts[k] - a.waypoints[i - 1].counts[k];
      sum += step;
      sum_sq += step * step;
      ++n;
    }
  }
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(std_dev, 50.0, 5.0);  // 1200 rounded draws
  EXPECT_NEAR(mean, 0.0, 6.0);
}

TEST(Planner, SizeErrorPlansForTheBelievedObject) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  const ObjectPath path = translation({0.0, -0.01, 0.0}, 5);
  PlannerErrorModel larger;
  larger.size_error = 0.05;
  const Plan believed = plan_path(s.object, g, path, {}, larger);
  // The same as planning exactly for a tin 5 % larger in every dimension.
  Scenario big = s;
  big.object.shapes[0].size *= 1.05;
  const Plan exact_big = plan_path(big.object, g, path);
  ASSERT_EQ(believed.waypoints.size(), exact_big.waypoints.size());
  for (std::size_t i = 0; i < believed.waypoints.size(); ++i) {
    EXPECT_EQ(believed.waypoints[i].touch_counts, exact_big.waypoints[i].touch_counts);
  }
  const Plan exact = plan_path(s.object, g, path);
  EXPECT_NE(believed.waypoints.back().touch_counts, exact.waypoints.back().touch_counts);
}

TEST(Planner, InfeasiblePathThrowsNamingStepAndFinger) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  // Pulled 150 mm out of the hand along the palm normal: the fingers cannot follow by rolling.
  const ObjectPath path = translation({0.0, 0.0, 0.15}, 40);
  try {
    plan_path(s.object, g, path);
    FAIL() << "an infeasible path was planned";
  } catch (const PlanError& e) {
    EXPECT_GT(e.step(), 0);
    EXPECT_LT(e.step(), 40);
    EXPECT_GE(e.finger(), 1);
    EXPECT_LE(e.finger(), 3);
    const std::string what = e.what();
    EXPECT_NE(what.find("step " + std::to_string(e.step())), std::string::npos) << what;
    EXPECT_NE(what.find("finger F" + std::to_string(e.finger())), std::string::npos) << what;

    // Truncation instead: the plan stops before that step and says why.
    PlannerOptions truncate;
    truncate.on_unreachable = UnreachablePolicy::Truncate;
    const Plan plan = plan_path(s.object, g, path, truncate);
    EXPECT_TRUE(plan.truncated);
    EXPECT_EQ(plan.truncation, what);
    EXPECT_EQ(plan.planned_steps, 40);
    EXPECT_EQ(plan.waypoints.size(), static_cast<std::size_t>(e.step()));
    expect_on_surface(s, plan);
  }
}

TEST(Planner, GraspOfAnObjectInTheOpenFingersFails) {
  // The tin pushed into F3's open proximal link.
  Scenario s = tin_scenario();
  s.pose.translation() = Eigen::Vector3d(0.0, 0.06, 0.09);
  try {
    nominal_grasp(s.object, s.pose, 0.0);
    FAIL() << "a grasp was found for an object inside an open finger";
  } catch (const PlanError& e) {
    EXPECT_EQ(e.step(), 0);
    EXPECT_NE(std::string(e.what()).find("fully open"), std::string::npos) << e.what();
  }
}

TEST(Planner, InvalidInputsAreRejected) {
  const Scenario s = tin_scenario();
  const Grasp g = nominal(s);
  ObjectPath nan_path = translation({std::nan(""), 0.0, 0.0}, 3);
  EXPECT_THROW(plan_path(s.object, g, nan_path), std::invalid_argument);
  ObjectPath no_axis;
  no_axis.rotation_rad = 0.2;
  no_axis.rotation_axis = Eigen::Vector3d::Zero();
  EXPECT_THROW(plan_path(s.object, g, no_axis), std::invalid_argument);
  PlannerErrorModel negative_noise;
  negative_noise.noise_counts = -1.0;
  EXPECT_THROW(plan_path(s.object, g, translation({0, 0, 0}, 1), {}, negative_noise),
               std::invalid_argument);
  EXPECT_THROW(nominal_grasp(s.object, s.pose, -0.1), std::invalid_argument);
}

TEST(Planner, StepCountFromStepSizes) {
  ObjectPath path;
  path.translation_m = Eigen::Vector3d(0.0, 0.0105, 0.0);
  path.max_step_m = 0.001;
  EXPECT_EQ(path.step_count(), 11);
  path.rotation_rad = 0.3;
  path.max_step_rad = 0.01;
  EXPECT_EQ(path.step_count(), 30);
  path.steps = 4;
  EXPECT_EQ(path.step_count(), 4);
  EXPECT_EQ(ObjectPath{}.step_count(), 1);
}

TEST(Planner, DefaultSetupsArePlannable) {
  for (const objects::ObjectSpec& object : {test::tin(), test::ball(), test::block()}) {
    const PlanSetup setup = default_setup(object);
    const Grasp g{nominal_grasp(object, setup.object_pose, setup.spread_rad), setup.object_pose};
    const Plan plan = plan_path(object, g, setup.path);
    EXPECT_FALSE(plan.truncated) << object.name;
    EXPECT_LT(setup.path.translation_m.y(), 0.0) << object.name;  // towards F1/F2
    EXPECT_GT(plan.waypoints.size(), 2u) << object.name;
    expect_on_surface({object, setup.object_pose, setup.spread_rad}, plan);
  }
  EXPECT_NEAR(default_setup(test::ball()).spread_rad, std::numbers::pi / 3.0, 1e-12);
  EXPECT_EQ(default_setup(test::tin()).spread_rad, 0.0);
}

}  // namespace
}  // namespace fingerbench::sim
