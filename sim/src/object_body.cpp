#include "fingerbench/sim/object_body.hpp"

#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bullet_eigen.hpp"
#include "fingerbench/sim/world.hpp"

namespace fingerbench::sim {
namespace {

using detail::to_bt;
using detail::to_eigen;

constexpr double kMaxBulletFriction = 10.0;  // Bullet caps combined friction at 10

std::string where(const objects::ObjectSpec& spec, const std::string& field) {
  std::string file = spec.source_file.empty() ? std::string("<code>") : spec.source_file;
  return file + ": object '" + spec.name + "' field '" + field + "'";
}

void require_positive(const objects::ObjectSpec& spec, const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream s;
    s << where(spec, field) << " = " << v << ": must be a finite number > 0";
    throw std::invalid_argument(s.str());
  }
}

void require_non_negative(const objects::ObjectSpec& spec, const std::string& field, double v) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream s;
    s << where(spec, field) << " = " << v << ": must be a finite number >= 0";
    throw std::invalid_argument(s.str());
  }
}

void validate_spec(const objects::ObjectSpec& spec) {
  if (spec.shapes.empty()) {
    throw std::invalid_argument(where(spec, "shapes") + ": the object has no primitives");
  }
  require_positive(spec, "mass", spec.mass_kg);
  for (int i = 0; i < 3; ++i) {
    require_positive(spec, "inertia[" + std::to_string(i) + "]", spec.inertia_diag_kgm2[i]);
    if (!std::isfinite(spec.com_m[i])) {
      throw std::invalid_argument(where(spec, "com") + ": not finite");
    }
  }
  if (!spec.inertia_axes.allFinite() ||
      !(spec.inertia_axes * spec.inertia_axes.transpose()).isIdentity(1e-6)) {
    throw std::invalid_argument(where(spec, "inertia_axes") + ": not a rotation matrix");
  }
  require_non_negative(spec, "friction", spec.friction);
  require_non_negative(spec, "rolling_friction", spec.rolling_friction);
  require_non_negative(spec, "spinning_friction", spec.spinning_friction);
  require_non_negative(spec, "restitution", spec.restitution);
  for (std::size_t i = 0; i < spec.shapes.size(); ++i) {
    const objects::Primitive& p = spec.shapes[i];
    const std::string f = "shapes[" + std::to_string(i) + "].size";
    require_positive(spec, f + ".x", p.size.x());
    if (p.kind == objects::ShapeKind::Box) require_positive(spec, f + ".y", p.size.y());
    if (p.kind != objects::ShapeKind::Sphere) require_positive(spec, f + ".z", p.size.z());
    if (!p.pose.matrix().allFinite()) {
      throw std::invalid_argument(where(spec, "shapes[" + std::to_string(i) + "].pose") +
                                  ": not finite");
    }
  }
  for (std::size_t i = 0; i < spec.inner_masses.size(); ++i) {
    const objects::InnerMass& m = spec.inner_masses[i];
    const std::string f = "inner_masses[" + std::to_string(i) + "].";
    require_positive(spec, f + "radius", m.radius_m);
    require_positive(spec, f + "mass", m.mass_kg);
    require_non_negative(spec, f + "friction", m.friction);
    require_non_negative(spec, f + "rolling_friction", m.rolling_friction);
    require_non_negative(spec, f + "restitution", m.restitution);
    if (!m.start_position_m.allFinite()) {
      throw std::invalid_argument(where(spec, f + "start_position") + ": not finite");
    }
  }
}

// Margins stay at the constructors' defaults (setSafeMargin): an explicit 0.04 m margin on
// centimetre shapes blew the simulation up in the notes.
std::unique_ptr<btCollisionShape> make_shape(const objects::Primitive& p) {
  switch (p.kind) {
    case objects::ShapeKind::Box:
      return std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(0.5 * p.size)));
    case objects::ShapeKind::Sphere:
      return std::make_unique<btSphereShape>(p.size.x());
    case objects::ShapeKind::Cylinder:
      return std::make_unique<btCylinderShapeZ>(
          btVector3(p.size.x(), p.size.x(), 0.5 * p.size.z()));
    case objects::ShapeKind::Capsule:
      return std::make_unique<btCapsuleShapeZ>(p.size.x(), p.size.z());
  }
  throw std::invalid_argument("unknown primitive kind");
}

Eigen::Isometry3d principal_frame(const objects::ObjectSpec& spec) {
  Eigen::Matrix3d axes = spec.inertia_axes;
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // a proper rotation
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = axes;
  t.translation() = spec.com_m;
  return t;
}

}  // namespace

