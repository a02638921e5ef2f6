#pragma once
// One trial's physics: a fresh World with (in this insertion order) the static table, the object
// (shell, inner masses) and the BH8-280 on its wrist. Scene::step() is one physics step:
//   hand drives -> Bullet stepSimulation(dt, 0) -> contact sweep (applied impulse / dt, read after
//   the solver) -> TorqueSwitch update -> step listeners (SimHand's 30 Hz tactile sampler, the
//   trial runner's per-step hook), in registration order.
// Ground truth for the trial runner (drop detection, slip, metrics) is read here, never from the
// tactile signal. Build a new Scene per trial: same config -> bit-identical trajectory.
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "fingerbench/objects/object_spec.hpp"
#include "fingerbench/sim/hand_body.hpp"
#include "fingerbench/sim/hand_config.hpp"
#include "fingerbench/sim/object_body.hpp"
#include "fingerbench/sim/physics_config.hpp"
#include "fingerbench/sim/world.hpp"

namespace fingerbench::sim {

struct SceneConfig {
  PhysicsConfig physics{};
  TableConfig table{};
  HandConfig hand{};
  objects::ObjectSpec object{};
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // object frame in world
  // A finger "touches" the object when one of its contact points is within this distance
  // (Bullet keeps manifold points up to ~2 cm apart; those carry no force).
  double touch_distance_m = 0.001;
};

class Scene {
 public:
  explicit Scene(const SceneConfig& config);  // throws std::invalid_argument on a bad config
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  void step();
  // Steps until time_s() >= t_s (no step when already there).
  void step_until(double t_s);
  double time_s() const { return world_->time_s(); }
  double dt_s() const { return world_->dt_s(); }
  std::uint64_t steps() const { return world_->steps(); }
  // Wall time spent inside Bullet's stepSimulation (the framework's overhead is the rest).
  double stepping_wall_s() const { return world_->stepping_wall_s(); }

  HandBody& hand() { return *hand_; }
  const HandBody& hand() const { return *hand_; }
  const ObjectBody& object() const { return *object_; }
  World& world() { return *world_; }
  const SceneConfig& config() const { return config_; }

  // ---- ground truth (after the last step) --------------------------------------------------
  const HandContactForces& contacts() const { return contacts_; }
  Eigen::Isometry3d object_pose() const { return object_->pose(); }
  std::vector<Eigen::Vector3d> inner_mass_positions() const;
  double finger_normal_force_n(int finger) const;  // proximal + distal vs the object, N
  bool finger_touching(int finger) const;
  bool any_finger_touching() const;
  Eigen::Isometry3d fingertip_pose(int finger) const { return hand_->fingertip_pose(finger); }

  // ---- hooks -------------------------------------------------------------------------------
  using StepListener = std::function<void()>;
  // Called after every step, in registration order. Returns an id for remove_step_listener.
  std::size_t add_step_listener(StepListener listener);
  void remove_step_listener(std::size_t id);

 private:
  void sweep_contacts();

  SceneConfig config_;
  std::unique_ptr<World> world_;  // first: destroyed last
  std::unique_ptr<TableBody> table_;
  std::unique_ptr<ObjectBody> object_;
  std::unique_ptr<HandBody> hand_;
  HandContactForces contacts_{};
  std::vector<std::pair<std::size_t, StepListener>> listeners_;
  std::size_t next_listener_id_ = 1;
};

}  // namespace fingerbench::sim
