// Physics of the grasp: squeeze = torque limit, Coulomb hold/slip threshold, TorqueSwitch.
#include <gtest/gtest.h>

#include "physics_scenes.hpp"

namespace fingerbench::sim {
namespace {

constexpr double kRadius = 0.038;
constexpr double kHalfHeight = 0.0565;
constexpr double kMass = 0.44;

SceneConfig tin_scene(double friction) {
  return scenes::side_grasp_scene(scenes::cylinder(kRadius, 2 * kHalfHeight, kMass, friction),
                                  kHalfHeight, kRadius);
}

void close_hand(Scene& scene, double torque_nm, double until_s = 1.5) {
  for (int f = 1; f <= core::kFingerCount; ++f) scene.hand().set_torque_limit(f, torque_nm);
  scene.hand().command_counts(scenes::close_all());
  scene.step_until(until_s);
}

TEST(PhysicsGrasp, BlockedFingerSqueezesWithItsTorqueLimit) {
  double previous_total = 0.0;
  double first_ratio = 0.0;
  for (double tau : {0.2, 0.4, 0.8}) {
    Scene scene(tin_scene(0.5));
    close_hand(scene, tau);
    for (int f = 1; f <= core::kFingerCount; ++f) {
      ASSERT_TRUE(scene.finger_touching(f)) << "finger " << f << " tau " << tau;
      // The motor is stalled at its limit and the contact moment about the joint balances it.
      EXPECT_NEAR(scene.hand().proximal_drive_torque_nm(f), tau, 1e-6 * tau);
    }
    // F3 touches with its proximal link only: its moment is exactly the torque (= force * lever).
    ASSERT_EQ(scene.contacts().distal_object_n[2], 0.0);
    EXPECT_NEAR(scenes::contact_moment_about_proximal(scene, 3), tau, 0.03 * tau);
    const double total = scenes::total_hand_normal_force(scene);
    EXPECT_GT(total, previous_total * 1.5) << "squeeze must grow with the torque limit";
    const double ratio = total / tau;  // linear in tau: the same lever arms
    if (first_ratio == 0.0) first_ratio = ratio;
    EXPECT_NEAR(ratio, first_ratio, 0.1 * first_ratio) << "tau " << tau;
    previous_total = total;
  }
}

// Lifts 50 mm after closing; returns how far the object rose (m) and the normal-force sum just
// before the lift (N).
struct LiftResult {
  double rise_m;
  double normal_n;
};
LiftResult lift(double friction, double torque_nm) {
  Scene scene(tin_scene(friction));
  close_hand(scene, torque_nm, 1.2);
  const double z0 = scene.object_pose().translation().z();
  const double normal = scenes::total_hand_normal_force(scene);
  scene.hand().move_wrist_by(Eigen::Vector3d(0.0, 0.0, 0.05), 0.05);
  scene.step_until(scene.time_s() + 1.6);
  return {scene.object_pose().translation().z() - z0, normal};
}

TEST(PhysicsGrasp, LiftHoldsAboveAndSlipsBelowTheCoulombRequirement) {
  constexpr double kTorque = 0.15;
  const double weight = kMass * 9.81;
  const double n_ref = lift(0.5, kTorque).normal_n;
  const double mu_critical = weight / n_ref;  // m g = mu * sum(N)
  ASSERT_LT(mu_critical, 0.8);
  const LiftResult above = lift(1.15 * mu_critical, kTorque);
  const LiftResult below = lift(0.85 * mu_critical, kTorque);
  EXPECT_GT(1.15 * mu_critical * above.normal_n, weight);  // still above with its own N
  EXPECT_LT(0.85 * mu_critical * below.normal_n, weight);
  EXPECT_GT(above.rise_m, 0.045) << "mu " << 1.15 * mu_critical << " should hold";
  EXPECT_LT(below.rise_m, 0.025) << "mu " << 0.85 * mu_critical << " should slip";
}

TEST(PhysicsGrasp, TorqueSwitchLetsTheDistalWrapAfterBreakaway) {
  for (bool above_breakaway : {false, true}) {
    SceneConfig config = tin_scene(0.5);
    config.hand.drive.breakaway_torque_nm = 0.4;
    Scene scene(config);
    close_hand(scene, above_breakaway ? 0.8 : 0.3, 0.9);
    const core::kinematics::JointAngles q0 = scene.hand().joint_angles();
    scene.step_until(1.8);
    const core::kinematics::JointAngles q1 = scene.hand().joint_angles();
    EXPECT_EQ(scene.hand().broken_away(3), above_breakaway);
    EXPECT_NEAR(q1.proximal_rad[2], q0.proximal_rad[2], 0.01) << "the blocked proximal stays";
    if (above_breakaway) {
      EXPECT_GT(q1.distal_rad[2], q1.proximal_rad[2] / 3.0 + 0.1) << "the distal keeps closing";
      EXPECT_GT(scene.contacts().distal_object_n[2], 0.0) << "and wraps the object";
      // The slipping clutch presses the proximal with the breakaway torque.
      EXPECT_NEAR(scene.hand().proximal_drive_torque_nm(3), 0.4, 1e-6);
    } else {
      EXPECT_NEAR(q1.distal_rad[2], q1.proximal_rad[2] / 3.0, 2e-3) << "coupled at 1/3";
    }
  }
}

}  // namespace
}  // namespace fingerbench::sim
