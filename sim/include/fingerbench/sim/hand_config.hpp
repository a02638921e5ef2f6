#pragma once
// Parameters of the simulated BH8-280 and its wrist, each with its source. "FS" = the fact sheet
// ../shared/reference/barrett-hand.md; "notes" = ../shared/reference/bullet-fcl-notes.md.
// Values marked (estimate) are ours: Barrett does not publish them.
#include <Eigen/Geometry>

#include "fingerbench/core/kinematics.hpp"

namespace fingerbench::sim {

struct HandMassConfig {
  double palm_kg = 0.60858;  // FS 1.6: frame W with palm pad (W-MASS v5)
  // FS 1.6 palm COM (W-MASS v5, frame W), m in the palm frame.
  Eigen::Vector3d palm_com_m{5.0e-5, -4.46e-3, 0.03727};
  double knuckle_kg = 0.14109;    // FS 1.6: JHU prox_link (F1, F2 spread knuckles)
  double proximal_kg = 0.062139;  // FS 1.6: JHU med_link
  double distal_kg = 0.041377;    // FS 1.6: JHU dist_link
  // The two wrist slides (massless in reality; stiffly driven, so the value hardly matters).
  double wrist_link_kg = 0.5;
};

// The puck in position mode (MODE 3), as seen at the joints: a PID on counts whose output is
// clamped at the torque limit MT (grasp-physics.md section 2). At a stalled finger the motor
// applies min(limit, stiffness * error), so a target past the contact by more than limit /
// stiffness squeezes with exactly the limit, and raising the limit raises the squeeze one for one
// (the paper's "pressure, not motion", PAPER:80). Implemented with btMultiBodyJointMotor velocity
// rows (implicit, stable at 240 Hz): target velocity = clamp(speed_gain * error, +-max_speed), max
// impulse = torque * dt.
//
// The worm drive does not back-drive (single-start worms, FS 1.2; OWD runs the fingers with
// HOLD = 0 "because they're not backdrivable"): a load on the link cannot turn the motor. Modelled
// as what it is, static friction in the drive that resists only motion the motor is not driving:
// while the puck pushes a finger closed (error >= 0) the proximal joint cannot be pushed open, and
// while it drives it open the joint cannot be pushed closed, nor open faster than the motor turns
// the worm (the velocity row's speed law), up to worm_holding_torque_nm. The motor's own torque
// is unchanged by it, so a blocked finger squeezes with its limit.
struct FingerDriveConfig {
  double default_torque_limit_nm = 0.5;  // at the proximal joint (estimate, notes use 0.4-1.2)
  // One drive ceiling for every scenario: the largest torque limit the drive can apply at a
  // proximal joint. From the fact sheet (1.7): the fingertip torque sensor's +-1 N*m is "about
  // 2 kg (~20 N) at 5 cm", Barrett's only force figure; 20 N at the fingertip, 0.12 m from the
  // proximal axis (a2 + a3 of core::kinematics), is 2.4 N*m (MT 384 units), close to the 2.5 N*m
  // GraspIt's BH8-280 model uses for F1/F2 (grasp-physics.md section 2). Uncertain by about +-40 %:
  // no official fingertip force is published (15-20 N are quoted), the lever shrinks as the
  // contact moves inwards, and the worm's efficiency (folded in here) is not documented.
  double max_torque_limit_nm = 2.4;
  // The puck takes its torque limit (MT) as an integer: libbarrett sends N*m * IPNM / 125 at a
  // finger's proximal joint, IPNM = 20000 on hand pucks (reference 1.4), so 160 units per N*m
  // (6.25 mN*m steps). The drive applies the limit rounded to these units, as a real puck does,
  // while torque_limit() keeps the value asked for (as the host does), so increments accumulate
  // on both sides alike. 0 = continuous. The IPNM of a given hand is read at start-up (hw);
  // 20000 is the documented default, not measured on a real hand.
  double torque_units_per_nm = 160.0;
  // Proportional gain of the puck PID mapped to the proximal joint (estimate: the firmware's KP
  // scaling is not public). Barrett says the PID "tries to reach [the target] instantly" (BW), so
  // it saturates at small errors: 200 N*m/rad reaches the ceiling at 12 mrad (~980 counts) and
  // a 0.35 N*m grasp at 140 counts, far inside the grasp's close overshoot.
  double stiffness_nm_per_rad = 200.0;
  // Integral time of the PID (estimate; pucks have a KI, its scaling is not public). The
  // integral makes a finger stalled short of its target by less than limit / stiffness still
  // squeeze with its limit (as a grasp does when the object shifted while the fingers closed),
  // and is frozen while the output is clamped. 0 = a P loop.
  double integral_time_s = 0.05;
  // Static friction of the worm against back-driving (estimate: a self-locking worm holds loads
  // well beyond the motor's; 10 N*m is four times the ceiling and far above any grasp's load).
  // 0 = a back-drivable drive (for tests that need one).
  double worm_holding_torque_nm = 10.0;
  double speed_gain_per_s = 20.0;  // error (rad) -> target velocity (rad/s)
  double max_speed_rad_s = 2.0;    // ~140 deg in 1.2 s, the BH8-280's closing time (estimate)
  // TorqueSwitch (FS 1.2): the proximal link is blocked (in contact) and the drive torque exceeds
  // breakaway_torque_nm for breakaway_hold_s -> the proximal clutch slips: it keeps pressing with
  // the breakaway torque while the distal, driven by the same motor through its own worm, closes
  // with (limit - breakaway) * distal_torque_ratio; the counts are then the motor's, following
  // the distal. The motor driving open (PID output < 0) re-engages the clutch. Barrett does not
  // publish the breakaway torque; 1.5 N*m keeps the usual grasp torques (0.3-1.2 N*m) below it
  // (estimate).
  bool torque_switch = true;
  double breakaway_torque_nm = 1.5;
  double breakaway_hold_s = 0.02;
  // Distal torque per N*m of motor torque at the proximal joint beyond breakaway: 93.75/125 = 0.75
  // from the drivetrain ratios of FS 1.2 (both worms lossless; the real ones lose more).
  double distal_torque_ratio = 93.75 / 125.0;
  // Coupling before breakaway: btMultiBodyGearConstraint distal = proximal / 3 (FS 1.1), as stiff
  // as the worm drive; this caps the torque the coupling transmits (estimate).
  double coupling_max_torque_nm = 10.0;
  double spread_torque_nm = 3.0;  // spread is held (HOLD=1 in OWD) (estimate)
  double spread_stiffness_nm_per_rad = 100.0;
  double spread_max_speed_rad_s = 1.0;
  double link_friction = 1.0;  // Bullet multiplies: effective μ = object friction (object_body.hpp)
};

// The arm: three prismatic slides (world x, y, z) from a fixed base carry the palm, so the hand is
// moved with physical velocities (a teleported base would not drag the object).
struct WristConfig {
  double max_force_n = 400.0;         // per slide (estimate: far above hand + object weight)
  double position_gain_per_s = 30.0;  // profile position error (m) -> extra velocity (m/s)
  double default_speed_mps = 0.05;
  double acceleration_mps2 = 0.5;  // trapezoidal profile, no velocity step at the start of a lift
};

struct HandConfig {
  core::kinematics::HandGeometry geometry{};  // shared with the planner and the tactile model
  HandMassConfig masses{};
  FingerDriveConfig drive{};
  WristConfig wrist{};
  // Palm frame (core/kinematics.hpp) in world when the wrist slides are at zero. The default
  // points the palm down (palm z = world -z) with the palm base 0.25 m above the world origin.
  Eigen::Isometry3d mount = default_mount();

  static Eigen::Isometry3d default_mount() {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() =
        Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitX()).toRotationMatrix();
    m.translation() = Eigen::Vector3d(0.0, 0.0, 0.25);
    return m;
  }
};

// Throws std::invalid_argument naming the field ("HandConfig.drive.breakaway_torque_nm = nan:
// ...").
void validate(const HandConfig& c);

}  // namespace fingerbench::sim
