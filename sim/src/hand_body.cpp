#include "fingerbench/sim/hand_body.hpp"

#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bullet_eigen.hpp"
#include "fingerbench/sim/hand_shapes.hpp"
#include "fingerbench/sim/world.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;
using detail::to_bt;
using detail::to_bt_quat;
using detail::to_eigen;

constexpr int kLinkCount = 11;
// Motor counts per radian of the distal's absolute angle (theta2 + theta3): motor : distal
// absolute = 1 / (1/125 + 1/375) = 93.75 (fact sheet 1.2).
constexpr double kAbsoluteDistalRatio =
    1.0 / (1.0 / kin::kProximalRatio + 1.0 / kin::kDistalRelativeRatio);
constexpr double kCountsPerRadDistalAbs =
    kin::kCountsPerRev * kAbsoluteDistalRatio / (2.0 * std::numbers::pi);
constexpr double kCountsPerRadProximal =
    kin::kCountsPerRev * kin::kProximalRatio / (2.0 * std::numbers::pi);

Eigen::Vector3d box_inertia(double mass, const Eigen::Vector3d& full) {
  const Eigen::Vector3d s = full.cwiseProduct(full);
  return mass / 12.0 * Eigen::Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
}

// The joint axis of `link` in its own frame, from the kinematics: perturb the joint variable
// selected by `perturb` and read the rotation it causes. Also checks that the frame origin lies on
// the axis (the D-H convention the multibody relies on).
Eigen::Vector3d joint_axis(const kin::HandGeometry& g, int finger, kin::Link link,
                           void (*perturb)(kin::JointAngles&, int, double)) {
  const kin::JointAngles q0{};
  kin::JointAngles q1{};
  constexpr double kDelta = 1e-3;
  perturb(q1, finger - 1, kDelta);
  const Eigen::Isometry3d t0 = kin::link_pose(g, finger, link, q0);
  const Eigen::Isometry3d t1 = kin::link_pose(g, finger, link, q1);
  const Eigen::AngleAxisd rel(t0.linear().transpose() * t1.linear());
  if ((t1.translation() - t0.translation()).norm() > 1e-9 ||
      std::abs(rel.angle() - kDelta) > 1e-9) {
    throw std::logic_error("HandBody: kinematics frame of finger " + std::to_string(finger) +
                           " is not a revolute frame on its joint axis");
  }
  return rel.axis();
}

void perturb_spread(kin::JointAngles& q, int, double d) { q.spread_rad += d; }
void perturb_proximal(kin::JointAngles& q, int k, double d) {
  q.proximal_rad[static_cast<std::size_t>(k)] += d;
}
void perturb_distal(kin::JointAngles& q, int k, double d) {
  q.distal_rad[static_cast<std::size_t>(k)] += d;
}

// Below this joint speed a finger counts as stalled (a blocked finger creeps at far less).
constexpr double kStallSpeedRadS = 0.05;
constexpr double kStallFilterS = 0.02;
// A joint-limit bound far outside any joint range: that side of the worm lock is off.
constexpr double kOpenBound = 100.0;

// The motors' speed law: a velocity proportional to the error, capped.
double motor_speed(double error, double speed_gain, double max_speed) {
  return std::clamp(speed_gain * error, -max_speed, max_speed);
}

// Joint servo shared by every motor: the velocity target of motor_speed, pushing with at most
// max_torque (the row's impulse bound).
void servo(btMultiBodyJointMotor* m, double error, double speed_gain, double max_speed,
           double max_torque, double dt) {
  const double v = motor_speed(error, speed_gain, max_speed);
  m->setPositionTarget(0.0, 0.0);
  m->setVelocityTarget(v, 1.0);
  m->setMaxAppliedImpulse(std::max(0.0, max_torque) * dt);
}

// A P loop whose torque saturates at the limit (the spread).
double p_torque(double error, double stiffness, double limit) {
  return std::min(limit, stiffness * std::abs(error));
}

[[noreturn]] void invalid(const std::string& field, double v, const char* why) {
  throw std::invalid_argument("HandConfig." + field + " = " + std::to_string(v) + ": " + why);
}
void positive(const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) invalid(field, v, "must be a finite number > 0");
}
void non_negative(const std::string& field, double v) {
  if (!std::isfinite(v) || v < 0.0) invalid(field, v, "must be a finite number >= 0");
}

}  // namespace

