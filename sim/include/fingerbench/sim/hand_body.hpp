#pragma once
// The BH8-280 as one btMultiBody built from core::kinematics (the planner's and tactile model's
// geometry), mounted on a driven wrist:
//
//   fixed base (world-aligned, at mount's position)
//    └ wrist x slide ─ wrist y slide ─ palm (z slide, rotated by mount)        links 0, 1, 2
//       ├ F1 knuckle (spread) ─ F1 proximal ─ F1 distal                        links 3, 4, 5
//       ├ F2 knuckle (spread) ─ F2 proximal ─ F2 distal                        links 6, 7, 8
//       └ F3 proximal ─ F3 distal (F3 has no spread joint)                     links 9, 10
//
// Each Bullet joint variable equals the kinematic joint angle (spread theta_1 for both knuckles,
// theta_k2, theta_k3 without the Phi offsets), so the sim and the planner agree on every pose.
// Link boxes: proximal a2 x thickness x width, distal a3 x thickness x width, on the link's x axis
// (the pads of core::kinematics::pad_pose lie exactly on their +y faces).
//
// Drives (hand_config.hpp): per finger a torque-limited proximal motor; the distal coupled at 1/3
// through a btMultiBodyGearConstraint (not resting on a limit: the notes measured 5 <-> 12 N
// chatter that way); the TorqueSwitch; the spread motor moving F1 and F2 mirrored; three wrist
// slides following a trapezoidal profile.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/sim/hand_config.hpp"

class btCollisionObject;
class btCollisionShape;
class btMultiBody;
class btMultiBodyConstraint;
class btMultiBodyGearConstraint;
class btMultiBodyJointLimitConstraint;
class btMultiBodyJointMotor;
class btMultiBodyLinkCollider;

namespace fingerbench::sim {

class World;

// Which part of the hand a collider belongs to. finger 0 = palm.
enum class HandPart : std::uint8_t { None, Palm, Proximal, Distal, Other };
struct HandLinkId {
  HandPart part = HandPart::None;
  int finger = 0;  // 1..3 for Proximal/Distal
};

// Contact forces on the hand links after a step (filled by the scene's contact sweep).
struct HandContactForces {
  std::array<double, core::kFingerCount> proximal_object_n{};  // normal force vs the object shell
  std::array<double, core::kFingerCount> distal_object_n{};
  double palm_object_n = 0.0;
  std::array<double, core::kFingerCount> proximal_any_n{};  // vs anything (object, table)
  std::array<bool, core::kFingerCount> finger_touching{};   // a contact point within touch distance
  // How much of its friction cone each finger's contact with the object uses: the tangential
  // force over mu times the normal force, summed over the finger's contact points (0 without
  // load, 1 when every point slides). Coulomb's law in a grasp assumes the whole cone carries
  // the load; a grasp whose normals do not balance in its plane uses some of it already.
  std::array<double, core::kFingerCount> cone_use{};
};

class HandBody {
 public:
  HandBody(World& world, const HandConfig& config);  // validates config
  ~HandBody();
  HandBody(const HandBody&) = delete;
  HandBody& operator=(const HandBody&) = delete;

  // ---- commands; they take effect at the next physics step --------------------------------
  // Puck position targets, motor counts in core::Motor order (clamped to the joint ranges).
  void command_counts(const core::MotorCounts& target);
  const core::MotorCounts& commanded_counts() const { return target_counts_; }
  // Torque limit at finger f's (1..3) proximal joint, N*m. Throws std::invalid_argument for a bad
  // finger or a NaN/negative value; values above drive.max_torque_limit_nm are clamped (returns
  // false then). The drive applies it in drive.torque_units_per_nm steps (applied_torque_limit);
  // torque_limit() returns the value asked for.
  bool set_torque_limit(int finger, double torque_nm);
  double torque_limit(int finger) const;
  double applied_torque_limit(int finger) const;
  // Wrist: move the palm by delta (world frame, m) at up to speed_mps along a straight line with
  // the configured acceleration. A new command replaces the remaining motion.
  void move_wrist_by(const Eigen::Vector3d& delta_m, double speed_mps);
  void move_wrist_to(const Eigen::Vector3d& offset_m, double speed_mps);  // offset from mount
  bool wrist_moving() const { return wrist_.speed_mps > 0.0 || wrist_.remaining_m() > 0.0; }
  Eigen::Vector3d wrist_offset_m() const;  // measured slide positions
  Eigen::Vector3d wrist_command_offset_m() const { return wrist_.position_m; }

  // ---- stepping (called by Scene around World::step) --------------------------------------
  void before_step(double dt_s);
  void after_step(double dt_s, const HandContactForces& forces);

