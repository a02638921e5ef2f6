#pragma once
// The geometric planner for in-hand manipulation of a grasped object (the paper's section 3-4):
// from the grasp (motor counts and the object's pose in the palm frame) and a desired object path
// in the palm frame (a translation and a rotation about an axis through the object's reference
// point, split into steps), it computes per-waypoint motor counts and object poses along which
// every finger keeps its contact by ROLLING (grasp-physics.md 1.2-1.4). Per finger the distal is
// coupled at 1/3 of the proximal and the spread follows the path, so each finger has one unknown
// motor count. Keeping a finger merely on the moved surface constrains only the normal and
// silently demands sliding; rolling without slip also zeroes the two tangential components of
// the relative motion at each contact. Those 9 constraints leave the hand a low-dimensional family
// of object motions, so per step the planner solves the finger counts together with the object
// pose components the path leaves free (translation across the path's direction, rotation about
// axes other than the path's own): each finger at signed FCL distance -squeeze (links as boxes
// placed with core::kinematics::link_pose, the moved nominal object) and each contact point,
// moved once as a material point of its link and once of the object, arriving at the same place
// (damped Gauss-Newton, numerical Jacobians). The waypoint's object pose is the solved one; the
// counts are then each finger's first count at -squeeze on it (bracketing and bisection), and
// the contacts are re-found from FCL's nearest points, which is where rolling carried them.
// No physics, rigid bodies, nominal sizes: these idealisations are what make contact pressure
// decay over long motions in the physics.
//
// A path stops being feasible where a finger hits a joint limit, a contact leaves its link (past
// the fingertip, as the paper's tin run stopped when F3 reached its fingertip, PAPER:126), or no
// pose lets every contact roll (the best solution still slides more than max_slide_per_step_m).
//
// Waypoints are relative to the grasp: waypoint i = grasp + (touch(pose_i) - touch(pose_0)) per
// finger, so a grasp that squeezes beyond the nominal surface (as a torque-limited physical grasp
// does) keeps its squeeze, and a zero path returns the grasp itself. With a grasp from
// nominal_grasp() the waypoints touch the nominal surface exactly (to one count).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::sim {

// The desired object motion, in the palm frame. Waypoint i of N moves the object's reference point
// (its frame origin) by i/N of the translation along the translation's direction and rotates it
// by i/N of the angle about `rotation_axis` through that point; the spread moves by i/N of
// `spread_delta_rad`. The components the path leaves free (translation across its direction,
// rotation about other axes; all six for a path without translation and rotation) are what
// rolling requires them to be.
struct ObjectPath {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  double rotation_rad = 0.0;
  Eigen::Vector3d rotation_axis = Eigen::Vector3d::UnitZ();  // need not be normalised
  double spread_delta_rad = 0.0;                             // 0: the spread stays fixed
  // Number of steps: `steps` when > 0, else the fewest steps with no step longer than
  // max_step_m and no rotation step larger than max_step_rad (at least 1).
  int steps = 0;
  double max_step_m = 0.001;
  double max_step_rad = 0.0174533;  // 1 deg
  int step_count() const;           // throws std::invalid_argument on a non-finite/invalid path
};

// Errors of a real planner, to make drift a sweep parameter. Bias and noise are added to every
// step's increment of each finger's count, so they accumulate over the path like the errors of
// the paper's planner: waypoint i gets i * bias_counts plus a random walk of i Gaussian steps of
// std noise_counts (mt19937_64 + Box-Muller, one draw per step and finger in order F1, F2, F3).
// The spread is left exact. size_error: the planner believes the object is (1 + size_error) times
// its size (primitives scaled about the object's origin). finger_bias_counts adds a bias of each
// finger's own (a calibration error of one drive, e.g. F1/F2 opening while F3 does not). All zero
// = the exact nominal planner.
struct PlannerErrorModel {
  double bias_counts = 0.0;
  std::array<double, core::kFingerCount> finger_bias_counts{};
  double noise_counts = 0.0;
  double size_error = 0.0;
  std::uint64_t seed = 0;
  bool is_exact() const {
    return bias_counts == 0.0 && noise_counts == 0.0 && size_error == 0.0 &&
           finger_bias_counts == std::array<double, core::kFingerCount>{};
  }
};

// What to do when a step is infeasible: a finger cannot reach the nominal surface within its joint
// range, a contact leaves its link, or no rolling solution exists.
enum class UnreachablePolicy {
  Throw,     // PlanError naming the step and the finger (default)
  Truncate,  // stop before that step: Plan::truncated, Plan::truncation holds the message
};

