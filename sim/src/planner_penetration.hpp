// Signed distance of a finger-link box to one convex object primitive that never runs FCL's EPA.
// FCL 0.7's libccd EPA (signed distance of penetrating shapes) asserts inside
// ComputeVisiblePatch (gjk_libccd-inl.h) and aborts the process on some penetrating box-cylinder
// configurations the rolling planner reaches (measured: the coulomb check on the bottle).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/distance_request.h>
#include <Eigen/Geometry>

#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::sim::detail {

struct SignedDistance {
  double distance_m = 0.0;  // < 0: penetration depth
  Eigen::Vector3d on_box = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_object = Eigen::Vector3d::Zero();
};

// Separated pairs: GJK distance. Penetrating pairs: the separation s of the primitive shrunk by
// r (a box's sides, a cylinder's radius and length, a capsule's radius); that shape rounded by r
// is the primitive except within r of its edges, so the link box penetrates it by r - s. That is
// exact on the primitive's faces and curved sides, and leaves the link box's own edges sharp,
// where the planner decides that a contact leaves the link. Radii grow until the shrunk shape
// separates; beyond the largest, libccd's MPR contact depth. Every depth is a lower bound on the
// true one, so a touching pair never measures positive.
class PrimitiveDistance {
 public:
  // `size` as objects::Primitive has it, already scaled and validated (> 0).
  PrimitiveDistance(objects::ShapeKind kind, const Eigen::Vector3d& size);

  const fcl::CollisionGeometryd& shape() const { return *shape_; }

  SignedDistance to_box(const fcl::Boxd& box, const Eigen::Isometry3d& box_pose,
                        const Eigen::Isometry3d& pose, std::uint64_t* queries) const;

 private:
  struct Shrunk {
    double radius_m;
    std::shared_ptr<fcl::CollisionGeometryd> shape;
  };
  std::shared_ptr<fcl::CollisionGeometryd> shape_;
  std::vector<Shrunk> shrunk_;
  fcl::DistanceRequestd separation_;
  fcl::CollisionRequestd contact_;
};

}  // namespace fingerbench::sim::detail
