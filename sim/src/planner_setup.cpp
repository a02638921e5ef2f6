// Default grasp set-ups per object shape: where the object sits in the palm frame, the spread,
// and the paper's kind of path (a translation across the hand towards F1/F2).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "fingerbench/sim/planner.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

constexpr double kPalmClearanceM = 0.015;  // object's lowest point above the palm surface
constexpr double kOpenClearanceM = 0.002;  // open fingers must clear the object by this much
constexpr double kProbeLengthM = 0.060;
constexpr double kSphereSpreadRad = std::numbers::pi / 3.0;  // three fingers 120 deg apart

// Half extents of a primitive's axis-aligned box in the object frame (conservative for
// cylinders and capsules) and its centre.
Eigen::AlignedBox3d object_bounds(const objects::ObjectSpec& object) {
  Eigen::AlignedBox3d bounds;
  for (const objects::Primitive& p : object.outer_surface()) {
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    switch (p.kind) {
      case objects::ShapeKind::Box:
        half = 0.5 * p.size;
        break;
      case objects::ShapeKind::Sphere:
        half = Eigen::Vector3d::Constant(p.size.x());
        break;
      case objects::ShapeKind::Cylinder:
        half = Eigen::Vector3d(p.size.x(), p.size.x(), 0.5 * p.size.z());
        break;
      case objects::ShapeKind::Capsule:
        half = Eigen::Vector3d(p.size.x(), p.size.x(), 0.5 * p.size.z() + p.size.x());
        break;
    }
    const Eigen::Vector3d extent = p.pose.linear().cwiseAbs() * half;
    bounds.extend(p.pose.translation() - extent);
    bounds.extend(p.pose.translation() + extent);
  }
  return bounds;
}

bool is_sphere(const objects::ObjectSpec& object) {
  const std::vector<objects::Primitive>& surface = object.outer_surface();
  return surface.size() == 1 && surface.front().kind == objects::ShapeKind::Sphere;
}

// Where the closing planes of the three fingers meet on the palm's y axis: F3 closes in x = 0,
// F1 and F2 in vertical planes through their spread axes (x = -/+Aw) at the spread angle. At
// spread 0 they are parallel, and the object is centred between F1/F2 and F3.
double finger_planes_centre_y(const kin::HandGeometry& hand, double spread_rad) {
  if (spread_rad < 1e-3) return 0.0;
  const double direction = -(0.5 * std::numbers::pi + spread_rad);  // F1's radial direction
  return hand.aw_m * std::tan(direction);
}

bool open_fingers_clear(const ContactScene& scene, double spread_rad,
                        const Eigen::Isometry3d& pose) {
  core::MotorCounts open{};
  open[static_cast<std::size_t>(core::Motor::Spread)] = kin::spread_counts(spread_rad);
  const kin::JointAngles q = kin::joint_angles(open);
  for (int f = 1; f <= core::kFingerCount; ++f) {
    if (scene.finger_distance(f, q, pose) < kOpenClearanceM) return false;
  }
  return true;
}

}  // namespace

PlanSetup default_placement(const objects::ObjectSpec& object, const kin::HandGeometry& hand,
                            std::optional<double> spread_rad) {
  if (object.outer_surface().empty()) {
    throw std::invalid_argument("planner: object '" + object.name + "' has no shapes");
  }
  PlanSetup setup;
  const bool sphere = is_sphere(object);
  setup.spread_rad = spread_rad.value_or(sphere ? kSphereSpreadRad : 0.0);

  // A standing object grasped from the side: its z (up on the table) along the palm's +x, so
  // F1 and F2 hold it at two heights and F3 opposes them, all wrapping its side.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (!sphere) {
    pose.linear() = Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitY()).matrix();
  }
  Eigen::AlignedBox3d bounds;  // of the object in the palm frame, before translation
  const Eigen::AlignedBox3d local = object_bounds(object);
  for (int corner = 0; corner < 8; ++corner) {
    bounds.extend(pose.linear() *
                  local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
  }
  pose.translation() = Eigen::Vector3d(
      -bounds.center().x(), finger_planes_centre_y(hand, setup.spread_rad) - bounds.center().y(),
      hand.palm_surface_z_m + kPalmClearanceM - bounds.min().z());
  // Lift the object out of the open fingers' way if it would touch them (e.g. a wide sphere
  // over F3's base); give up after 10 cm.
  const ContactScene scene(object, hand);
  for (int i = 0; i < 50 && !open_fingers_clear(scene, setup.spread_rad, pose); ++i) {
    pose.translation().z() += 0.002;
  }
  setup.object_pose = pose;
  return setup;
}

ObjectPath default_path(const objects::ObjectSpec& object, const kin::HandGeometry& hand,
                        const PlanSetup& placement) {
  // Across the hand towards F1/F2 (-y), as in the paper's cylinder task: F1/F2 open, F3 follows
  // and its contact moves towards its fingertip. The length is 3/4 of what the fingers can
  // follow (probed in 1 mm steps up to kProbeLengthM), whole millimetres, in 1 mm steps.
  ObjectPath path;
  path.steps = 0;
  path.max_step_m = 0.001;
  path.translation_m = Eigen::Vector3d(0.0, -kProbeLengthM, 0.0);
  PlannerOptions probe_options;
  probe_options.hand = hand;
  probe_options.on_unreachable = UnreachablePolicy::Truncate;
  const Eigen::Isometry3d& pose = placement.object_pose;
  const Grasp grasp{nominal_grasp(object, pose, placement.spread_rad, probe_options), pose};
  const Plan probe = plan_path(object, grasp, path, probe_options);
  const double reachable_m = static_cast<double>(probe.waypoints.size() - 1) * 0.001;
  const double length_m = std::max(0.001, std::floor(0.75 * reachable_m * 1000.0) / 1000.0);
  path.translation_m = Eigen::Vector3d(0.0, -length_m, 0.0);
  return path;
}

PlanSetup default_setup(const objects::ObjectSpec& object, const kin::HandGeometry& hand,
                        std::optional<double> spread_rad) {
  PlanSetup setup = default_placement(object, hand, spread_rad);
  setup.path = default_path(object, hand, setup);
  return setup;
}

}  // namespace fingerbench::sim
