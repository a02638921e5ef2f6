#pragma once
// BH8-280 kinematics (../shared/reference/barrett-hand.md section 1): motor counts <-> joint angles
// and forward kinematics of every link, fingertip and tactile pad. This is the single geometric
// model of the hand: the simulator builds its multibody from it and the planner plans with it.
//
// Frames (Barrett's modified D-H, Craig convention, T = RotX(alpha) TransX(a) RotZ(theta)
// TransZ(d)):
//  * palm frame: origin at the palm base, z out of the palm towards the object; F3 sits on +y,
//    F1 at x = -Aw and F2 at x = +Aw; at spread 0, F1 and F2 point along -y, opposite F3.
//  * link frames (Proximal, Distal): origin on the link's joint axis, x along the link towards
//    the next joint (or the tip), z along the joint axis. Closing (positive flexion) moves the link
//    towards its +y side, so the inner face that touches the object is the +y face.
//  * at zero flexion a finger lies flat, radially outward in the palm plane; 140 deg proximal
//    leans it 50 deg over the palm.
#include <array>
#include <cstdint>

#include <Eigen/Geometry>

#include "fingerbench/core/tactile.hpp"
#include "fingerbench/core/types.hpp"

namespace fingerbench::core::kinematics {

inline constexpr double kCountsPerRev = 4096.0;        // CTS on hand pucks
inline constexpr double kProximalRatio = 125.0;        // motor : proximal joint
inline constexpr double kDistalRelativeRatio = 375.0;  // motor : distal relative to proximal
inline constexpr double kSpreadRatio = 17.5;           // motor : spread
inline constexpr double kProximalMaxRad = 2.44346;     // 140 deg = 199 111 counts
inline constexpr double kDistalMaxRad = 0.837758;      // 48 deg
inline constexpr double kSpreadMaxRad = 3.14159265358979323846;
// CT, the pucks' close target: 195 000 counts, 137 deg (barrett-hand.md 1.3). A close command
// drives the fingers towards it; a finger blocked by the object stalls there at its torque limit.
inline constexpr std::int32_t kCloseTargetCounts = 195000;

double proximal_rad(std::int32_t counts);
std::int32_t proximal_counts(double rad);  // rounded to the nearest count
// Distal relative to proximal while coupled (before breakaway): 1/3 of the proximal angle.
double distal_coupled_rad(std::int32_t counts);
double spread_rad(std::int32_t counts);
std::int32_t spread_counts(double rad);

struct JointAngles {
  double spread_rad = 0.0;
  std::array<double, kFingerCount> proximal_rad{};  // theta_k2 (without the Phi2 offset)
  std::array<double, kFingerCount> distal_rad{};    // theta_k3 relative to proximal (no Phi3)
};

// Coupled (pre-breakaway) joint angles of a motor position.
JointAngles joint_angles(const MotorCounts& counts);
// Motor counts that give these proximal and spread angles (distal ignored: it is coupled).
MotorCounts motor_counts(const JointAngles& joints);

// Dimensions in metres; the values cited in the fact sheet (section 1.5). Link cross-sections and
// the palm surface height are our estimates from the JHU model (uncertain, see the fact sheet 7).
struct HandGeometry {
  double aw_m = 0.025;                // palm centre to F1/F2 spread axis
  double a1_m = 0.050;                // spread axis to proximal axis
  double a2_m = 0.070;                // proximal link
  double a3_m = 0.050;                // distal link, joint to tip
  double d3_m = 0.0095;               // tip offset, along the distal +y (tip row alpha -pi/2)
  double dw_m = 0.0754;               // palm base to the plane of the proximal axes
  double phi2_rad = 0.0429351;        // 2.46 deg
  double phi3_rad = 0.733038;         // 42 deg (sources give 39.5..45 deg; see the fact sheet 6.3)
  double palm_surface_z_m = 0.060;    // estimate
  double palm_half_extent_m = 0.045;  // palm modelled as a disc/box of this half size, estimate
  double link_width_m = 0.024;        // across the link (along its joint axis)
  double proximal_thickness_m = 0.020;  // along the link's y
  double distal_thickness_m = 0.016;
};

enum class Link : std::uint8_t { Knuckle, Proximal, Distal };

// Pose of a link frame of finger f (1..3) in the palm frame. Knuckle is frame 1 (after spread),
// Proximal frame 2, Distal frame 3.
Eigen::Isometry3d link_pose(const HandGeometry& g, int finger, Link link, const JointAngles& q);
// Fingertip frame (D-H "tip" row) in the palm frame.
Eigen::Isometry3d fingertip_pose(const HandGeometry& g, int finger, const JointAngles& q);
// Centre of a pad on its link face, z = outward normal of the pad (towards the object), x along
// the link. Inner pads sit on the proximal link's +y face, outer and fingertip pads on the distal
// link's +y face, the palm pad on the palm surface facing +z.
Eigen::Isometry3d pad_pose(const HandGeometry& g, const PadSpec& pad, const JointAngles& q);

}  // namespace fingerbench::core::kinematics
