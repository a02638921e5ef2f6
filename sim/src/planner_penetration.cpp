#include "planner_penetration.hpp"

#include <algorithm>
#include <array>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

namespace fingerbench::sim::detail {
namespace {

// The first radius bounds the error at an object's edge (~0.1 mm); the planner's penetrations are
// mostly below it (it targets the touching surface), deeper ones take the larger radii.
constexpr std::array<double, 3> kShrinkRadiiM = {0.25e-3, 1e-3, 4e-3};
// A shrunk shape keeps at least this much of each dimension, so that GJK meets a solid.
constexpr double kMinShrunkM = 1e-4;

std::shared_ptr<fcl::CollisionGeometryd> make_shape(objects::ShapeKind kind,
                                                    const Eigen::Vector3d& s) {
  switch (kind) {
    case objects::ShapeKind::Box:
      return std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z());  // full side lengths
    case objects::ShapeKind::Sphere:
      return std::make_shared<fcl::Sphered>(s.x());
    case objects::ShapeKind::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.x(), s.z());  // z-aligned, centred
    case objects::ShapeKind::Capsule:
      return std::make_shared<fcl::Capsuled>(s.x(), s.z());  // cylindrical part length
  }
  return nullptr;
}

// The size of the primitive shrunk by r on every surface, and the largest r it allows.
Eigen::Vector3d shrunk_size(objects::ShapeKind kind, const Eigen::Vector3d& s, double r) {
  switch (kind) {
    case objects::ShapeKind::Box:
      return s - Eigen::Vector3d::Constant(2.0 * r);
    case objects::ShapeKind::Sphere:
      return {s.x() - r, 0.0, 0.0};
    case objects::ShapeKind::Cylinder:
      return {s.x() - r, s.y(), s.z() - 2.0 * r};
    case objects::ShapeKind::Capsule:
      return {s.x() - r, s.y(), s.z()};
  }
  return s;
}

double largest_radius(objects::ShapeKind kind, const Eigen::Vector3d& s) {
  switch (kind) {
    case objects::ShapeKind::Box:
      return 0.5 * (s.minCoeff() - kMinShrunkM);
    case objects::ShapeKind::Sphere:
    case objects::ShapeKind::Capsule:
      return s.x() - kMinShrunkM;
    case objects::ShapeKind::Cylinder:
      return std::min(s.x() - kMinShrunkM, 0.5 * (s.z() - kMinShrunkM));
  }
  return 0.0;
}

}  // namespace

PrimitiveDistance::PrimitiveDistance(objects::ShapeKind kind, const Eigen::Vector3d& size)
    : shape_(make_shape(kind, size)) {
  const double limit = largest_radius(kind, size);
  for (double r : kShrinkRadiiM) {
    const double radius = std::min(r, limit);
    if (radius <= 0.0 || (!shrunk_.empty() && radius <= shrunk_.back().radius_m)) continue;
    shrunk_.push_back({radius, make_shape(kind, shrunk_size(kind, size, radius))});
  }
  // libccd's GJK at FCL's default tolerance (1e-6) left 4-90 um errors on box-cylinder pairs
  // (measured); 1e-9 gives sub-micrometre distances.
  separation_.enable_nearest_points = true;
  separation_.enable_signed_distance = false;
  separation_.gjk_solver_type = fcl::GST_LIBCCD;
  separation_.distance_tolerance = 1e-9;
  contact_.num_max_contacts = 1;
  contact_.enable_contact = true;
  contact_.gjk_solver_type = fcl::GST_LIBCCD;
}

SignedDistance PrimitiveDistance::to_box(const fcl::Boxd& box, const Eigen::Isometry3d& box_pose,
                                         const Eigen::Isometry3d& pose,
                                         std::uint64_t* queries) const {
  SignedDistance out;
  fcl::DistanceResultd result;  // fresh per query: a reused result keeps the old minimum
  fcl::distance(&box, box_pose, shape_.get(), pose, separation_, result);
  ++*queries;
  if (result.min_distance > 0.0) {  // unsigned distance says -1 (or 0) when touching
    out.distance_m = result.min_distance;
    out.on_box = result.nearest_points[0];  // FCL 0.7: in the world (here: palm) frame
    out.on_object = result.nearest_points[1];
    return out;
  }
  // Each estimate is a lower bound on the depth (the rounded shape lies inside the primitive),
  // and so is the last radius whose shrunk shape still met the box (a point that deep inside the
  // primitive is in the box); the deeper of the two keeps the measure continuous where the
  // estimate switches radius.
  double known_depth_m = 0.0;
  for (const Shrunk& s : shrunk_) {
    result = fcl::DistanceResultd();
    fcl::distance(&box, box_pose, s.shape.get(), pose, separation_, result);
    ++*queries;
    if (!(result.min_distance > 0.0)) {
      known_depth_m = s.radius_m;
      continue;
    }
    const Eigen::Vector3d towards_box =
        (result.nearest_points[0] - result.nearest_points[1]) / result.min_distance;
    out.distance_m = std::min(-known_depth_m, result.min_distance - s.radius_m);
    out.on_box = result.nearest_points[0];
    out.on_object = result.nearest_points[1] + s.radius_m * towards_box;
    return out;
  }
  // Deeper than the largest radius: MPR's depth (collide does not run EPA). The contact point is
  // midway between the surfaces and the normal points from the box into the object.
  fcl::CollisionResultd contact;
  fcl::collide(&box, box_pose, shape_.get(), pose, contact_, contact);
  ++*queries;
  if (contact.numContacts() == 0) {  // MPR disagrees with GJK: at least the largest radius deep
    out.distance_m = -known_depth_m;
    out.on_box = out.on_object = pose.translation();
    return out;
  }
  const fcl::Contactd& c = contact.getContact(0);
  out.distance_m = -std::max(known_depth_m, c.penetration_depth);
  out.on_box = c.pos + 0.5 * c.penetration_depth * c.normal;
  out.on_object = c.pos - 0.5 * c.penetration_depth * c.normal;
  return out;
}

}  // namespace fingerbench::sim::detail
