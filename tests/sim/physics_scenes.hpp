#pragma once
// Scenes shared by the physics and SimHand tests: objects built in code (independent of the
// catalogue files) and a palm-down hand above an object standing on the table.
#include <cmath>
#include <numbers>

#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/sim/scene.hpp"

namespace fingerbench::sim::scenes {

inline objects::ObjectSpec cylinder(double radius_m, double height_m, double mass_kg,
                                    double friction) {
  objects::ObjectSpec s;
  s.name = "test-cylinder";
  objects::Primitive p;
  p.kind = objects::ShapeKind::Cylinder;
  p.size = Eigen::Vector3d(radius_m, 0.0, height_m);
  s.shapes = {p};
  s.outer_shapes = s.shapes;
  s.mass_kg = mass_kg;
  const double ixx = mass_kg * (3.0 * radius_m * radius_m + height_m * height_m) / 12.0;
  s.inertia_diag_kgm2 = Eigen::Vector3d(ixx, ixx, 0.5 * mass_kg * radius_m * radius_m);
  s.friction = friction;
  return s;
}

inline objects::ObjectSpec sphere(double radius_m, double mass_kg, double friction) {
  objects::ObjectSpec s;
  s.name = "test-sphere";
  objects::Primitive p;
  p.kind = objects::ShapeKind::Sphere;
  p.size = Eigen::Vector3d(radius_m, 0.0, 0.0);
  s.shapes = {p};
  s.outer_shapes = s.shapes;
  s.mass_kg = mass_kg;
  const double i = 0.4 * mass_kg * radius_m * radius_m;
  s.inertia_diag_kgm2 = Eigen::Vector3d(i, i, i);
  s.friction = friction;
  return s;
}

// A closed box of 6 plates (outer size, wall thickness) with a loose ball inside.
inline objects::ObjectSpec box_with_ball(const Eigen::Vector3d& outer_m, double wall_m,
                                         double shell_kg, double ball_radius_m, double ball_kg,
                                         double friction) {
  objects::ObjectSpec s;
  s.name = "test-box-ball";
  s.hollow = true;
  s.wall_thickness_m = wall_m;
  const Eigen::Vector3d h = 0.5 * outer_m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      objects::Primitive p;
      p.kind = objects::ShapeKind::Box;
      p.size = outer_m;
      p.size[axis] = wall_m;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      c[axis] = side * (h[axis] - 0.5 * wall_m);
      p.pose = Eigen::Translation3d(c);
      s.shapes.push_back(p);
    }
  }
  objects::Primitive outer;
  outer.kind = objects::ShapeKind::Box;
  outer.size = outer_m;
  s.outer_shapes = {outer};
  s.mass_kg = shell_kg;
  const Eigen::Vector3d sq = outer_m.cwiseProduct(outer_m);
  // Thin-walled box: roughly (5/3 of) a solid box's inertia; the exact value does not matter here.
  s.inertia_diag_kgm2 =
      shell_kg / 7.2 * Eigen::Vector3d(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y());
  s.friction = friction;
  objects::InnerMass ball;
  ball.radius_m = ball_radius_m;
  ball.mass_kg = ball_kg;
  ball.start_position_m = Eigen::Vector3d(-(h.x() - wall_m - ball_radius_m - 0.001), 0.0,
                                          -(h.z() - wall_m - ball_radius_m - 0.001));
  s.inner_masses = {ball};
  return s;
}

// A side grasp (the paper's power grasp of the tin): the object stands on the table (its frame
// centre half_height above it); the palm faces +x at gap_m from the object's side (half_width
// from its axis), palm centre at the object's centre height. Palm axes in world: x = -z, y = +y,
// z = +x, so the fingers close in horizontal planes (F3 from +y, F1 above F2 from -y).
inline SceneConfig side_grasp_scene(const objects::ObjectSpec& object, double half_height_m,
                                    double half_width_m, double gap_m = 0.005) {
  SceneConfig c;
  c.object = object;
  c.object_pose = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, half_height_m));
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitZ();
  r.col(1) = Eigen::Vector3d::UnitY();
  r.col(2) = Eigen::Vector3d::UnitX();
  c.hand.mount = Eigen::Isometry3d::Identity();
  c.hand.mount.linear() = r;
  c.hand.mount.translation() = Eigen::Vector3d(
      -(half_width_m + gap_m + c.hand.geometry.palm_surface_z_m), 0.0, half_height_m);
  return c;
}

// Counts that close every finger far past any contact (a squeeze at the full torque limit).
inline core::MotorCounts close_all(double proximal_rad = 2.2, double spread_rad = 0.0) {
  const std::int32_t p = core::kinematics::proximal_counts(proximal_rad);
  return {p, p, p, core::kinematics::spread_counts(spread_rad)};
}

// Moment (N*m) about finger f's proximal joint axis of the object's contact forces on the whole
// finger (proximal and distal links), closing-positive; read from Bullet's manifolds directly, as
// an independent check of the scene's force bookkeeping.
inline double contact_moment_about_proximal(Scene& scene, int finger) {
  const Eigen::Isometry3d axis_frame =
      scene.hand().link_pose(finger, core::kinematics::Link::Proximal);
  const Eigen::Vector3d o = axis_frame.translation();
  const Eigen::Vector3d axis = axis_frame.linear().col(2);
  btDispatcher* d = scene.world().bullet().getDispatcher();
  double moment = 0.0;
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(i);
    const HandLinkId a = scene.hand().link_of(pm->getBody0());
    const HandLinkId b = scene.hand().link_of(pm->getBody1());
    const bool hand_is_a = a.finger == finger;
    if (!(hand_is_a || b.finger == finger)) continue;
    if ((hand_is_a ? pm->getBody1() : pm->getBody0()) != scene.object().shell()) continue;
    for (int j = 0; j < pm->getNumContacts(); ++j) {
      const btManifoldPoint& pt = pm->getContactPoint(j);
      const btVector3& pw = hand_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
      // m_normalWorldOnB points from B to A: the force on A is +n * impulse; friction acts on A
      // along the lateral directions (bullet-fcl-notes.md section 2).
      const btVector3 on_a = pt.m_normalWorldOnB * pt.getAppliedImpulse() +
                             pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                             pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
      const btVector3 impulse = hand_is_a ? on_a : -on_a;
      const Eigen::Vector3d f =
          Eigen::Vector3d(impulse.x(), impulse.y(), impulse.z()) / scene.dt_s();
      const Eigen::Vector3d r = Eigen::Vector3d(pw.x(), pw.y(), pw.z()) - o;
      moment += r.cross(f).dot(axis);
    }
  }
  return -moment;  // the object pushes the finger open; the motor's closing torque balances it
}

inline double total_hand_normal_force(const Scene& scene) {
  double n = scene.contacts().palm_object_n;
  for (int f = 1; f <= core::kFingerCount; ++f) n += scene.finger_normal_force_n(f);
  return n;
}

}  // namespace fingerbench::sim::scenes
