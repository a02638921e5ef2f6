// Physics of the grasp: squeeze = torque limit, Coulomb hold/slip threshold, TorqueSwitch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "fingerbench/sim/trial.hpp"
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

// With a back-drivable drive (no worm lock), so that F3's contact moment is its motor's torque
// alone; the worm's part is tested below.
TEST(PhysicsGrasp, BlockedFingerSqueezesWithItsTorqueLimit) {
  double previous_total = 0.0;
  double first_ratio = 0.0;
  for (double tau : {0.2, 0.4, 0.8}) {
    SceneConfig config = tin_scene(0.5);
    config.hand.drive.worm_holding_torque_nm = 0.0;
    Scene scene(config);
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

// Lifts 50 mm after closing; returns how far the object slipped in the fingers (m) and the hand's
// normal-force sum (N) of the grasp as formed, just before the lift.
struct LiftResult {
  double slip_m;
  double normal_n;
};
LiftResult lift(double friction, double torque_nm) {
  constexpr double kLift = 0.05;
  Scene scene(tin_scene(friction));
  close_hand(scene, torque_nm, 1.2);
  const double z0 = scene.object_pose().translation().z();
  const double normal = scenes::total_hand_normal_force(scene);
  scene.hand().move_wrist_by(Eigen::Vector3d(0.0, 0.0, kLift), 0.05);
  scene.step_until(scene.time_s() + 1.6);
  return {kLift - (scene.object_pose().translation().z() - z0), normal};
}

// Coulomb: the fingers carry the weight when m g <= mu * sum(N). Below the requirement the object
// slides in the fingers; in Bullet it slides ~10 mm and then sticks again, because the sliding
// releases the tangential preload that closing left in the friction anchors and the normal forces
// redistribute (+20 %). So "slips" is judged as > 5 mm of slip, "holds" as < 2 mm.
TEST(PhysicsGrasp, LiftHoldsAboveAndSlipsBelowTheCoulombRequirement) {
  constexpr double kTorque = 0.15;
  const double weight = kMass * 9.81;
  const double n_ref = lift(0.5, kTorque).normal_n;
  const double mu_critical = weight / n_ref;  // m g = mu * sum(N)
  ASSERT_LT(mu_critical, 0.8);
  const LiftResult above = lift(1.15 * mu_critical, kTorque);
  const LiftResult below = lift(0.85 * mu_critical, kTorque);
  // mu does not change the grasp as formed, only what it can carry: the same N within 2 % with
  // glibc's FMA libm, within 4-10 % with its SSE2 variant (a CPU without FMA, e.g. the qemu
  // guest: GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX), hence 12 %, inside the 15 % margin.
  EXPECT_NEAR(above.normal_n, n_ref, 0.12 * n_ref);
  EXPECT_NEAR(below.normal_n, n_ref, 0.12 * n_ref);
  EXPECT_LT(above.slip_m, 0.002) << "mu " << 1.15 * mu_critical << " should hold";
  EXPECT_GT(below.slip_m, 0.005) << "mu " << 0.85 * mu_critical << " should slip";
}

// Coulomb's cone, isotropic: a contact's friction never exceeds mu times its normal force (a
// pyramid, the solver mode a lost flag falls back to, allows sqrt(2) times that on a diagonal),
// and an object sliding in the fingers has every touching finger at the bound.
TEST(PhysicsGrasp, FrictionStaysInsideTheConeAndReachesItWhileSliding) {
  constexpr double kTorque = 0.15;
  const double mu_critical = kMass * 9.81 / lift(0.5, kTorque).normal_n;
  Scene scene(tin_scene(0.85 * mu_critical));
  close_hand(scene, kTorque, 1.2);
  scene.hand().move_wrist_by(Eigen::Vector3d(0.0, 0.0, 0.05), 0.05);
  double most = 0.0;
  double least_while_sliding = 1.0;
  bool slid = false;
  double relative_z =
      scene.object_pose().translation().z() - scene.hand().palm_pose().translation().z();
  while (scene.time_s() < 2.8) {
    scene.step();
    const double now =
        scene.object_pose().translation().z() - scene.hand().palm_pose().translation().z();
    // Sliding: falling in the hand faster than 5 mm/s (0.02 mm in a 240 Hz step).
    const bool sliding = relative_z - now > 0.005 * scene.dt_s();
    relative_z = now;
    double least = 1.0;
    for (int f = 1; f <= core::kFingerCount; ++f) {
      const double use = scene.contacts().cone_use[static_cast<std::size_t>(f - 1)];
      most = std::max(most, use);
      if (scene.finger_touching(f)) least = std::min(least, use);
    }
    if (sliding) {
      slid = true;
      least_while_sliding = std::min(least_while_sliding, least);
    }
  }
  ASSERT_TRUE(slid) << "mu " << 0.85 * mu_critical << " should slip";
  EXPECT_LE(most, 1.0 + 1e-6);
  EXPECT_GT(least_while_sliding, 0.95);
}

TEST(PhysicsGrasp, TorqueSwitchLetsTheDistalWrapAfterBreakaway) {
  constexpr double kBreakaway = 0.4;
  for (bool above_breakaway : {false, true}) {
    SceneConfig config = tin_scene(0.5);
    config.hand.drive.breakaway_torque_nm = kBreakaway;
    Scene scene(config);
    double q2_at_breakaway = -1.0;
    scene.add_step_listener([&] {
      if (q2_at_breakaway < 0.0 && scene.hand().broken_away(3)) {
        q2_at_breakaway = scene.hand().joint_angles().proximal_rad[2];
      }
    });
    close_hand(scene, above_breakaway ? 2 * kBreakaway : 0.75 * kBreakaway, 1.8);
    const core::kinematics::JointAngles q = scene.hand().joint_angles();
    EXPECT_EQ(scene.hand().broken_away(3), above_breakaway);
    EXPECT_GT(scene.contacts().proximal_object_n[2], 0.0) << "the proximal is blocked";
    if (above_breakaway) {
      // The proximal stays about where it broke away (its clutch still presses it with the
      // breakaway torque, so it follows the object by a few centiradians as the distal wraps) ...
      EXPECT_NEAR(q.proximal_rad[2], q2_at_breakaway, 0.05);
      // ... while the distal keeps closing past the 1/3 coupling and wraps the object.
      EXPECT_GT(q.distal_rad[2], q.proximal_rad[2] / 3.0 + 0.1);
      EXPECT_GT(scene.contacts().distal_object_n[2], 0.0);
      // The slipping clutch presses the proximal with the breakaway torque.
      EXPECT_NEAR(scene.hand().proximal_drive_torque_nm(3), kBreakaway, 1e-6);
    } else {
      EXPECT_NEAR(q.distal_rad[2], q.proximal_rad[2] / 3.0, 2e-3) << "coupled at 1/3";
    }
  }
}

// Just above the breakaway torque (the grip-monotone check's 1.63 N*m against 1.5), a retarget
// after the lift to each motor's counts as read plus the proportional band at the ceiling keeps
// every finger squeezing on the tin (whose distals are blocked): a broken-away finger's counts are
// its motor's, which follow the distal, and the puck's PID acts on them, not on the proximal.
TEST(PhysicsGrasp, AGraspAboveTheBreakawayTorqueKeepsSqueezingAfterTheLiftsRetarget) {
  constexpr double kLift = 0.05;
  const FingerDriveConfig drive;
  const double limit = drive.breakaway_torque_nm * 1.63 / 1.5;
  Scene scene(tin_scene(0.5));
  close_hand(scene, limit);
  const double z0 = scene.object_pose().translation().z();
  scene.hand().move_wrist_by(Eigen::Vector3d(0.0, 0.0, kLift), 0.05);
  scene.step_until(scene.time_s() + 1.4);
  int broken = 0;
  for (int f = 1; f <= core::kFingerCount; ++f) broken += scene.hand().broken_away(f) ? 1 : 0;
  ASSERT_GT(broken, 0) << "no finger broke away at " << limit << " N*m";

  core::MotorCounts target = scene.hand().motor_counts();
  const std::int32_t band =
      core::kinematics::proximal_counts(drive.max_torque_limit_nm / drive.stiffness_nm_per_rad);
  for (int f = 0; f < core::kFingerCount; ++f) target[static_cast<std::size_t>(f)] += band;
  scene.hand().command_counts(target);
  scene.step_until(scene.time_s() + 1.5);

  for (int f = 1; f <= core::kFingerCount; ++f) {
    ASSERT_TRUE(scene.finger_touching(f)) << "finger " << f;
    const bool slipped = scene.hand().broken_away(f);
    EXPECT_NEAR(scene.hand().proximal_drive_torque_nm(f),
                slipped ? drive.breakaway_torque_nm : limit, 1e-6)
        << "finger " << f << (slipped ? " (broken away)" : "");
  }
  EXPECT_NEAR(scene.object_pose().translation().z() - z0, kLift, 0.002) << "held through the lift";
}

// The puck is a PID clamped at MT: with the finger stalled on the object, a raise of the limit is
// a raise of the squeeze, one for one, and no motion (PAPER:80).
TEST(PhysicsDrive, RaisingTheLimitOfAStalledFingerRaisesItsSqueezeNotItsAngle) {
  Scene scene(tin_scene(0.5));
  close_hand(scene, 0.3);
  const core::kinematics::JointAngles q_before = scene.hand().joint_angles();
  const double total_before = scenes::total_hand_normal_force(scene);
  for (int f = 1; f <= core::kFingerCount; ++f) scene.hand().set_torque_limit(f, 0.5);
  scene.step_until(scene.time_s() + 0.3);
  for (int f = 1; f <= core::kFingerCount; ++f) {
    const auto i = static_cast<std::size_t>(f - 1);
    EXPECT_NEAR(scene.hand().proximal_drive_torque_nm(f), 0.5, 1e-6) << "finger " << f;
    EXPECT_NEAR(scene.hand().joint_angles().proximal_rad[i], q_before.proximal_rad[i], 0.01)
        << "pressure, not motion: finger " << f;
  }
  // The same contacts, so the squeeze scales with the torque.
  EXPECT_NEAR(scenes::total_hand_normal_force(scene) / total_before, 0.5 / 0.3, 0.1 * 0.5 / 0.3);
}

// A finger stalled less than limit / stiffness short of its target still squeezes with its limit:
// the PID's integral winds up until the output is clamped.
TEST(PhysicsDrive, AFingerStalledJustShortOfItsTargetWindsUpToItsLimit) {
  Scene scene(tin_scene(0.5));
  close_hand(scene, 0.4);
  core::MotorCounts target = scene.hand().motor_counts();
  for (int f = 0; f < core::kFingerCount; ++f) target[static_cast<std::size_t>(f)] += 100;
  scene.hand().command_counts(target);
  scene.step_until(scene.time_s() + 0.5);
  const double p_only_nm =
      scene.hand().config().drive.stiffness_nm_per_rad * core::kinematics::proximal_rad(100);
  ASSERT_LT(p_only_nm, 0.4) << "100 counts must be inside the proportional band";
  for (int f = 1; f <= core::kFingerCount; ++f)
    EXPECT_NEAR(scene.hand().proximal_drive_torque_nm(f), 0.4, 1e-6) << "finger " << f;
}

// F3 closed on the tin with a light limit (0.1 N*m), then F1 and F2 raised to 0.8 N*m.
std::unique_ptr<Scene> f3_under_squeeze(double worm_holding_torque_nm) {
  SceneConfig config = tin_scene(0.5);
  config.hand.drive.worm_holding_torque_nm = worm_holding_torque_nm;
  auto scene = std::make_unique<Scene>(config);
  close_hand(*scene, 0.1);
  scene->hand().set_torque_limit(1, 0.8);
  scene->hand().set_torque_limit(2, 0.8);
  return scene;
}

// The worm drive is not back-drivable: F3 closed with a light limit is not pushed open by F1 and
// F2 squeezing 8x harder, while a back-drivable drive (worm_holding_torque_nm = 0) gives way.
TEST(PhysicsDrive, TheWormHoldsAFingerAgainstLoadsAboveItsLimit) {
  for (double holding_nm : {10.0, 0.0}) {
    std::unique_ptr<Scene> squeezed = f3_under_squeeze(holding_nm);
    Scene& scene = *squeezed;
    const double q3 = scene.hand().joint_angles().proximal_rad[2];
    scene.step_until(scene.time_s() + 1.0);
    const double opened = q3 - scene.hand().joint_angles().proximal_rad[2];
    if (holding_nm > 0.0)
      EXPECT_LT(opened, 0.002) << "the worm must hold F3";
    else
      EXPECT_GT(opened, 0.02) << "a back-drivable F3 gives way";
  }
}

// Driven open, the worm still does not back-drive: F3 commanded 200 counts open while F1 and F2
// squeeze 8x harder opens at its motor's pace and stops at its target, where a back-drivable
// drive is pushed open past it (the old model, bounded by the PID's output near its target, was
// pushed ~700 counts open in one tactile frame, the chatter of the task's pressures).
TEST(PhysicsDrive, AFingerDrivenOpenOpensAtItsMotorsPaceNotTheLoads) {
  for (double holding_nm : {10.0, 0.0}) {
    std::unique_ptr<Scene> squeezed = f3_under_squeeze(holding_nm);
    Scene& scene = *squeezed;
    core::MotorCounts target = scenes::close_all();  // F1 and F2 keep squeezing
    const std::int32_t f3_start = scene.hand().motor_counts()[2];
    constexpr std::int32_t kOpen = 200;
    target[2] = f3_start - kOpen;
    scene.hand().command_counts(target);
    // The motor's pace: the velocity row's law, v = speed_gain * error, at most this in a frame.
    const double gain = scene.hand().config().drive.speed_gain_per_s;
    const double frame_s = 1.0 / 30.0;
    const double first_frame_counts = kOpen * (1.0 - std::exp(-gain * frame_s));
    scene.step_until(scene.time_s() + frame_s);
    const std::int32_t after_frame = f3_start - scene.hand().motor_counts()[2];
    scene.step_until(scene.time_s() + 1.0);
    const std::int32_t after_1s = f3_start - scene.hand().motor_counts()[2];
    if (holding_nm > 0.0) {
      EXPECT_LE(after_frame, first_frame_counts * 1.2 + 10) << "opens no faster than its motor";
      EXPECT_NEAR(after_1s, kOpen, 30) << "stops at its target under the squeeze";
      EXPECT_GT(scenes::total_hand_normal_force(scene), 1.0) << "still squeezed";
    } else {
      EXPECT_GT(after_1s, 3 * kOpen) << "a back-drivable F3 is pushed open past its target";
    }
  }
}

// The catalogue's box, grasped from above on a pedestal: the closing fingertips pass under the
// box within 20 mm of its axis. On a 20 mm pedestal all three fingers close on the box and it
// rises with the palm; on a 40 mm one they stall on the pedestal before touching it (measured:
// ~106,500 counts, no force on the box) and it is caught during the lift by two fingers, 9 mm
// late.
TEST(PhysicsGrasp, TheBoxsPedestalMustLetTheFingertipsPassUnderTheBox) {
  for (const char* half_extent_m : {"0.01", "0.02"}) {
    TrialRequest request;
    request.scenario = "default";
    request.overrides = {{"object", "box-lead-ball"},  {"hand.presentation", "top"},
                         {"hand.spread_deg", "0"},     {"table.half_extent_m", half_extent_m},
                         {"table.thickness_m", "0.2"}, {"policy", "open-loop"}};
    int pressing = 0;
    double lag_mm = 0.0;
    request.task_driver = [&](TaskPhase& phase) {
      Scene& scene = phase.scene;
      for (int f = 1; f <= core::kFingerCount; ++f)
        pressing += scene.finger_normal_force_n(f) > 0.5 ? 1 : 0;
      const double rise = scene.object_pose().translation().z() - phase.object_z_before_lift_m;
      lag_mm = 1e3 * (scene.hand().wrist_offset_m().z() - rise);
      return TaskPhaseResult{};
    };
    run_trial(request);
    if (std::string(half_extent_m) == "0.01") {
      EXPECT_EQ(pressing, 3) << "all three fingers on the box";
      EXPECT_LT(std::abs(lag_mm), 1.0) << "the box rises with the palm";
    } else {
      EXPECT_TRUE(pressing < 3 && lag_mm > 5.0)
          << "on the 40 mm pedestal the grasp was expected to miss: " << pressing
          << " fingers pressing, lag " << lag_mm << " mm";
    }
  }
}

}  // namespace
}  // namespace fingerbench::sim