void validate(const HandConfig& c) {
  const kin::HandGeometry& g = c.geometry;
  for (auto [f, v] : {std::pair{"geometry.aw_m", g.aw_m},
                      {"geometry.a1_m", g.a1_m},
                      {"geometry.a2_m", g.a2_m},
                      {"geometry.a3_m", g.a3_m},
                      {"geometry.dw_m", g.dw_m},
                      {"geometry.palm_surface_z_m", g.palm_surface_z_m},
                      {"geometry.palm_half_extent_m", g.palm_half_extent_m},
                      {"geometry.link_width_m", g.link_width_m},
                      {"geometry.proximal_thickness_m", g.proximal_thickness_m},
                      {"geometry.distal_thickness_m", g.distal_thickness_m},
                      {"masses.palm_kg", c.masses.palm_kg},
                      {"masses.knuckle_kg", c.masses.knuckle_kg},
                      {"masses.proximal_kg", c.masses.proximal_kg},
                      {"masses.distal_kg", c.masses.distal_kg},
                      {"masses.wrist_link_kg", c.masses.wrist_link_kg},
                      {"drive.max_torque_limit_nm", c.drive.max_torque_limit_nm},
                      {"drive.stiffness_nm_per_rad", c.drive.stiffness_nm_per_rad},
                      {"drive.speed_gain_per_s", c.drive.speed_gain_per_s},
                      {"drive.max_speed_rad_s", c.drive.max_speed_rad_s},
                      {"drive.breakaway_torque_nm", c.drive.breakaway_torque_nm},
                      {"drive.coupling_max_torque_nm", c.drive.coupling_max_torque_nm},
                      {"drive.spread_torque_nm", c.drive.spread_torque_nm},
                      {"drive.spread_stiffness_nm_per_rad", c.drive.spread_stiffness_nm_per_rad},
                      {"drive.spread_max_speed_rad_s", c.drive.spread_max_speed_rad_s},
                      {"wrist.max_force_n", c.wrist.max_force_n},
                      {"wrist.position_gain_per_s", c.wrist.position_gain_per_s},
                      {"wrist.default_speed_mps", c.wrist.default_speed_mps},
                      {"wrist.acceleration_mps2", c.wrist.acceleration_mps2}}) {
    positive(f, v);
  }
  for (auto [f, v] : {std::pair{"geometry.d3_m", g.d3_m},
                      {"geometry.phi2_rad", g.phi2_rad},
                      {"geometry.phi3_rad", g.phi3_rad},
                      {"drive.default_torque_limit_nm", c.drive.default_torque_limit_nm},
                      {"drive.breakaway_hold_s", c.drive.breakaway_hold_s},
                      {"drive.distal_torque_ratio", c.drive.distal_torque_ratio},
                      {"drive.link_friction", c.drive.link_friction},
                      {"drive.torque_units_per_nm", c.drive.torque_units_per_nm}}) {
    if (!std::isfinite(v)) invalid(f, v, "must be a finite number");
  }
  non_negative("drive.default_torque_limit_nm", c.drive.default_torque_limit_nm);
  non_negative("drive.breakaway_hold_s", c.drive.breakaway_hold_s);
  non_negative("drive.distal_torque_ratio", c.drive.distal_torque_ratio);
  non_negative("drive.link_friction", c.drive.link_friction);
  non_negative("drive.torque_units_per_nm", c.drive.torque_units_per_nm);
  non_negative("drive.worm_holding_torque_nm", c.drive.worm_holding_torque_nm);
  non_negative("drive.integral_time_s", c.drive.integral_time_s);
  if (c.drive.default_torque_limit_nm > c.drive.max_torque_limit_nm) {
    invalid("drive.default_torque_limit_nm", c.drive.default_torque_limit_nm,
            "exceeds drive.max_torque_limit_nm");
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c.masses.palm_com_m[i]))
      invalid("masses.palm_com_m", c.masses.palm_com_m[i], "must be finite");
  }
  if (!c.mount.matrix().allFinite() ||
      !(c.mount.linear() * c.mount.linear().transpose()).isIdentity(1e-9)) {
    throw std::invalid_argument("HandConfig.mount: not a finite rigid transform");
  }
}

HandBody::HandBody(World& world, const HandConfig& config) : world_(world), config_(config) {
  validate(config_);
  for (FingerState& f : fingers_) {
    f.torque_limit_nm = config_.drive.default_torque_limit_nm;
    f.applied_torque_limit_nm = in_puck_units(f.torque_limit_nm);
  }
  build(world);
}

HandBody::~HandBody() {
  btMultiBodyDynamicsWorld& w = world_.bullet();
  for (auto it = constraints_.rbegin(); it != constraints_.rend(); ++it) {
    w.removeMultiBodyConstraint(it->get());
  }
  for (auto it = colliders_.rbegin(); it != colliders_.rend(); ++it) {
    w.removeCollisionObject(it->get());
  }
  w.removeMultiBody(mb_);
  delete mb_;
}