struct PlannerOptions {
  core::kinematics::HandGeometry hand{};
  // Target signed distance is -squeeze_m: > 0 keeps the fingers pressing into the nominal surface.
  double squeeze_m = 0.0;
  UnreachablePolicy on_unreachable = UnreachablePolicy::Throw;
  // Bracketing: first step from the previous solution, doubled up to the maximum. The maximum
  // bounds how far a link moves between two evaluations (~1.7 um per count at the fingertip), so
  // no thin wall of a hollow object is stepped over.
  std::int32_t bracket_first_step_counts = 64;
  std::int32_t bracket_max_step_counts = 1024;
  // A step whose least-sliding solution still slides more than this at some contact (tangential
  // relative motion of the contact point as a material point of the link vs of the object) has
  // no rolling solution. With the spread held, exact rolling needs a special grasp (e.g. the
  // symmetric planar ones of default_setup, which roll to < 1 um per 1 mm step); a generic one
  // is locked (grasp-physics.md 1.3) and slides a little, or a lot where a contact changes
  // primitive. The default is the 0.5 mm per step the perfect-planner fidelity check accepts.
  double max_slide_per_step_m = 0.0005;
};

// The grasp a plan starts from: measured (or nominal) motor counts and the object pose, both in
// the palm frame.
struct Grasp {
  core::MotorCounts counts{};
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
};

// Which link of a finger touches the object at a waypoint, and where.
struct FingerContact {
  core::kinematics::Link link = core::kinematics::Link::Proximal;
  double along_link_m = 0.0;  // contact position along the link from its joint axis (x of link)
  double distance_m = 0.0;    // signed distance at the solved count (about -squeeze)
  Eigen::Vector3d on_link = Eigen::Vector3d::Zero();    // nearest point of the link, palm frame
  Eigen::Vector3d on_object = Eigen::Vector3d::Zero();  // nearest point of the object, its frame
  // Planned sliding from the previous waypoint (m): the tangential motion of the previous contact
  // point as a material point of the link relative to the object. 0 at the grasp and where the
  // touching link changed (a primitive change).
  double slide_m = 0.0;
};

struct PlanWaypoint {
  core::MotorCounts counts{};                                     // what the hand is commanded
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // planned object pose, palm
  std::array<std::int32_t, core::kFingerCount> touch_counts{};    // nominal touch (believed object)
  std::array<FingerContact, core::kFingerCount> contacts{};
};

struct Plan {
  std::vector<PlanWaypoint> waypoints;  // [0] = the grasp, [i] = after step i of the path
  int planned_steps = 0;                // steps of the path (waypoints.size() - 1 unless truncated)
  bool truncated = false;               // a step within planned_through was infeasible
  std::string truncation;               // the PlanError message that truncated the plan
  std::uint64_t fcl_queries = 0;        // distance queries (link box x primitive) over the plan
  double fcl_wall_s = 0.0;              // wall time spent in them
  double max_slide_m = 0.0;             // the largest FingerContact::slide_m of the plan
  // The last step the planner tried: planned_steps for a whole plan, the infeasible step of a
  // truncated one, less for a PathPlanner not asked for the rest (nothing is known beyond it).
  int planned_through = 0;
  std::vector<core::MotorCounts> trajectory() const;  // the counts of every waypoint
};

// A step is infeasible for finger 1..3 (a joint limit, its contact leaves the link, no rolling
// solution) or the spread leaves its range (finger 0). step = 0 for the grasp. The message names
// both and why, e.g. "planner: at step 14, finger F1 cannot clear the object's surface within its
// joint range (joint limit): ...".
class PlanError : public std::runtime_error {
 public:
  PlanError(int step, int finger, const std::string& what);
  int step() const { return step_; }
  int finger() const { return finger_; }

 private:
  int step_;
  int finger_;
};

// The finger links and the nominal object as FCL primitives: signed distances between them.
// Object primitives map to fcl::Boxd (full sides), Cylinderd and Capsuled (z-aligned, placed
// with the primitive's pose); each finger link is a box of the link's length, thickness and
// width, centred half-way along the link's x on its axis (the frame kinematics.cpp puts the pads
// on: the +y face is the inner face). Separated pairs use libccd GJK at a 1e-9 tolerance,
// penetrating pairs FCL's signed distance (GST_LIBCCD, EPA); spheres against the link boxes are
// measured in closed form, because EPA over-estimated small sphere penetrations at box edges by
// up to 0.07 mm. Not thread-safe (query counters and scratch): one scene per thread.
class ContactScene {
 public:
  // scale: the size the planner believes, about the object's origin (1 = nominal).
  ContactScene(const objects::ObjectSpec& object, const core::kinematics::HandGeometry& hand,
               double scale = 1.0);
  ~ContactScene();
  ContactScene(ContactScene&&) noexcept;
  ContactScene& operator=(ContactScene&&) noexcept;

