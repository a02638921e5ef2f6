#pragma once
// The collision boxes of the BH8-280's links, in each link's kinematic frame
// (core/kinematics.hpp): the one description the multibody (hand_body.cpp) is built from and the
// replay (replay.hpp) draws, so that what a viewer shows is what Bullet collides.
#include <Eigen/Core>

#include "fingerbench/core/kinematics.hpp"

namespace fingerbench::sim {

struct LinkBox {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // full side lengths
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // box centre in the link frame
  bool collides = true;  // false: inertia only (the knuckles collide as a 1 mm dot)
};

// Proximal a2 x thickness x width, distal a3 x thickness x width, on the link's +x from its joint
// (the pads of core::kinematics::pad_pose lie on their +y faces).
LinkBox proximal_box(const core::kinematics::HandGeometry& g);
LinkBox distal_box(const core::kinematics::HandGeometry& g);
// The spread link of F1 and F2 (a1 long): its inertia; Bullet gives it no collision shape.
LinkBox knuckle_box(const core::kinematics::HandGeometry& g);
// The palm, from its base (z = 0) to its surface, centred on the palm axis.
LinkBox palm_box(const core::kinematics::HandGeometry& g);

}  // namespace fingerbench::sim
