#pragma once
// Planned sliding measured independently of the planner, as the perfect-planner fidelity check
// does: the contact point of a waypoint (on the touching link's pad face, at the planner's
// position along the link) moved to the next waypoint once as a material point of the link and
// once as one of the object; the tangential part of the difference is the sliding the plan
// demands (grasp-physics.md 1.2).
#include <algorithm>
#include <cstddef>

#include <Eigen/Geometry>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/sim/planner.hpp"

namespace fingerbench::sim::test {

inline Eigen::Vector3d pad_contact(const core::kinematics::HandGeometry& g, const PlanWaypoint& w,
                                   int f) {
  namespace kin = core::kinematics;
  const FingerContact& c = w.contacts[static_cast<std::size_t>(f - 1)];
  const double half_thickness =
      0.5 * (c.link == kin::Link::Proximal ? g.proximal_thickness_m : g.distal_thickness_m);
  return kin::link_pose(g, f, c.link, kin::joint_angles(w.counts)) *
         Eigen::Vector3d(c.along_link_m, half_thickness, 0.0);
}

// Sliding of finger f's contact from waypoint a to b (m); 0 where the touching link changes.
inline double sliding(const core::kinematics::HandGeometry& g, const PlanWaypoint& a,
                      const PlanWaypoint& b, int f) {
  namespace kin = core::kinematics;
  const auto k = static_cast<std::size_t>(f - 1);
  if (a.contacts[k].link != b.contacts[k].link) return 0.0;
  const kin::Link link = a.contacts[k].link;
  const Eigen::Isometry3d la = kin::link_pose(g, f, link, kin::joint_angles(a.counts));
  const Eigen::Isometry3d lb = kin::link_pose(g, f, link, kin::joint_angles(b.counts));
  const Eigen::Vector3d p = pad_contact(g, a, f);
  const Eigen::Vector3d normal = la.linear().col(1);
  Eigen::Vector3d relative =
      lb * (la.inverse() * p) - b.object_pose * (a.object_pose.inverse() * p);
  relative -= relative.dot(normal) * normal;
  return relative.norm();
}

inline double max_sliding(const core::kinematics::HandGeometry& g, const Plan& plan) {
  double worst = 0.0;
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    for (int f = 1; f <= 3; ++f) {
      worst = std::max(worst, sliding(g, plan.waypoints[i - 1], plan.waypoints[i], f));
    }
  }
  return worst;
}

}  // namespace fingerbench::sim::test