std::size_t HandBody::index(int finger) {
  if (finger < 1 || finger > core::kFingerCount) {
    throw std::invalid_argument("HandBody: finger " + std::to_string(finger) +
                                " is out of range (1..3)");
  }
  return static_cast<std::size_t>(finger - 1);
}

int HandBody::proximal_link(int finger) {
  static constexpr std::array<int, 3> kLinks{4, 7, 9};
  return kLinks[index(finger)];
}
int HandBody::distal_link(int finger) { return proximal_link(finger) + 1; }
int HandBody::knuckle_link(int finger) {
  static constexpr std::array<int, 3> kLinks{3, 6, -1};
  return kLinks[index(finger)];
}

void HandBody::add_collider(World& world, int link, btCollisionShape* shape, bool touches) {
  auto col = std::make_unique<btMultiBodyLinkCollider>(mb_, link);
  col->setCollisionShape(shape);
  namespace g = collision_group;
  if (touches) {
    col->setFriction(config_.drive.link_friction);
    if (world.config().friction_anchors) {
      col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    }
    world.bullet().addCollisionObject(col.get(), g::kHand, g::kObject | g::kTable);
  } else {
    // Every link needs a collider for Bullet's island builder to solve its constraints; links
    // without geometry get a tiny sphere that collides with nothing.
    world.bullet().addCollisionObject(col.get(), g::kNone, 0);
  }
  mb_->getLink(link).m_collider = col.get();
  colliders_.push_back(std::move(col));
}

