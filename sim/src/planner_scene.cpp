// The planner's FCL scene: finger link boxes against the nominal object's primitives. Only
// primitive-primitive distances with GST_LIBCCD are trustworthy in FCL 0.7 (mesh signed distance
// is wrong, GST_INDEP asserts on box-cylinder, see bullet-fcl-notes.md section 3; libccd's EPA
// aborts on some penetrations, so planner_penetration measures depth without it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fcl/geometry/shape/box.h>

#include "fingerbench/sim/planner.hpp"
#include "planner_penetration.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

struct PlacedPrimitive {
  std::shared_ptr<detail::PrimitiveDistance> geometry;
  Eigen::Isometry3d pose;        // in the object frame
  double sphere_radius_m = 0;    // > 0: a sphere, measured in closed form (see box_distance)
  double bounding_radius_m = 0;  // of a sphere about pose's origin that holds the primitive
};

double bounding_radius(const objects::Primitive& p, double scale) {
  const Eigen::Vector3d s = p.size * scale;
  switch (p.kind) {
    case objects::ShapeKind::Box:
      return 0.5 * s.norm();
    case objects::ShapeKind::Sphere:
      return s.x();
    case objects::ShapeKind::Cylinder:
      return std::hypot(s.x(), 0.5 * s.z());
    case objects::ShapeKind::Capsule:
      return s.x() + 0.5 * s.z();
  }
  return std::numeric_limits<double>::infinity();
}

// Exact signed distance of a sphere to a box (box side lengths `sides`, sphere centre in the box
// frame) and the nearest points on the box surface and on the sphere (the sphere's point deepest
// towards the box), in the box frame.
double sphere_box_distance(const Eigen::Vector3d& sides, const Eigen::Vector3d& centre,
                           double radius, Eigen::Vector3d* on_box, Eigen::Vector3d* on_sphere) {
  const Eigen::Vector3d half = 0.5 * sides;
  const Eigen::Vector3d q = centre.cwiseAbs() - half;
  if ((q.array() > 0.0).any()) {
    const Eigen::Vector3d clamped = centre.cwiseMax(-half).cwiseMin(half);
    *on_box = clamped;
    const Eigen::Vector3d out = centre - clamped;  // outward from the box, towards the centre
    const double gap = out.norm();
    *on_sphere = gap > 0.0 ? Eigen::Vector3d(centre - radius / gap * out) : clamped;
    return gap - radius;
  }
  // Centre inside: the nearest face is the one with the largest (least negative) q.
  Eigen::Index axis = 0;
  const double depth = q.maxCoeff(&axis);
  const double side = centre(axis) < 0.0 ? -1.0 : 1.0;
  *on_box = centre;
  (*on_box)(axis) = side * half(axis);
  *on_sphere = centre;
  (*on_sphere)(axis) -= side * radius;
  return depth - radius;
}

std::string primitive_field(const objects::ObjectSpec& object, std::size_t index) {
  return "object '" + object.name + "'" +
         (object.source_file.empty() ? std::string() : " (" + object.source_file + ")") +
         " shapes[" + std::to_string(index) + "]";
}

std::shared_ptr<detail::PrimitiveDistance> make_geometry(const objects::Primitive& p, double scale,
                                                         const std::string& field) {
  const Eigen::Vector3d s = p.size * scale;
  auto positive = [&](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("planner: " + field + ": " + what + " must be > 0");
    }
  };
  switch (p.kind) {
    case objects::ShapeKind::Box:
      positive(s.x(), "size x");
      positive(s.y(), "size y");
      positive(s.z(), "size z");
      return std::make_shared<detail::PrimitiveDistance>(p.kind, s);
    case objects::ShapeKind::Sphere:
      positive(s.x(), "radius (size x)");
      return std::make_shared<detail::PrimitiveDistance>(p.kind, s);
    case objects::ShapeKind::Cylinder:
      positive(s.x(), "radius (size x)");
      positive(s.z(), "length (size z)");
      return std::make_shared<detail::PrimitiveDistance>(p.kind, s);
    case objects::ShapeKind::Capsule:
      positive(s.x(), "radius (size x)");
      positive(s.z(), "length (size z)");
      return std::make_shared<detail::PrimitiveDistance>(p.kind, s);
  }
  throw std::invalid_argument("planner: " + field + ": unknown shape kind");
}

// Link box centre in the link frame: half-way along x, on the link's axis (kinematics.cpp puts
// the pads on the +y face at half the thickness, so the inner face of this box is the pad face).
Eigen::Isometry3d link_box_offset(double length_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(0.5 * length_m, 0.0, 0.0));
  return t;
}

}  // namespace

struct ContactScene::Impl {
  kin::HandGeometry hand;
  std::vector<PlacedPrimitive> object;
  std::shared_ptr<fcl::Boxd> proximal_box;
  std::shared_ptr<fcl::Boxd> distal_box;
  Eigen::Isometry3d proximal_offset;
  Eigen::Isometry3d distal_offset;
  mutable std::vector<std::pair<double, std::size_t>> order;  // scratch: lower bound, primitive
  mutable std::uint64_t queries = 0;
  mutable double wall_s = 0.0;

