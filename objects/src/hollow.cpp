#include "fingerbench/objects/hollow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace fingerbench::objects {
namespace {

Primitive placed(ShapeKind kind, const Eigen::Vector3d& size, const Eigen::Isometry3d& outer_pose,
                 const Eigen::Isometry3d& local_pose) {
  Primitive p;
  p.kind = kind;
  p.size = size;
  p.pose = outer_pose * local_pose;
  return p;
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

std::vector<Primitive> box_plates(const Primitive& outer, double t) {
  const Eigen::Vector3d s = outer.size;
  std::vector<Primitive> plates;
  for (const double side : {-1.0, 1.0}) {  // top and bottom: full x and y
    plates.push_back(placed(ShapeKind::Box, {s.x(), s.y(), t}, outer.pose,
                            translation(0, 0, side * 0.5 * (s.z() - t))));
  }
  for (const double side : {-1.0, 1.0}) {  // ±y walls: full x, between top and bottom
    plates.push_back(placed(ShapeKind::Box, {s.x(), t, s.z() - 2 * t}, outer.pose,
                            translation(0, side * 0.5 * (s.y() - t), 0)));
  }
  for (const double side : {-1.0, 1.0}) {  // ±x walls: between all the others
    plates.push_back(placed(ShapeKind::Box, {t, s.y() - 2 * t, s.z() - 2 * t}, outer.pose,
                            translation(side * 0.5 * (s.x() - t), 0, 0)));
  }
  return plates;
}

std::vector<Primitive> cylinder_segments(const Primitive& outer, double t, int segments) {
  const double r = outer.size.x();
  const double h = outer.size.z();
  std::vector<Primitive> parts;
  for (const double side : {-1.0, 1.0}) {
    parts.push_back(placed(ShapeKind::Cylinder, {r, r, t}, outer.pose,
                           translation(0, 0, side * 0.5 * (h - t))));
  }
  const double step = 2.0 * std::numbers::pi / segments;
  const double width = 2.0 * r * std::tan(0.5 * step);  // circumscribed polygon
  for (int k = 0; k < segments; ++k) {
    const Eigen::Isometry3d local =
        Eigen::Isometry3d(Eigen::AngleAxisd(step * k, Eigen::Vector3d::UnitZ())) *
        translation(r - 0.5 * t, 0, 0);
    parts.push_back(placed(ShapeKind::Box, {t, width, h - 2 * t}, outer.pose, local));
  }
  return parts;
}

}  // namespace

bool can_be_hollow(ShapeKind kind) { return kind == ShapeKind::Box || kind == ShapeKind::Cylinder; }

Primitive cavity_of(const Primitive& outer, double wall_m) {
  if (!can_be_hollow(outer.kind)) {
    throw std::invalid_argument(std::string("a ") + to_string(outer.kind) + " cannot be hollow");
  }
  Primitive cavity = outer;
  if (outer.kind == ShapeKind::Box) {
    cavity.size = outer.size.array() - 2.0 * wall_m;
  } else {
    cavity.size = Eigen::Vector3d(outer.size.x() - wall_m, outer.size.y() - wall_m,
                                  outer.size.z() - 2.0 * wall_m);
  }
  if (!(wall_m > 0.0) || !(cavity.size.minCoeff() > 0.0)) {
    throw std::invalid_argument("wall thickness leaves no cavity");
  }
  return cavity;
}

std::vector<Primitive> shell_primitives(const Primitive& outer, double wall_m, int segments) {
  cavity_of(outer, wall_m);  // validates kind and thickness
  if (outer.kind == ShapeKind::Box) return box_plates(outer, wall_m);
  if (segments < 3) throw std::invalid_argument("a hollow cylinder needs at least 3 segments");
  return cylinder_segments(outer, wall_m, segments);
}

double clearance_m(const Primitive& inside, const Eigen::Vector3d& centre_m, double radius_m) {
  const Eigen::Vector3d p = inside.pose.inverse() * centre_m;
  const Eigen::Vector3d& s = inside.size;
  switch (inside.kind) {
    case ShapeKind::Box:
      return (0.5 * s - p.cwiseAbs()).minCoeff() - radius_m;
    case ShapeKind::Sphere:
      return s.x() - p.norm() - radius_m;
    case ShapeKind::Cylinder:
      return std::min(s.x() - p.head<2>().norm(), 0.5 * s.z() - std::abs(p.z())) - radius_m;
    case ShapeKind::Capsule: {
      const double along = std::clamp(p.z(), -0.5 * s.z(), 0.5 * s.z());
      return s.x() - (p - Eigen::Vector3d(0, 0, along)).norm() - radius_m;
    }
  }
  throw std::logic_error("clearance_m: unknown shape kind");
}

}  // namespace fingerbench::objects