void HandBody::build(World& world) {
  const kin::HandGeometry& g = config_.geometry;
  const HandMassConfig& m = config_.masses;
  mb_ = new btMultiBody(kLinkCount, 1.0, btVector3(1.0, 1.0, 1.0), /*fixedBase=*/true,
                        /*canSleep=*/false);
  btTransform base = btTransform::getIdentity();
  base.setOrigin(to_bt(Eigen::Vector3d(config_.mount.translation())));
  mb_->setBaseWorldTransform(base);

  // Wrist slides: world-aligned, no offsets (their COMs sit at the mount point).
  const btVector3 slide_inertia(1e-3, 1e-3, 1e-3);
  const btVector3 zero(0.0, 0.0, 0.0);
  mb_->setupPrismatic(kWristX, m.wrist_link_kg, slide_inertia, -1, btQuaternion::getIdentity(),
                      btVector3(1, 0, 0), zero, zero, true);
  mb_->setupPrismatic(kWristY, m.wrist_link_kg, slide_inertia, kWristX, btQuaternion::getIdentity(),
                      btVector3(0, 1, 0), zero, zero, true);
  const Eigen::Matrix3d mount_r = config_.mount.linear();
  com_offset_[kPalm] = m.palm_com_m;
  mb_->setupPrismatic(kPalm, m.palm_kg, to_bt(box_inertia(m.palm_kg, palm_box(g).size)), kWristY,
                      to_bt_quat(mount_r.transpose()),
                      to_bt(Eigen::Vector3d(mount_r.transpose() * Eigen::Vector3d::UnitZ())), zero,
                      to_bt(m.palm_com_m), true);

  // Fingers: every Bullet link frame has the orientation of its kinematic frame at zero angles,
  // with its origin moved to the link's COM. Geometry in palm coordinates at q = 0.
  const kin::JointAngles q0{};
  struct Parent {
    int link;
    Eigen::Isometry3d com_frame;  // in palm coordinates
  };
  const Parent palm{kPalm, Eigen::Isometry3d(Eigen::Translation3d(m.palm_com_m))};
  auto setup = [&](int link, double mass, const Eigen::Vector3d& box, const Parent& parent,
                   const Eigen::Isometry3d& frame, const Eigen::Vector3d& axis) {
    com_offset_[static_cast<std::size_t>(link)] = Eigen::Vector3d(0.5 * box.x(), 0.0, 0.0);
    const Eigen::Vector3d& c = com_offset_[static_cast<std::size_t>(link)];
    const Eigen::Matrix3d rp = parent.com_frame.linear();
    const Eigen::Matrix3d rl = frame.linear();
    const Eigen::Vector3d pivot_in_parent =
        rp.transpose() * (frame.translation() - parent.com_frame.translation());
    mb_->setupRevolute(link, mass, to_bt(box_inertia(mass, box)), parent.link,
                       to_bt_quat(rl.transpose() * rp), to_bt(axis), to_bt(pivot_in_parent),
                       to_bt(c), true);
    return Parent{link, frame * Eigen::Translation3d(c)};
  };
  for (int f = 1; f <= core::kFingerCount; ++f) {
    Parent parent = palm;
    if (knuckle_link(f) >= 0) {
      parent = setup(knuckle_link(f), m.knuckle_kg, knuckle_box(g).size, parent,
                     kin::link_pose(g, f, kin::Link::Knuckle, q0),
                     joint_axis(g, f, kin::Link::Knuckle, perturb_spread));
    }
    parent = setup(proximal_link(f), m.proximal_kg, proximal_box(g).size, parent,
                   kin::link_pose(g, f, kin::Link::Proximal, q0),
                   joint_axis(g, f, kin::Link::Proximal, perturb_proximal));
    setup(distal_link(f), m.distal_kg, distal_box(g).size, parent,
          kin::link_pose(g, f, kin::Link::Distal, q0),
          joint_axis(g, f, kin::Link::Distal, perturb_distal));
  }
  tip_in_distal_ =
      kin::link_pose(g, 1, kin::Link::Distal, q0).inverse() * kin::fingertip_pose(g, 1, q0);
  mb_->finalizeMultiDof();
  mb_->setLinearDamping(0.0);  // Bullet's default angular damping 0.04 would bleed squeeze
  mb_->setAngularDamping(0.0);
  mb_->setHasSelfCollision(false);
  world.bullet().addMultiBody(mb_);

  // Colliders, in link order. Margins stay at the constructor defaults.
  auto box_shape = [&](const Eigen::Vector3d& full) {
    shapes_.push_back(std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(0.5 * full))));
    return shapes_.back().get();
  };
  shapes_.push_back(std::make_unique<btSphereShape>(1e-3));
  btCollisionShape* dot = shapes_.back().get();
  add_collider(world, kWristX, dot, false);
  add_collider(world, kWristY, dot, false);
  {
    auto palm_shape = std::make_unique<btCompoundShape>();
    btTransform child = btTransform::getIdentity();
    child.setOrigin(
        to_bt(Eigen::Vector3d(Eigen::Vector3d(0.0, 0.0, 0.5 * g.palm_surface_z_m) - m.palm_com_m)));
    palm_shape->addChildShape(child, box_shape(palm_box(g).size));
    shapes_.push_back(std::move(palm_shape));
    add_collider(world, kPalm, shapes_.back().get(), true);
  }
  for (int f = 1; f <= core::kFingerCount; ++f) {
    if (knuckle_link(f) >= 0) add_collider(world, knuckle_link(f), dot, false);
    add_collider(world, proximal_link(f), box_shape(proximal_box(g).size), true);
    add_collider(world, distal_link(f), box_shape(distal_box(g).size), true);
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  mb_->forwardKinematics(scratch_q, scratch_v);
  mb_->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);

  // Drives, in a fixed order (determinism): wrist, spread, then per finger proximal motor,
  // distal motor, coupling.
  auto add = [&](std::unique_ptr<btMultiBodyConstraint> c) {
    world.bullet().addMultiBodyConstraint(c.get());
    constraints_.push_back(std::move(c));
  };
  auto motor = [&](int link) {
    auto mm = std::make_unique<btMultiBodyJointMotor>(mb_, link, 0.0, 0.0);
    btMultiBodyJointMotor* raw = mm.get();
    add(std::move(mm));
    return raw;
  };
  for (int i = 0; i < 3; ++i) wrist_motor_[static_cast<std::size_t>(i)] = motor(i);
  spread_motor_[0] = motor(knuckle_link(1));
  spread_motor_[1] = motor(knuckle_link(2));
  btMatrix3x3 identity;
  identity.setIdentity();
  for (int f = 1; f <= core::kFingerCount; ++f) {
    const std::size_t k = index(f);
    proximal_motor_[k] = motor(proximal_link(f));
    distal_motor_[k] = motor(distal_link(f));
    auto gear = std::make_unique<btMultiBodyGearConstraint>(
        mb_, proximal_link(f), mb_, distal_link(f), zero, zero, identity, identity);
    gear->finalizeMultiDof();  // its rows are not allocated otherwise
    // Bullet's gear row: qdot_A + ratio * qdot_B = 0, so -3 gives theta3 = theta2 / 3 (checked
    // by tests/sim/sim_hand_kinematics.cpp).
    gear->setGearRatio(-kin::kDistalRelativeRatio / kin::kProximalRatio);
    gear->setErp(0.2);
    gear->setMaxAppliedImpulse(config_.drive.coupling_max_torque_nm * world.dt_s());
    coupling_[k] = gear.get();
    add(std::move(gear));
    // The worm's lock: a joint limit whose bounds follow the joint (drive_finger), so it holds
    // the angle against the load with at most worm_holding_torque_nm.
    auto lock = std::make_unique<btMultiBodyJointLimitConstraint>(mb_, proximal_link(f),
                                                                  -kOpenBound, kOpenBound);
    lock->finalizeMultiDof();
    lock->setMaxAppliedImpulse(0.0);
    worm_lock_[k] = lock.get();
    add(std::move(lock));
  }
  target_counts_ = motor_counts();
}