  // Minimum signed distance of one placed box to the object; nearest points on the box and on the
  // object (palm frame).
  // Primitives are visited nearest-first by a bounding-sphere lower bound, and skipped once that
  // bound cannot beat the best distance so far: hollow objects are dozens of plates.
  double box_distance(const fcl::Boxd& box, const Eigen::Isometry3d& box_pose,
                      const Eigen::Isometry3d& object_pose, Eigen::Vector3d* on_box,
                      Eigen::Vector3d* on_object) const {
    const auto start = std::chrono::steady_clock::now();
    const double box_radius = 0.5 * box.side.norm();
    for (std::size_t i = 0; i < object.size(); ++i) {
      const Eigen::Vector3d centre = object_pose * object[i].pose.translation();
      order[i] = {
          (centre - box_pose.translation()).norm() - box_radius - object[i].bounding_radius_m, i};
    }
    std::sort(order.begin(), order.end());
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [lower_bound, index] : order) {
      if (lower_bound >= best) break;
      const PlacedPrimitive& p = object[index];
      double d = 0.0;
      Eigen::Vector3d nearest = Eigen::Vector3d::Zero();
      Eigen::Vector3d nearest_object = Eigen::Vector3d::Zero();
      if (p.sphere_radius_m > 0.0) {
        // Closed form: libccd's EPA over-estimates small sphere penetrations at box edges by up
        // to ~0.07 mm (measured), which shows as a jump in the distance at the touching count.
        const Eigen::Vector3d centre = box_pose.inverse() * (object_pose * p.pose).translation();
        d = sphere_box_distance(box.side, centre, p.sphere_radius_m, &nearest, &nearest_object);
        nearest = box_pose * nearest;
        nearest_object = box_pose * nearest_object;
        ++queries;
      } else {
        const detail::SignedDistance m =
            p.geometry->to_box(box, box_pose, object_pose * p.pose, &queries);
        d = m.distance_m;
        nearest = m.on_box;
        nearest_object = m.on_object;
      }
      if (d < best) {
        best = d;
        if (on_box != nullptr) *on_box = nearest;
        if (on_object != nullptr) *on_object = nearest_object;
      }
    }
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return best;
  }

  const fcl::Boxd& box(kin::Link link) const {
    return link == kin::Link::Distal ? *distal_box : *proximal_box;
  }
  const Eigen::Isometry3d& offset(kin::Link link) const {
    return link == kin::Link::Distal ? distal_offset : proximal_offset;
  }
};

ContactScene::ContactScene(const objects::ObjectSpec& object, const kin::HandGeometry& hand,
                           double scale)
    : impl_(std::make_unique<Impl>()) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw std::invalid_argument("planner: object size scale must be > 0 (got " +
                                std::to_string(scale) + ")");
  }
  const std::vector<objects::Primitive>& surface = object.outer_surface();
  if (surface.empty()) {
    throw std::invalid_argument("planner: object '" + object.name + "' has no shapes");
  }
  Impl& m = *impl_;
  m.hand = hand;
  for (std::size_t i = 0; i < surface.size(); ++i) {
    const objects::Primitive& p = surface[i];
    Eigen::Isometry3d pose = p.pose;
    pose.translation() *= scale;
    const double sphere_radius =
        p.kind == objects::ShapeKind::Sphere ? std::max(0.0, p.size.x() * scale) : 0.0;
    m.object.push_back({make_geometry(p, scale, primitive_field(object, i)), pose, sphere_radius,
                        bounding_radius(p, scale)});
  }
  m.order.resize(m.object.size());
  m.proximal_box =
      std::make_shared<fcl::Boxd>(hand.a2_m, hand.proximal_thickness_m, hand.link_width_m);
  m.distal_box = std::make_shared<fcl::Boxd>(hand.a3_m, hand.distal_thickness_m, hand.link_width_m);
  m.proximal_offset = link_box_offset(hand.a2_m);
  m.distal_offset = link_box_offset(hand.a3_m);
}

ContactScene::~ContactScene() = default;
ContactScene::ContactScene(ContactScene&&) noexcept = default;
ContactScene& ContactScene::operator=(ContactScene&&) noexcept = default;

double ContactScene::link_distance(int finger, kin::Link link, const kin::JointAngles& q,
                                   const Eigen::Isometry3d& object_pose) const {
  if (link == kin::Link::Knuckle) {
    throw std::invalid_argument("planner: the knuckle is not a contact link");
  }
  const Eigen::Isometry3d pose = kin::link_pose(impl_->hand, finger, link, q) * impl_->offset(link);
  return impl_->box_distance(impl_->box(link), pose, object_pose, nullptr, nullptr);
}

FingerContact ContactScene::link_contact(int finger, kin::Link link, const kin::JointAngles& q,
                                         const Eigen::Isometry3d& object_pose) const {
  const Eigen::Isometry3d frame = kin::link_pose(impl_->hand, finger, link, q);
  Eigen::Vector3d on_box = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_object = Eigen::Vector3d::Zero();
  FingerContact c;
  c.distance_m = impl_->box_distance(impl_->box(link), frame * impl_->offset(link), object_pose,
                                     &on_box, &on_object);
  c.link = link;
  // FCL 0.7 reports nearest points in the world (here: palm) frame.
  c.along_link_m = (frame.inverse() * on_box).x();
  c.on_link = on_box;
  c.on_object = object_pose.inverse() * on_object;
  return c;
}

FingerContact ContactScene::finger_contact(int finger, const kin::JointAngles& q,
                                           const Eigen::Isometry3d& object_pose) const {
  const FingerContact proximal = link_contact(finger, kin::Link::Proximal, q, object_pose);
  const FingerContact distal = link_contact(finger, kin::Link::Distal, q, object_pose);
  return distal.distance_m < proximal.distance_m ? distal : proximal;
}

const kin::HandGeometry& ContactScene::hand() const { return impl_->hand; }
std::uint64_t ContactScene::queries() const { return impl_->queries; }
double ContactScene::query_wall_s() const { return impl_->wall_s; }

}  // namespace fingerbench::sim