  // ---- state -------------------------------------------------------------------------------
  core::kinematics::JointAngles joint_angles() const;  // measured, from the multibody
  // Motor encoder counts: coupled, the proximal angle's counts; after breakaway, the motor has run
  // on: (theta2 + theta3) * 93.75 : 1. Throws std::invalid_argument if the state is not finite.
  core::MotorCounts motor_counts() const;
  bool broken_away(int finger) const { return fingers_.at(index(finger)).broken_away; }
  double proximal_drive_torque_nm(int finger) const;  // applied by the motor in the last step
  bool state_finite() const;
  Eigen::Isometry3d palm_pose() const;  // palm frame (core/kinematics.hpp) in world
  Eigen::Isometry3d link_pose(int finger, core::kinematics::Link link) const;  // world
  Eigen::Isometry3d fingertip_pose(int finger) const;                          // world
  HandLinkId link_of(const btCollisionObject* o) const;
  const HandConfig& config() const { return config_; }
  btMultiBody& multibody() { return *mb_; }
  const btMultiBody& multibody() const { return *mb_; }

  // Multibody link indices (see the tree above).
  static constexpr int kWristX = 0, kWristY = 1, kPalm = 2;
  static int proximal_link(int finger);
  static int distal_link(int finger);
  static int knuckle_link(int finger);  // -1 for F3

 private:
  // The worm's static friction (hand_config.hpp): holding the proximal against opening while
  // the puck pushes closed, or moving it at the motor's pace while it drives open.
  enum class WormHold : std::uint8_t { AgainstOpening, DrivingOpen, Released };
  struct FingerState {
    bool broken_away = false;
    double over_breakaway_s = 0.0;
    double torque_limit_nm = 0.0;          // as asked for (clamped to the ceiling)
    double applied_torque_limit_nm = 0.0;  // in the puck's units
    double integral_rad_s = 0.0;           // the puck PID's integral of the proximal error
    double explicit_torque_nm = 0.0;       // applied as a joint torque in the last step
    double filtered_speed_rad_s = 0.0;     // proximal joint speed, low-passed (stall detection)
    bool pressed = false;                  // a link of this finger pressed something last step
    WormHold worm_hold = WormHold::Released;
    double worm_lock_rad = 0.0;  // the angle the worm holds the proximal at
  };
  double in_puck_units(double torque_nm) const;
  struct WristProfile {
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // commanded, offset from mount
    Eigen::Vector3d goal_m = Eigen::Vector3d::Zero();
    double max_speed_mps = 0.0;
    double speed_mps = 0.0;
    double remaining_m() const { return (goal_m - position_m).norm(); }
  };
  static std::size_t index(int finger);
  void build(World& world);
  void add_collider(World& world, int link, btCollisionShape* shape, bool touches);
  void drive_finger(int finger, double dt_s);
  // opening_rad: how far the motor turns the worm open this step (driving open only).
  void hold_worm(std::size_t k, WormHold hold, double q2, double opening_rad, double dt_s);
  // The puck PID at the proximal joint: output clamped at the finger's limit (N*m, closing > 0).
  struct PidOutput {
    double torque_nm;
    bool saturated;
  };
  PidOutput pid(FingerState& f, double error, double dt_s);
  void drive_proximal(int finger, FingerState& f, double error, double dt_s);
  // Whether a drive pushing closed at its limit is a torque source (see drive_proximal).
  bool acts_as_torque_source(const FingerState& f) const;
  void drive_wrist(double dt_s);

  World& world_;
  HandConfig config_;
  btMultiBody* mb_ = nullptr;  // owned: deleted in the destructor after removal
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;  // insertion order
  std::array<btMultiBodyJointMotor*, 3> wrist_motor_{};
  std::array<btMultiBodyJointMotor*, 2> spread_motor_{};
  std::array<btMultiBodyJointMotor*, core::kFingerCount> proximal_motor_{};
  std::array<btMultiBodyJointMotor*, core::kFingerCount> distal_motor_{};
  std::array<btMultiBodyGearConstraint*, core::kFingerCount> coupling_{};
  std::array<btMultiBodyJointLimitConstraint*, core::kFingerCount> worm_lock_{};
  std::array<Eigen::Vector3d, 11> com_offset_{};  // link COM in its kinematic frame
  Eigen::Isometry3d tip_in_distal_ = Eigen::Isometry3d::Identity();
  core::MotorCounts target_counts_{};
  std::array<FingerState, core::kFingerCount> fingers_{};
  WristProfile wrist_{};
};

}  // namespace fingerbench::sim