bool HandBody::set_torque_limit(int finger, double torque_nm) {
  FingerState& f = fingers_.at(index(finger));
  if (!std::isfinite(torque_nm) || torque_nm < 0.0) {
    throw std::invalid_argument("HandBody::set_torque_limit: finger " + std::to_string(finger) +
                                " torque " + std::to_string(torque_nm) +
                                " N*m must be a finite number >= 0");
  }
  f.torque_limit_nm = std::min(torque_nm, config_.drive.max_torque_limit_nm);
  f.applied_torque_limit_nm = in_puck_units(f.torque_limit_nm);
  // A limit raised exactly to the ceiling by increments may land an ulp above it.
  constexpr double kRoundingNm = 1e-9;
  return torque_nm <= config_.drive.max_torque_limit_nm + kRoundingNm;
}

double HandBody::torque_limit(int finger) const {
  return fingers_.at(index(finger)).torque_limit_nm;
}

double HandBody::applied_torque_limit(int finger) const {
  return fingers_.at(index(finger)).applied_torque_limit_nm;
}

double HandBody::in_puck_units(double torque_nm) const {
  const double units_per_nm = config_.drive.torque_units_per_nm;
  if (units_per_nm == 0.0) return torque_nm;
  // Divided, not multiplied by a step: units / units_per_nm is the correctly rounded quotient,
  // the same double the hw side's MT * 125 / IPNM gives for the same MT.
  return std::round(torque_nm * units_per_nm) / units_per_nm;
}

void HandBody::command_counts(const core::MotorCounts& target) { target_counts_ = target; }

void HandBody::move_wrist_to(const Eigen::Vector3d& offset_m, double speed_mps) {
  if (!offset_m.allFinite() || !std::isfinite(speed_mps) || speed_mps <= 0.0) {
    throw std::invalid_argument(
        "HandBody::move_wrist_to: target and speed must be finite, speed > 0");
  }
  wrist_.goal_m = offset_m;
  wrist_.max_speed_mps = speed_mps;
}

void HandBody::move_wrist_by(const Eigen::Vector3d& delta_m, double speed_mps) {
  move_wrist_to(wrist_.goal_m + delta_m, speed_mps);
}

Eigen::Vector3d HandBody::wrist_offset_m() const {
  return {mb_->getJointPos(kWristX), mb_->getJointPos(kWristY), mb_->getJointPos(kPalm)};
}

void HandBody::drive_wrist(double dt_s) {
  // Trapezoidal profile along the straight line to the goal; the slides track it with a velocity
  // feed-forward plus a position correction.
  WristProfile& w = wrist_;
  const Eigen::Vector3d to_goal = w.goal_m - w.position_m;
  const double d = to_goal.norm();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  if (d > 0.0) {
    const double a = config_.wrist.acceleration_mps2;
    w.speed_mps = std::min({w.speed_mps + a * dt_s, w.max_speed_mps, std::sqrt(2.0 * a * d)});
    const double advance = std::min(w.speed_mps * dt_s, d);
    velocity = to_goal / d * (advance / dt_s);
    w.position_m += to_goal / d * advance;
    if (advance >= d) {
      w.position_m = w.goal_m;
      w.speed_mps = 0.0;
    }
  } else {
    w.speed_mps = 0.0;
  }
  const Eigen::Vector3d measured = wrist_offset_m();
  for (int i = 0; i < 3; ++i) {
    btMultiBodyJointMotor* m = wrist_motor_[static_cast<std::size_t>(i)];
    const double v =
        velocity[i] + config_.wrist.position_gain_per_s * (w.position_m[i] - measured[i]);
    m->setPositionTarget(0.0, 0.0);
    m->setVelocityTarget(v, 1.0);
    m->setMaxAppliedImpulse(config_.wrist.max_force_n * dt_s);
  }
}

HandBody::PidOutput HandBody::pid(FingerState& f, double error, double dt_s) {
  const FingerDriveConfig& d = config_.drive;
  const double limit = f.applied_torque_limit_nm;
  const auto output = [&](double integral) {
    return d.stiffness_nm_per_rad *
           (error + (d.integral_time_s > 0.0 ? integral / d.integral_time_s : 0.0));
  };
  // Anti-windup: frozen while the proportional term alone saturates (a finger on its way), else
  // wound only as far as the output reaches the limit, so a stalled finger's output sits exactly
  // at the limit and unwinds as soon as the error turns.
  const double bound_rad = limit / d.stiffness_nm_per_rad;
  if (d.integral_time_s > 0.0 && std::abs(error) < bound_rad) {
    const double ti = d.integral_time_s;
    f.integral_rad_s = std::clamp(f.integral_rad_s + error * dt_s, (-bound_rad - error) * ti,
                                  (bound_rad - error) * ti);
  }
  const double u = output(f.integral_rad_s);
  constexpr double kSaturated = 1.0 - 1e-9;
  return {std::clamp(u, -limit, limit), std::abs(u) >= limit * kSaturated};
}

