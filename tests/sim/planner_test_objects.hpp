#pragma once
// Objects built in code for the planner tests (independent of the catalogue files).
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::sim::test {

inline objects::ObjectSpec single_primitive(std::string name, objects::ShapeKind kind,
                                            const Eigen::Vector3d& size) {
  objects::ObjectSpec spec;
  spec.name = std::move(name);
  spec.mass_kg = 0.4;
  objects::Primitive p;
  p.kind = kind;
  p.size = size;
  spec.shapes.push_back(p);
  return spec;
}

// The paper's tin: r 38.1 mm, 112.7 mm long (axis = object z).
inline objects::ObjectSpec tin() {
  return single_primitive("test-tin", objects::ShapeKind::Cylinder, {0.0381, 0.0381, 0.1127});
}
inline objects::ObjectSpec ball() {
  return single_primitive("test-ball", objects::ShapeKind::Sphere, {0.0425, 0.0, 0.0});
}
inline objects::ObjectSpec block() {
  return single_primitive("test-block", objects::ShapeKind::Box, {0.06, 0.07, 0.10});
}

// Object z along the palm's +x (a standing object grasped from the side), at `position`.
inline Eigen::Isometry3d lying_along_x(const Eigen::Vector3d& position) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitY()).matrix();
  pose.translation() = position;
  return pose;
}

}  // namespace fingerbench::sim::test
