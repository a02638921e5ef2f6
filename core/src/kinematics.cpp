// BH8-280 kinematics: the drivetrain ratios of the fact sheet section 1.2/1.4 and Barrett's
// modified D-H table of section 1.5 (Craig: T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d)).
#include "fingerbench/core/kinematics.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fingerbench::core::kinematics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;

double rad_per_count(double ratio) { return kTwoPi / (kCountsPerRev * ratio); }

std::int32_t to_counts(double rad, double ratio, const char* joint) {
  if (!std::isfinite(rad)) {
    throw std::invalid_argument(std::string("kinematics: ") + joint +
                                " angle is not finite (cannot convert to motor counts)");
  }
  // Saturate rather than overflow: a wild angle must not turn into undefined behaviour.
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  const double counts = std::round(rad / rad_per_count(ratio));
  if (counts >= kMax) return std::numeric_limits<std::int32_t>::max();
  if (counts <= kMin) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(counts);
}

void check_finger(int finger) {
  if (finger < 1 || finger > kFingerCount) {
    throw std::out_of_range("kinematics: finger " + std::to_string(finger) +
                            " is out of range (fingers are 1..3)");
  }
}

// One row of the modified D-H table: T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
Eigen::Isometry3d dh(double a, double alpha, double d, double theta) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  t.translate(Eigen::Vector3d(a, 0.0, 0.0));
  t.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0.0, 0.0, d));
  return t;
}

// Barrett's per-finger sign vectors r = [-1, 1, 0] and j = [1, 1, -1] (F1, F2, F3).
constexpr std::array<double, kFingerCount> kR{-1.0, 1.0, 0.0};
constexpr std::array<double, kFingerCount> kJ{1.0, 1.0, -1.0};

Eigen::Isometry3d knuckle(const HandGeometry& g, int k, const JointAngles& q) {
  return dh(kR[k] * g.aw_m, 0.0, g.dw_m, kR[k] * q.spread_rad - kJ[k] * kHalfPi);
}
Eigen::Isometry3d knuckle_to_proximal(const HandGeometry& g, int k, const JointAngles& q) {
  return dh(g.a1_m, kHalfPi, 0.0, q.proximal_rad[k] + g.phi2_rad);
}
Eigen::Isometry3d proximal_to_distal(const HandGeometry& g, int k, const JointAngles& q) {
  return dh(g.a2_m, 0.0, 0.0, q.distal_rad[k] + g.phi3_rad);
}
// The tip row: alpha = -pi/2 turns z onto the distal link's +y, so D3 is an offset towards the
// inner (closing) side of the distal link, in the flexion plane.
Eigen::Isometry3d distal_to_tip(const HandGeometry& g) { return dh(g.a3_m, -kHalfPi, g.d3_m, 0.0); }

// Pad frame on a link's +y face: x along the link, z = the face's outward normal (+y of the
// link), y = z cross x = -z of the link. That is RotX(-pi/2) about the pad centre.
Eigen::Isometry3d on_plus_y_face(const Eigen::Isometry3d& link, double along_m,
                                 double half_thick_m) {
  Eigen::Isometry3d t = link;
  t.translate(Eigen::Vector3d(along_m, half_thick_m, 0.0));
  t.rotate(Eigen::AngleAxisd(-kHalfPi, Eigen::Vector3d::UnitX()));
  return t;
}

}  // namespace

double proximal_rad(std::int32_t counts) { return counts * rad_per_count(kProximalRatio); }
std::int32_t proximal_counts(double rad) { return to_counts(rad, kProximalRatio, "proximal"); }
double distal_coupled_rad(std::int32_t counts) {
  return counts * rad_per_count(kDistalRelativeRatio);
}
double spread_rad(std::int32_t counts) { return counts * rad_per_count(kSpreadRatio); }
std::int32_t spread_counts(double rad) { return to_counts(rad, kSpreadRatio, "spread"); }

JointAngles joint_angles(const MotorCounts& counts) {
  JointAngles q;
  q.spread_rad = spread_rad(counts[static_cast<std::size_t>(Motor::Spread)]);
  for (std::size_t k = 0; k < kFingerCount; ++k) {
    q.proximal_rad[k] = proximal_rad(counts[k]);
    q.distal_rad[k] = distal_coupled_rad(counts[k]);
  }
  return q;
}

MotorCounts motor_counts(const JointAngles& joints) {
  MotorCounts counts{};
  for (std::size_t k = 0; k < kFingerCount; ++k)
    counts[k] = proximal_counts(joints.proximal_rad[k]);
  counts[static_cast<std::size_t>(Motor::Spread)] = spread_counts(joints.spread_rad);
  return counts;
}

Eigen::Isometry3d link_pose(const HandGeometry& g, int finger, Link link, const JointAngles& q) {
  check_finger(finger);
  const int k = finger - 1;
  Eigen::Isometry3d t = knuckle(g, k, q);
  if (link == Link::Knuckle) return t;
  t = t * knuckle_to_proximal(g, k, q);
  if (link == Link::Proximal) return t;
  return t * proximal_to_distal(g, k, q);
}

Eigen::Isometry3d fingertip_pose(const HandGeometry& g, int finger, const JointAngles& q) {
  return link_pose(g, finger, Link::Distal, q) * distal_to_tip(g);
}

Eigen::Isometry3d pad_pose(const HandGeometry& g, const PadSpec& pad, const JointAngles& q) {
  switch (pad.site) {
    case PadSite::Inner:
      return on_plus_y_face(link_pose(g, pad.finger, Link::Proximal, q), 0.5 * g.a2_m,
                            0.5 * g.proximal_thickness_m);
    case PadSite::Outer:
    case PadSite::Fingertip:
      return on_plus_y_face(link_pose(g, pad.finger, Link::Distal, q), 0.5 * g.a3_m,
                            0.5 * g.distal_thickness_m);
    case PadSite::Palm:
      break;
  }
  // Palm pad: centred on the palm axis, on the palm surface, normal +z, axes as the palm's.
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(0.0, 0.0, g.palm_surface_z_m));
  return t;
}

}  // namespace fingerbench::core::kinematics
