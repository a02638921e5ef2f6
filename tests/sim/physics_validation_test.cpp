// Invalid or NaN parameters give clear errors naming the field, before any stepping.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "fingerbench/sim/sim_clock.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "physics_scenes.hpp"

namespace fingerbench::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SceneConfig valid_scene() {
  return scenes::side_grasp_scene(scenes::cylinder(0.038, 0.113, 0.44, 0.5), 0.0565, 0.038);
}

// Expects construction of a scene from `config` to throw a message containing `field`.
void expect_scene_error(const SceneConfig& config, const std::string& field) {
  try {
    Scene scene(config);
    FAIL() << "no error for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(PhysicsValidation, BadPhysicsSettingsNameTheField) {
  SceneConfig c = valid_scene();
  c.physics.rate_hz = kNaN;
  expect_scene_error(c, "PhysicsConfig.rate_hz");
  c = valid_scene();
  c.physics.solver_iterations = 0;
  expect_scene_error(c, "PhysicsConfig.solver_iterations");
  c = valid_scene();
  c.table.friction = -1.0;
  expect_scene_error(c, "TableConfig.friction");
}

TEST(PhysicsValidation, BadObjectsNameTheField) {
  SceneConfig c = valid_scene();
  c.object.mass_kg = kNaN;
  expect_scene_error(c, "field 'mass'");
  c = valid_scene();
  c.object.friction = -0.1;
  expect_scene_error(c, "field 'friction'");
  c = valid_scene();
  c.object.shapes.clear();
  expect_scene_error(c, "field 'shapes'");
  c = valid_scene();
  c.object.shapes[0].size.x() = 0.0;
  expect_scene_error(c, "shapes[0].size.x");
  c = valid_scene();
  c.object_pose.translation().x() = kNaN;
  expect_scene_error(c, "field 'pose'");
}

TEST(PhysicsValidation, BadHandParametersNameTheField) {
  SceneConfig c = valid_scene();
  c.hand.drive.breakaway_torque_nm = kNaN;
  expect_scene_error(c, "HandConfig.drive.breakaway_torque_nm");
  c = valid_scene();
  c.hand.masses.distal_kg = 0.0;
  expect_scene_error(c, "HandConfig.masses.distal_kg");
  c = valid_scene();
  c.hand.geometry.a2_m = -0.07;
  expect_scene_error(c, "HandConfig.geometry.a2_m");
}

TEST(PhysicsValidation, BadCommandsThrowOrLatchAFault) {
  Scene scene(valid_scene());
  SimHand hand(scene, SimHandConfig{});
  EXPECT_THROW(hand.set_torque_limit(1, kNaN), std::invalid_argument);
  EXPECT_THROW(hand.set_torque_limit(1, -0.1), std::invalid_argument);
  EXPECT_THROW(hand.set_torque_limit(4, 0.5), std::invalid_argument);
  EXPECT_THROW(scene.hand().move_wrist_by(Eigen::Vector3d(0, 0, kNaN), 0.1), std::invalid_argument);
  SimClock clock(scene);
  EXPECT_THROW(clock.sleep_until(kNaN), std::invalid_argument);
  EXPECT_FALSE(hand.fault());
  hand.set_torque_limit(2, 1e3);  // above the ceiling: clamped, and the hand reports it
  EXPECT_EQ(hand.fault().fault, core::HandFault::TorqueOverLimit);
  EXPECT_EQ(hand.fault().motor, 1);
  EXPECT_EQ(hand.torque_limit(2), scene.hand().config().drive.max_torque_limit_nm);
}

}  // namespace
}  // namespace fingerbench::sim
