// Same scenario twice in one process, each in a fresh scene: bit-identical poses.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <cstdint>
#include <cstring>

#include "physics_scenes.hpp"

namespace fingerbench::sim {
namespace {

// FNV-1a over raw bytes.
void hash_bytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
}

void hash_pose(std::uint64_t& h, const Eigen::Isometry3d& t) {
  hash_bytes(h, t.matrix().data(), sizeof(double) * 16);
}

// Close, lift and hold the box with a loose ball (the most chaotic scene); hash every link and
// body pose at the end.
std::uint64_t run_box_scene(double torque_offset_nm = 0.0) {
  const objects::ObjectSpec box =
      scenes::box_with_ball(Eigen::Vector3d(0.08, 0.08, 0.1), 0.006, 0.15, 0.015, 0.16, 0.6);
  Scene scene(scenes::side_grasp_scene(box, 0.05, 0.04));
  for (int f = 1; f <= core::kFingerCount; ++f)
    scene.hand().set_torque_limit(f, 0.6 + torque_offset_nm);
  scene.hand().command_counts(scenes::close_all());
  scene.step_until(1.0);
  scene.hand().move_wrist_by(Eigen::Vector3d(0.02, 0.0, 0.05), 0.1);
  scene.step_until(1.8);
  std::uint64_t h = 14695981039346656037ULL;
  hash_pose(h, scene.object_pose());
  for (const Eigen::Vector3d& p : scene.inner_mass_positions()) {
    hash_bytes(h, p.data(), sizeof(double) * 3);
  }
  const btMultiBody& mb = scene.hand().multibody();
  for (int i = 0; i < mb.getNumLinks(); ++i) {
    const btTransform& t = mb.getLink(i).m_collider->getWorldTransform();
    btScalar m[16];
    t.getOpenGLMatrix(m);
    hash_bytes(h, m, sizeof(m));
  }
  const core::MotorCounts c = scene.hand().motor_counts();
  hash_bytes(h, c.data(), sizeof(c));
  return h;
}

TEST(PhysicsDeterminism, SameScenarioTwiceGivesBitIdenticalPoses) {
  const std::uint64_t first = run_box_scene();
  const std::uint64_t second = run_box_scene();
  EXPECT_EQ(first, second);
}

TEST(PhysicsDeterminism, ADifferentInputGivesADifferentHash) {
  // Guards the hash itself: one puck torque unit (1/160 N*m) more squeeze must show.
  EXPECT_NE(run_box_scene(0.0), run_box_scene(1.0 / 160.0));
}

TEST(PhysicsDeterminism, TorqueLimitsTakeEffectInPuckUnits) {
  // 0.6 N*m is 96 MT units; 0.602 rounds to the same unit, so the drive does exactly the same
  // (as a real puck, which only takes whole MT units), while 0.604 rounds to 97.
  EXPECT_EQ(run_box_scene(0.0), run_box_scene(0.002));
  EXPECT_NE(run_box_scene(0.0), run_box_scene(0.004));
  Scene scene(scenes::side_grasp_scene(
      scenes::box_with_ball(Eigen::Vector3d(0.08, 0.08, 0.1), 0.006, 0.15, 0.015, 0.16, 0.6), 0.05,
      0.04));
  scene.hand().set_torque_limit(1, 1.02);         // 163.2 units
  EXPECT_EQ(scene.hand().torque_limit(1), 1.02);  // what was asked for, as the host keeps it
  EXPECT_EQ(scene.hand().applied_torque_limit(1), 163.0 / 160.0);
}

}  // namespace
}  // namespace fingerbench::sim
