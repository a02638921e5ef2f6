// The multibody agrees with core::kinematics; SimHand/SimClock behave as core::Hand/Clock.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <algorithm>

#include "fingerbench/sim/sim_clock.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "physics_scenes.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

SceneConfig tin_scene() {
  return scenes::side_grasp_scene(scenes::cylinder(0.038, 0.113, 0.44, 0.5), 0.0565, 0.038);
}

// The hand 0.3 m above the object and the table: the fingers move freely.
SceneConfig free_scene() {
  SceneConfig c = tin_scene();
  c.hand.mount.translation().z() += 0.3;
  return c;
}

TEST(SimHandKinematics, MultibodyLinkPosesMatchCoreKinematics) {
  Scene scene(free_scene());
  btMultiBody& mb = scene.hand().multibody();
  kin::JointAngles q;
  q.spread_rad = 0.7;
  q.proximal_rad = {0.3, 1.1, 1.9};
  q.distal_rad = {0.1, 0.5, 0.8};
  mb.setJointPos(HandBody::knuckle_link(1), q.spread_rad);
  mb.setJointPos(HandBody::knuckle_link(2), q.spread_rad);
  for (int f = 1; f <= 3; ++f) {
    mb.setJointPos(HandBody::proximal_link(f), q.proximal_rad[static_cast<std::size_t>(f - 1)]);
    mb.setJointPos(HandBody::distal_link(f), q.distal_rad[static_cast<std::size_t>(f - 1)]);
  }
  btAlignedObjectArray<btQuaternion> sq;
  btAlignedObjectArray<btVector3> sv;
  mb.forwardKinematics(sq, sv);
  mb.updateCollisionObjectWorldTransforms(sq, sv);
  const kin::HandGeometry& g = scene.hand().config().geometry;
  const Eigen::Isometry3d palm = scene.hand().config().mount;
  EXPECT_TRUE(scene.hand().palm_pose().isApprox(palm, 1e-12));
  for (int f = 1; f <= 3; ++f) {
    for (auto [link, index, length] :
         {std::tuple{kin::Link::Proximal, HandBody::proximal_link(f), g.a2_m},
          std::tuple{kin::Link::Distal, HandBody::distal_link(f), g.a3_m}}) {
      // The collider box sits at the link's centre on its x axis, in the kinematic frame.
      const Eigen::Isometry3d expected =
          palm * kin::link_pose(g, f, link, q) * Eigen::Translation3d(0.5 * length, 0.0, 0.0);
      const btTransform& t = mb.getLink(index).m_collider->getWorldTransform();
      Eigen::Isometry3d actual = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r) {
        actual.translation()[r] = t.getOrigin()[r];
        for (int col = 0; col < 3; ++col) actual.linear()(r, col) = t.getBasis()[r][col];
      }
      EXPECT_TRUE(actual.isApprox(expected, 1e-9)) << "finger " << f << " link " << index;
    }
  }
}

TEST(SimHandKinematics, FreeFingersReachTheirTargetsWithTheDistalCoupledAtOneThird) {
  Scene scene(free_scene());
  SimHand hand(scene, SimHandConfig{});
  SimClock clock(scene);
  const core::MotorCounts target{kin::proximal_counts(0.6), kin::proximal_counts(1.2),
                                 kin::proximal_counts(1.8), kin::spread_counts(0.5)};
  hand.command_positions(target);
  clock.sleep_until(2.0);
  const core::MotorCounts got = hand.positions();
  // Gravity droop of the P loop: a few hundred counts of 199 111 at most.
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(got[m], target[m], 400) << "motor " << m;
  const kin::JointAngles q = scene.hand().joint_angles();
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(q.distal_rad[k], q.proximal_rad[k] / 3.0, 1e-3);
}

TEST(SimHandKinematics, WristLiftsThePalmByTheCommandedDistance) {
  Scene scene(free_scene());
  const Eigen::Vector3d start = scene.hand().palm_pose().translation();
  scene.hand().move_wrist_by(Eigen::Vector3d(0.01, 0.0, 0.08), 0.1);
  EXPECT_TRUE(scene.hand().wrist_moving());
  scene.step_until(2.0);
  EXPECT_FALSE(scene.hand().wrist_moving());
  const Eigen::Vector3d moved = scene.hand().palm_pose().translation() - start;
  EXPECT_NEAR(moved.x(), 0.01, 1e-4);
  EXPECT_NEAR(moved.z(), 0.08, 1e-4);
}

TEST(SimHand, SamplesTactileFramesAtTheSensorRateWithGraspPressure) {
  Scene scene(tin_scene());
  SimHand hand(scene, SimHandConfig{});
  SimClock clock(scene);
  EXPECT_EQ(hand.tactile().seq, 1u);  // the frame at t = 0
  for (int f = 1; f <= 3; ++f) hand.set_torque_limit(f, 0.5);
  hand.command_positions(scenes::close_all());
  clock.sleep_until(1.0);
  EXPECT_EQ(hand.tactile().seq, 31u);  // 30 Hz: one frame per 8 steps at 240 Hz
  EXPECT_DOUBLE_EQ(hand.tactile().time_s, 1.0);
  const core::FingerValues p =
      core::finger_max_pressure(hand.tactile_layout(), hand.tactile().pressures_kpa);
  for (int k = 0; k < 3; ++k) EXPECT_GT(p[static_cast<std::size_t>(k)], 0.0) << "finger " << k + 1;
  // The pad forces handed to the tactile model are the scene's link forces.
  const std::size_t f3_inner = hand.tactile_layout().find_pad("F3-inner");
  ASSERT_LT(f3_inner, hand.tactile_layout().pads().size());
  EXPECT_DOUBLE_EQ(hand.pad_link_forces_n()[f3_inner], scene.contacts().proximal_object_n[2]);
  // A torque increment raises the squeeze of that finger (F1: stalled at its limit, while F3,
  // opposing F1 and F2, is held by its worm at more than its own limit).
  const double before = scene.finger_normal_force_n(1);
  hand.increment_torque(1, 0.2);
  clock.sleep_until(1.5);
  EXPECT_GT(scene.finger_normal_force_n(1), before * 1.2);
  // make_safe keeps the targets (the grasp is held, not released).
  const core::MotorCounts targets = scene.hand().commanded_counts();
  hand.make_safe();
  EXPECT_EQ(scene.hand().commanded_counts(), targets);
}

}  // namespace
}  // namespace fingerbench::sim