void HandBody::drive_proximal(int finger, FingerState& f, double error, double dt_s) {
  const FingerDriveConfig& d = config_.drive;
  const PidOutput u = pid(f, error, dt_s);
  btMultiBodyJointMotor* m = proximal_motor_[index(finger)];
  // A saturated puck pushing closed is a torque source at its limit (MT) where the contact, not
  // the motor's speed, sets the finger's motion: applied as a joint torque, it is exact whatever
  // the solver's iterations (a velocity row with the limit as its bound fell to half of it at 50
  // iterations, as the grasp's contact rows under-converge, and a finger that flipped between
  // the two as it crept along a moving object lost and regained its squeeze frame by frame).
  if (u.saturated && u.torque_nm > 0.0 && acts_as_torque_source(f)) {
    mb_->addJointTorque(proximal_link(finger), u.torque_nm);
    f.explicit_torque_nm = u.torque_nm;
    servo(m, 0.0, 0.0, 0.0, 0.0, dt_s);
    return;
  }
  f.explicit_torque_nm = 0.0;
  if (error < 0.0 && d.worm_holding_torque_nm > 0.0) {
    // Driving open, the worm turns the gear only as fast as the motor turns it, and a load
    // pushing the finger open (the other fingers' squeeze through the object) cannot turn it
    // faster, as it cannot back-drive a worm at rest: a velocity row held by the worm's holding
    // torque. Bounded by the puck's small output near its target instead, the finger was pushed
    // open by a neighbour at its limit (and an explicit opening torque, with the worm's limit
    // row not yet engaged, threw it ~1000 counts open in one step), then squeezed back: the
    // 20-60 kPa frame-to-frame chatter.
    servo(m, error, d.speed_gain_per_s, d.max_speed_rad_s, d.worm_holding_torque_nm, dt_s);
    return;
  }
  // Closing in the proportional band or free: the implicit velocity row (stable at 240 Hz).
  const bool towards_target = u.torque_nm * error >= 0.0;
  servo(m, error, d.speed_gain_per_s, d.max_speed_rad_s,
        towards_target ? std::abs(u.torque_nm) : 0.0, dt_s);
}

bool HandBody::acts_as_torque_source(const FingerState& f) const {
  // Stalled, or pressed on something and slower than the motor can turn: a free finger stays on
  // the velocity row, whose speed cap is the motor's (a torque source would spin the light
  // finger far past it in one step).
  const double speed = std::abs(f.filtered_speed_rad_s);
  return speed < kStallSpeedRadS || (f.pressed && speed < config_.drive.max_speed_rad_s);
}

void HandBody::hold_worm(std::size_t k, WormHold hold, double q2, double opening_rad, double dt_s) {
  btMultiBodyJointLimitConstraint* lock = worm_lock_[k];
  FingerState& f = fingers_[k];
  const double holding_nm = config_.drive.worm_holding_torque_nm;
  if (hold == WormHold::Released || holding_nm == 0.0) {
    f.worm_hold = WormHold::Released;
    lock->setLowerBound(-kOpenBound);
    lock->setUpperBound(kOpenBound);
    lock->setMaxAppliedImpulse(0.0);
    return;
  }
  // worm_lock_rad is where the worm holds the gear: it follows the joint only the way the motor
  // drives it and never gives back. A bound reset to the joint (every step, or at every change
  // of the error's sign near a target) let the solver's small violations creep on: a finger
  // opened ~5 counts a step under its neighbours' squeeze that way. Bullet's limit rows act only
  // at or past a bound and correct a violation with the contact ERP.
  if (f.worm_hold == WormHold::Released) f.worm_lock_rad = q2;
  f.worm_hold = hold;
  if (hold == WormHold::AgainstOpening) {
    f.worm_lock_rad = std::max(f.worm_lock_rad, q2);
    lock->setLowerBound(f.worm_lock_rad);
    lock->setUpperBound(kOpenBound);
    lock->setMaxAppliedImpulse(holding_nm * dt_s);
  } else {
    // Driving open: the proximal's velocity row, held by the worm's torque, moves the joint at
    // the motor's pace both ways (drive_proximal), and the worm's angle goes with that pace.
    f.worm_lock_rad -= opening_rad;
    lock->setLowerBound(-kOpenBound);
    lock->setUpperBound(kOpenBound);
    lock->setMaxAppliedImpulse(0.0);
  }
}

