#pragma once
// One step of the rolling planner (internal to the planner): the object pose components the path
// leaves free and the finger counts that make every contact roll (grasp-physics.md 1.2-1.4).
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/sim/planner.hpp"

namespace fingerbench::sim::detail {

// The tangential motion (m, in the plane of the link's pad face at a) of the contact point of
// finger f at waypoint a, moved once as a material point of its link and once as one of the
// object, from (q_a, object_a) to (q_b, object_b). Zero for rolling without slip, up to second
// order in the step (grasp-physics.md 1.2); the perfect-planner fidelity check measures the same.
Eigen::Vector3d contact_slide(const core::kinematics::HandGeometry& hand, int finger,
                              const FingerContact& at_a, const core::kinematics::JointAngles& q_a,
                              const Eigen::Isometry3d& object_a,
                              const core::kinematics::JointAngles& q_b,
                              const Eigen::Isometry3d& object_b);

// The step's desired motion of the object (palm axes, about its reference point) and which
// components of it are free: unit basis vectors (columns) of the translations and rotations the
// solver may add to the desired increment.
struct StepMotion {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();  // rotation vector (axis * angle)
  Eigen::Matrix<double, 3, Eigen::Dynamic> free_translation;
  Eigen::Matrix<double, 3, Eigen::Dynamic> free_rotation;
  int free_count() const {
    return static_cast<int>(free_translation.cols() + free_rotation.cols());
  }
};
// The free components of a path: translation across its direction and rotation about axes
// other than its own; all three of a kind the path does not prescribe.
StepMotion step_motion(const ObjectPath& path, int steps);

// The object pose after a step from `from`: translated by `translation` and rotated by
// `rotation` about its reference point.
Eigen::Isometry3d moved(const Eigen::Isometry3d& from, const Eigen::Vector3d& translation,
                        const Eigen::Vector3d& rotation);

struct RollingGuess {
  std::array<double, core::kFingerCount> counts{};  // touch counts (continuous)
  Eigen::VectorXd free;                             // free components (m, rad), StepMotion order
};

struct RollingSolution {
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
  RollingGuess solved;  // to warm-start the next step
};

// From waypoint a (object pose, touch counts with the previous spread, contacts) to the step's
// spread `spread_counts`: the free pose components and the continuous touch counts minimising
// the normal residual (signed distance + squeeze) and the two tangential ones (contact_slide) of
// every finger, by Levenberg-Marquardt with forward-difference Jacobians from `guess`. A finger
// that `wraps` holds both its links at the target (the object pressed into the crook between
// them) instead of the nearer one only, and slides along its curl.
RollingSolution solve_rolling_step(const ContactScene& scene, const Eigen::Isometry3d& object_a,
                                   const core::MotorCounts& touch_a,
                                   const std::array<FingerContact, core::kFingerCount>& contacts_a,
                                   std::int32_t spread_counts, const StepMotion& motion,
                                   const RollingGuess& guess, double target_m,
                                   const std::array<bool, core::kFingerCount>& wraps = {});

// Coupled joint angles of continuous counts (the kinematics is linear in the counts).
core::kinematics::JointAngles angles(const std::array<double, core::kFingerCount>& counts,
                                     std::int32_t spread_counts);

}  // namespace fingerbench::sim::detail
