#pragma once
// Hollow, closed boxes and cylinders: their cavity, and their shell expanded into primitives
// that a physics engine can collide an inner mass against (Bullet has no hollow primitives).
#include <vector>

#include <Eigen/Core>

#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::objects {

// Segments of a hollow cylinder's side wall unless the file says otherwise. The side is a
// polygon circumscribing the nominal circle (faces touch it in their middle); with 32 segments
// its corners stand out by r (1/cos(pi/32) - 1) = 0.48 % of r (0.19 mm on r = 40 mm).
inline constexpr int kDefaultCylinderSegments = 32;

// True for the kinds that can be hollow (box, cylinder).
bool can_be_hollow(ShapeKind kind);

// The empty inside of a closed shell: the outer shape shrunk by `wall_m` on every side, same pose.
Primitive cavity_of(const Primitive& outer, double wall_m);

// The shell as non-overlapping primitives in the object frame. Box: 6 plates (top and bottom full
// size, then the ±y walls, then the ±x walls between them). Cylinder: top and bottom discs and
// `segments` boxes of radial thickness `wall_m` around the side. Throws std::invalid_argument
// for other kinds, a wall that leaves no cavity, or fewer than 3 segments.
std::vector<Primitive> shell_primitives(const Primitive& outer, double wall_m,
                                        int segments = kDefaultCylinderSegments);

// How far a ball of `radius_m` centred at `centre_m` (object frame) stays from the walls of the
// primitive `inside` (its free space): >= 0 when it fits, negative by the overlap otherwise.
double clearance_m(const Primitive& inside, const Eigen::Vector3d& centre_m, double radius_m);

}  // namespace fingerbench::objects