void HandBody::drive_finger(int finger, double dt_s) {
  const std::size_t k = index(finger);
  const FingerDriveConfig& d = config_.drive;
  FingerState& f = fingers_[k];
  const std::int32_t counts = target_counts_[k];
  const double q2 = mb_->getJointPos(proximal_link(finger));
  const double q3 = mb_->getJointPos(distal_link(finger));
  // The joint speed low-passed over kStallFilterS: a finger pressed on the object jitters at a
  // few centiradians per second from step to step, but does not advance.
  const double alpha = dt_s / (kStallFilterS + dt_s);
  f.filtered_speed_rad_s +=
      alpha * (mb_->getJointVel(proximal_link(finger)) - f.filtered_speed_rad_s);
  // After breakaway the motor's counts follow the distal's absolute angle (93.75:1, reference
  // 1.4) and the puck's PID acts on them as before (its gains stated at the proximal joint):
  // error = (target - counts) / proximal counts per rad, continuous at the breakaway. Not
  // clamped to the distal's range: a distal at its stop leaves the motor short of its target.
  const double motor_error = (counts - (q2 + q3) * kCountsPerRadDistalAbs) / kCountsPerRadProximal;
  const double q3_target =
      std::clamp(counts / kCountsPerRadDistalAbs - q2, 0.0, kin::kDistalMaxRad);
  // The clutch re-engages when the motor drives open (the worm screws its gear back against the
  // Belleville washers, reference 1.2), not when the host merely stops it short of the proximal.
  if (f.broken_away &&
      motor_error + (d.integral_time_s > 0.0 ? f.integral_rad_s / d.integral_time_s : 0.0) < 0.0)
    f.broken_away = false;

  if (!f.broken_away) {
    const double error = std::clamp(kin::proximal_rad(counts), 0.0, kin::kProximalMaxRad) - q2;
    drive_proximal(finger, f, error, dt_s);
    // The motor turns open at the pace the velocity row drives it with.
    const double opening_rad =
        std::max(0.0, -motor_speed(error, d.speed_gain_per_s, d.max_speed_rad_s)) * dt_s;
    hold_worm(k, error >= 0.0 ? WormHold::AgainstOpening : WormHold::DrivingOpen, q2, opening_rad,
              dt_s);
    distal_motor_[k]->setVelocityTarget(0.0, 1.0);
    distal_motor_[k]->setMaxAppliedImpulse(0.0);
    coupling_[k]->setMaxAppliedImpulse(d.coupling_max_torque_nm * dt_s);
    return;
  }
  // The proximal gear slips on the worm shaft: the clutch, not the worm, holds it (below).
  hold_worm(k, WormHold::Released, q2, 0.0, dt_s);
  // Broken away: the motor's torque u presses the proximal through the clutch, which passes at
  // most the breakaway torque; the rest drives the distal through its own worm.
  const PidOutput u = pid(f, motor_error, dt_s);
  const double clutch_nm = std::clamp(u.torque_nm, 0.0, d.breakaway_torque_nm);
  btMultiBodyJointMotor* m = proximal_motor_[k];
  if (clutch_nm >= d.breakaway_torque_nm * (1.0 - 1e-9) && acts_as_torque_source(f)) {
    // The slipping clutch on a stalled proximal is a torque source, as a saturated puck is.
    mb_->addJointTorque(proximal_link(finger), clutch_nm);
    f.explicit_torque_nm = clutch_nm;
    servo(m, 0.0, 0.0, 0.0, 0.0, dt_s);
  } else {
    f.explicit_torque_nm = 0.0;
    servo(m, motor_error, d.speed_gain_per_s, d.max_speed_rad_s, clutch_nm, dt_s);
  }
  servo(distal_motor_[k], q3_target - q3, d.speed_gain_per_s, d.max_speed_rad_s,
        d.distal_torque_ratio * std::max(0.0, u.torque_nm - d.breakaway_torque_nm), dt_s);
  coupling_[k]->setMaxAppliedImpulse(0.0);
}

