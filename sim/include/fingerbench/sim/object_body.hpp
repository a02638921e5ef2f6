#pragma once
// The grasped object as Bullet bodies: one dynamic btRigidBody with a btCompoundShape of the
// ObjectSpec's primitives (its mass, COM and principal inertia), plus one dynamic sphere per loose
// inner mass; and the static table. Bodies are added to the world in a fixed order (shell, then
// inner masses in spec order) and removed in the destructor.
//
// Friction: Bullet combines two bodies' coefficients as their PRODUCT (capped at 10). The finger
// links carry friction 1.0 (hand_body.hpp), so the object's catalogue friction IS the effective
// finger-object μ. An inner ball gets friction inner.friction / object.friction so that the
// ball-shell μ is the catalogue's inner value. Rolling and spinning friction combine as
// a.rolling * b.friction + a.friction * b.rolling (Bullet 3.24), so against a finger (rolling 0,
// friction 1) the object's own rolling/spinning values apply.
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "fingerbench/objects/object_spec.hpp"
#include "fingerbench/sim/physics_config.hpp"

class btCollisionObject;
class btCollisionShape;
class btRigidBody;

namespace fingerbench::sim {

class World;

class ObjectBody {
 public:
  // pose_in_world: where the object frame (ObjectSpec's) starts. Throws std::invalid_argument on
  // a spec Bullet cannot simulate (no shapes, non-positive mass or inertia, NaN), naming the field.
  ObjectBody(World& world, const objects::ObjectSpec& spec, const Eigen::Isometry3d& pose_in_world);
  ~ObjectBody();
  ObjectBody(const ObjectBody&) = delete;
  ObjectBody& operator=(const ObjectBody&) = delete;

  // Object frame (not the COM frame) in world.
  Eigen::Isometry3d pose() const;
  Eigen::Vector3d linear_velocity_mps() const;
  std::size_t inner_mass_count() const { return inner_.size(); }
  Eigen::Vector3d inner_mass_position(std::size_t i) const;  // world
  const objects::ObjectSpec& spec() const { return spec_; }

  const btCollisionObject* shell() const;
  bool is_inner_mass(const btCollisionObject* o) const;

 private:
  World& world_;
  objects::ObjectSpec spec_;
  Eigen::Isometry3d com_in_object_;  // principal COM frame in the object frame
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;  // children first, compound last
  std::unique_ptr<btRigidBody> body_;
  std::vector<std::unique_ptr<btCollisionShape>> inner_shapes_;
  std::vector<std::unique_ptr<btRigidBody>> inner_;
};

class TableBody {
 public:
  TableBody(World& world, const TableConfig& config);
  ~TableBody();
  TableBody(const TableBody&) = delete;
  TableBody& operator=(const TableBody&) = delete;
  const btCollisionObject* body() const;

 private:
  World& world_;
  std::unique_ptr<btCollisionShape> shape_;
  std::unique_ptr<btRigidBody> body_;
};

}  // namespace fingerbench::sim