ObjectBody::ObjectBody(World& world, const objects::ObjectSpec& spec,
                       const Eigen::Isometry3d& pose_in_world)
    : world_(world), spec_(spec), com_in_object_(Eigen::Isometry3d::Identity()) {
  validate_spec(spec_);
  if (!pose_in_world.matrix().allFinite()) {
    throw std::invalid_argument(where(spec_, "pose") + ": the start pose is not finite");
  }
  com_in_object_ = principal_frame(spec_);
  const Eigen::Isometry3d object_in_com = com_in_object_.inverse();

  auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true,
                                                    static_cast<int>(spec_.shapes.size()));
  for (const objects::Primitive& p : spec_.shapes) {
    shapes_.push_back(make_shape(p));
    compound->addChildShape(to_bt(object_in_com * p.pose), shapes_.back().get());
  }
  const Eigen::Vector3d& inertia = spec_.inertia_diag_kgm2;
  btRigidBody::btRigidBodyConstructionInfo info(spec_.mass_kg, nullptr, compound.get(),
                                                to_bt(inertia));
  info.m_startWorldTransform = to_bt(pose_in_world * com_in_object_);
  info.m_friction = spec_.friction;
  info.m_rollingFriction = spec_.rolling_friction;
  info.m_spinningFriction = spec_.spinning_friction;
  info.m_restitution = spec_.restitution;
  shapes_.push_back(std::move(compound));
  body_ = std::make_unique<btRigidBody>(info);
  body_->setActivationState(DISABLE_DEACTIVATION);  // a sleeping object would ignore the fingers
  namespace g = collision_group;
  world_.bullet().addRigidBody(body_.get(), g::kObject, g::kHand | g::kTable | g::kInnerMass);

  // Loose balls: the product rule would make the ball-shell μ inner.friction * spec.friction;
  // dividing by the shell's value gives the catalogue's inner friction (capped like Bullet).
  const double shell_mu = std::max(spec_.friction, 1e-6);
  for (const objects::InnerMass& m : spec_.inner_masses) {
    inner_shapes_.push_back(std::make_unique<btSphereShape>(m.radius_m));
    const double i = 0.4 * m.mass_kg * m.radius_m * m.radius_m;
    btRigidBody::btRigidBodyConstructionInfo ball(m.mass_kg, nullptr, inner_shapes_.back().get(),
                                                  btVector3(i, i, i));
    btTransform start = btTransform::getIdentity();
    start.setOrigin(to_bt(Eigen::Vector3d(pose_in_world * m.start_position_m)));
    ball.m_startWorldTransform = start;
    ball.m_friction = std::min(m.friction / shell_mu, kMaxBulletFriction);
    ball.m_rollingFriction = std::min(m.rolling_friction / shell_mu, kMaxBulletFriction);
    ball.m_restitution =
        spec_.restitution > 0.0 ? m.restitution / spec_.restitution : m.restitution;
    inner_.push_back(std::make_unique<btRigidBody>(ball));
    inner_.back()->setActivationState(DISABLE_DEACTIVATION);
    world_.bullet().addRigidBody(inner_.back().get(), g::kInnerMass,
                                 g::kObject | g::kTable | g::kInnerMass);
  }
}

ObjectBody::~ObjectBody() {
  for (auto it = inner_.rbegin(); it != inner_.rend(); ++it)
    world_.bullet().removeRigidBody(it->get());
  world_.bullet().removeRigidBody(body_.get());
}

Eigen::Isometry3d ObjectBody::pose() const {
  return to_eigen(body_->getWorldTransform()) * com_in_object_.inverse();
}

Eigen::Vector3d ObjectBody::linear_velocity_mps() const {
  return to_eigen(body_->getLinearVelocity());
}

Eigen::Vector3d ObjectBody::inner_mass_position(std::size_t i) const {
  return to_eigen(inner_.at(i)->getWorldTransform().getOrigin());
}

const btCollisionObject* ObjectBody::shell() const { return body_.get(); }

bool ObjectBody::is_inner_mass(const btCollisionObject* o) const {
  return std::any_of(inner_.begin(), inner_.end(), [o](const auto& b) { return b.get() == o; });
}

TableBody::TableBody(World& world, const TableConfig& config) : world_(world) {
  validate(config);
  const double h = 0.5 * config.thickness_m;
  shape_ = std::make_unique<btBoxShape>(btVector3(config.half_extent_m, config.half_extent_m, h));
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape_.get());
  btTransform t = btTransform::getIdentity();
  t.setOrigin(btVector3(config.centre_x_m, config.centre_y_m, config.top_z_m - h));
  info.m_startWorldTransform = t;
  info.m_friction = config.friction;
  body_ = std::make_unique<btRigidBody>(info);
  namespace g = collision_group;
  world_.bullet().addRigidBody(body_.get(), g::kTable, g::kObject | g::kHand | g::kInnerMass);
}

TableBody::~TableBody() { world_.bullet().removeRigidBody(body_.get()); }

const btCollisionObject* TableBody::body() const { return body_.get(); }

}  // namespace fingerbench::sim