void HandBody::before_step(double dt_s) {
  drive_wrist(dt_s);
  const FingerDriveConfig& d = config_.drive;
  const double spread_target =
      std::clamp(kin::spread_rad(target_counts_[static_cast<std::size_t>(core::Motor::Spread)]),
                 0.0, kin::kSpreadMaxRad);
  for (int i = 0; i < 2; ++i) {
    const double q = mb_->getJointPos(knuckle_link(i + 1));
    servo(spread_motor_[static_cast<std::size_t>(i)], spread_target - q, d.speed_gain_per_s,
          d.spread_max_speed_rad_s,
          p_torque(spread_target - q, d.spread_stiffness_nm_per_rad, d.spread_torque_nm), dt_s);
  }
  for (int f = 1; f <= core::kFingerCount; ++f) drive_finger(f, dt_s);
}

void HandBody::after_step(double dt_s, const HandContactForces& forces) {
  const FingerDriveConfig& d = config_.drive;
  for (int f = 1; f <= core::kFingerCount; ++f) {
    FingerState& s = fingers_[index(f)];
    s.pressed = forces.proximal_any_n[index(f)] > 0.0 || forces.distal_object_n[index(f)] > 0.0;
    if (s.broken_away || !d.torque_switch) continue;
    // The TorqueSwitch: the proximal link itself is blocked and the drive pushes harder than the
    // breakaway torque (a blocked distal alone stalls the whole finger, as on the real hand).
    const bool blocked = forces.proximal_any_n[index(f)] > 0.0;
    const bool over = proximal_drive_torque_nm(f) >= d.breakaway_torque_nm * (1.0 - 1e-9);
    s.over_breakaway_s = (blocked && over) ? s.over_breakaway_s + dt_s : 0.0;
    if (s.over_breakaway_s >= d.breakaway_hold_s) {
      s.broken_away = true;
      s.over_breakaway_s = 0.0;
    }
  }
}

double HandBody::proximal_drive_torque_nm(int finger) const {
  // Either the explicit torque of a stalled, saturated drive or the row's (whose last impulse
  // Bullet keeps while the row is off).
  const std::size_t k = index(finger);
  if (fingers_[k].explicit_torque_nm != 0.0) return fingers_[k].explicit_torque_nm;
  return proximal_motor_[k]->getAppliedImpulse(0) / world_.dt_s();
}

kin::JointAngles HandBody::joint_angles() const {
  kin::JointAngles q;
  q.spread_rad = mb_->getJointPos(knuckle_link(1));
  for (int f = 1; f <= core::kFingerCount; ++f) {
    q.proximal_rad[index(f)] = mb_->getJointPos(proximal_link(f));
    q.distal_rad[index(f)] = mb_->getJointPos(distal_link(f));
  }
  return q;
}

core::MotorCounts HandBody::motor_counts() const {
  const kin::JointAngles q = joint_angles();
  core::MotorCounts c{};
  for (int f = 1; f <= core::kFingerCount; ++f) {
    const std::size_t k = index(f);
    if (!fingers_[k].broken_away) {
      c[k] = kin::proximal_counts(q.proximal_rad[k]);
    } else {
      const double counts = (q.proximal_rad[k] + q.distal_rad[k]) * kCountsPerRadDistalAbs;
      if (!std::isfinite(counts)) throw std::invalid_argument("HandBody: distal angle not finite");
      c[k] = static_cast<std::int32_t>(std::lround(counts));
    }
  }
  c[static_cast<std::size_t>(core::Motor::Spread)] = kin::spread_counts(q.spread_rad);
  return c;
}

bool HandBody::state_finite() const {
  for (int i = 0; i < kLinkCount; ++i) {
    if (!std::isfinite(mb_->getJointPos(i)) || !std::isfinite(mb_->getJointVel(i))) return false;
  }
  return true;
}

Eigen::Isometry3d HandBody::palm_pose() const {
  const btMultiBodyLinkCollider* col = mb_->getLink(kPalm).m_collider;
  return to_eigen(col->getWorldTransform()) * Eigen::Translation3d(-com_offset_[kPalm]);
}

Eigen::Isometry3d HandBody::link_pose(int finger, kin::Link link) const {
  return palm_pose() * kin::link_pose(config_.geometry, finger, link, joint_angles());
}

Eigen::Isometry3d HandBody::fingertip_pose(int finger) const {
  return link_pose(finger, kin::Link::Distal) * tip_in_distal_;
}

HandLinkId HandBody::link_of(const btCollisionObject* o) const {
  const btMultiBodyLinkCollider* col = btMultiBodyLinkCollider::upcast(o);
  if (col == nullptr || col->m_multiBody != mb_) return {};
  const int link = col->m_link;
  if (link == kPalm) return {HandPart::Palm, 0};
  for (int f = 1; f <= core::kFingerCount; ++f) {
    if (link == proximal_link(f)) return {HandPart::Proximal, f};
    if (link == distal_link(f)) return {HandPart::Distal, f};
  }
  return {HandPart::Other, 0};
}

}  // namespace fingerbench::sim
