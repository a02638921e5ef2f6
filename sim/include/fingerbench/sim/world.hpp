#pragma once
// A fresh Bullet btMultiBodyDynamicsWorld (double precision) with the solver settings that gave
// stable grasps: 50 iterations, split impulse OFF (so multibody joint corrections are applied),
// one fixed internal step per call (stepSimulation(dt, 0)). Build a new World for every trial:
// Bullet's manifold pool keeps stale impulses across body removal, which breaks determinism.
#include <cstdint>
#include <memory>

#include "fingerbench/sim/physics_config.hpp"

class btBroadphaseInterface;
class btCollisionDispatcher;
class btDefaultCollisionConfiguration;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;

namespace fingerbench::sim {

// Collision groups (bit masks for Bullet's broadphase filter). Hand links collide with the object
// and the table only (no self-collision: the real fingers cannot reach each other's links in the
// grasps studied, and excluding them removes a source of jitter).
namespace collision_group {
inline constexpr int kObject = 1 << 6;
inline constexpr int kTable = 1 << 7;
inline constexpr int kHand = 1 << 8;
inline constexpr int kInnerMass = 1 << 9;
inline constexpr int kNone = 1 << 10;  // links that carry no geometry (wrist, knuckles)
}  // namespace collision_group

class World {
 public:
  explicit World(const PhysicsConfig& config);  // validates config
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Exactly one internal step of dt_s(); adds its wall time to stepping_wall_s().
  void step();

  double dt_s() const { return dt_s_; }
  std::uint64_t steps() const { return steps_; }
  double time_s() const { return static_cast<double>(steps_) * dt_s_; }
  // Wall time spent inside Bullet's stepSimulation since construction.
  double stepping_wall_s() const { return stepping_wall_s_; }
  const PhysicsConfig& config() const { return config_; }

  btMultiBodyDynamicsWorld& bullet() { return *world_; }
  const btMultiBodyDynamicsWorld& bullet() const { return *world_; }

 private:
  PhysicsConfig config_;
  double dt_s_;
  std::uint64_t steps_ = 0;
  double stepping_wall_s_ = 0.0;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
};

}  // namespace fingerbench::sim