  // Signed distance (m, < 0 = penetration depth) of one link of finger (1..3) to the object.
  double link_distance(int finger, core::kinematics::Link link,
                       const core::kinematics::JointAngles& q,
                       const Eigen::Isometry3d& object_pose) const;
  // The nearest points of one link of finger (1..3) and the object, their signed distance and
  // where along the link (slide_m is left 0).
  FingerContact link_contact(int finger, core::kinematics::Link link,
                             const core::kinematics::JointAngles& q,
                             const Eigen::Isometry3d& object_pose) const;
  // link_contact of the nearer of the proximal and distal links.
  FingerContact finger_contact(int finger, const core::kinematics::JointAngles& q,
                               const Eigen::Isometry3d& object_pose) const;
  double finger_distance(int finger, const core::kinematics::JointAngles& q,
                         const Eigen::Isometry3d& object_pose) const {
    return finger_contact(finger, q, object_pose).distance_m;
  }
  const core::kinematics::HandGeometry& hand() const;
  std::uint64_t queries() const;  // FCL distance queries so far
  double query_wall_s() const;    // wall time in them so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The count of finger (1..3) at which it just reaches -squeeze on the object, searched from
// start_counts by bracketing and bisection; the other fingers' counts in `counts` are ignored.
// Throws PlanError(step, finger) when the surface is out of the joint range.
std::int32_t solve_touch(const ContactScene& scene, int finger, const core::MotorCounts& counts,
                         const Eigen::Isometry3d& object_pose, const PlannerOptions& options,
                         int step);

// The initial grasp the simulator reproduces: each finger closed from fully open until it
// touches the nominal object at `object_pose` (palm frame), with the spread at spread_rad.
core::MotorCounts nominal_grasp(const objects::ObjectSpec& object,
                                const Eigen::Isometry3d& object_pose, double spread_rad,
                                const PlannerOptions& options = {});

// Plans `path` from `grasp`. Throws PlanError (or truncates, per options) on an infeasible step,
// std::invalid_argument on an invalid path, error model or options.
Plan plan_path(const objects::ObjectSpec& object, const Grasp& grasp, const ObjectPath& path,
               const PlannerOptions& options = {}, const PlannerErrorModel& errors = {});

// plan_path a step at a time, for a caller that executes only the part of the path it reaches
// (a trial whose task stops early): up to any step, the same waypoints, truncation and queries as
// plan_path's. The constructor validates and plans step 0 (the grasp's touch counts), throwing
// as plan_path does; reach() throws PlanError on an infeasible step under
// UnreachablePolicy::Throw.
class PathPlanner {
 public:
  PathPlanner(const objects::ObjectSpec& object, const Grasp& grasp, const ObjectPath& path,
              const PlannerOptions& options = {}, const PlannerErrorModel& errors = {});
  ~PathPlanner();
  PathPlanner(PathPlanner&&) noexcept;
  PathPlanner& operator=(PathPlanner&&) noexcept;

  // Plans the steps up to `step` not planned yet; whether waypoint `step` exists (false past the
  // path's end or a truncation before it).
  bool reach(std::size_t step);
  // Planned to the path's end, or truncated.
  bool finished() const;
  const Plan& plan() const;     // the plan so far
  Plan release() &&;            // the plan so far, moved out
  double steps_wall_s() const;  // wall time spent in reach() planning steps

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Sensible defaults per object, from its shape: the object centred between the fingers with a
// clearance above the palm, the spread, and the paper's kind of translation (across the hand,
// towards F1/F2, so F3's contact moves towards its fingertip).
//  * a sphere: three fingers at 120 deg (spread 60 deg);
//  * anything else (the tin standing along the palm normal, boxes, compounds): F1 and F2 on one
//    side, F3 opposite (spread 0).
struct PlanSetup {
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
  double spread_rad = 0.0;
  ObjectPath path;
};
// `spread_rad`: the spread to grasp with (default: 60 deg for a sphere, 0 otherwise); the object's
// place between the fingers and the path's length follow from it.
PlanSetup default_setup(const objects::ObjectSpec& object,
                        const core::kinematics::HandGeometry& hand = {},
                        std::optional<double> spread_rad = std::nullopt);
// default_setup's two halves: the object's place and the spread (path left empty), and the path
// from that place (probed with the planner: the costly half, which a scenario with a path of its
// own does not need).
PlanSetup default_placement(const objects::ObjectSpec& object,
                            const core::kinematics::HandGeometry& hand = {},
                            std::optional<double> spread_rad = std::nullopt);
ObjectPath default_path(const objects::ObjectSpec& object,
                        const core::kinematics::HandGeometry& hand, const PlanSetup& placement);

}  // namespace fingerbench::sim
