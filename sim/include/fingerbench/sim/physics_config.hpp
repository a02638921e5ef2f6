#pragma once
// Physics settings of one simulated world, with the values that gave stable, jitter-free grasps
// on this machine (../shared/reference/bullet-fcl-notes.md section 2, "Settings that gave a
// stable grasp"). Every field is validated by validate(); an invalid value throws
// std::invalid_argument naming the field.
#include <Eigen/Core>

namespace fingerbench::sim {

struct PhysicsConfig {
  // Fixed physics rate. 240 Hz is the validated default (tests/sim/physics_*.cpp run at 240 Hz;
  // the notes measured identical squeeze forces at 240 Hz and 1 kHz). Use 1000 Hz for a lead ball
  // rattling in a thin-walled box (it sinks 5-8 mm into 4 mm walls at 240 Hz).
  double rate_hz = 240.0;
  int solver_iterations = 50;  // Bullet's default 10 drops μ = 0.3 grasps at 240 Hz
  // CF_HAS_FRICTION_ANCHOR on the finger and palm colliders: the biggest single win at 240 Hz.
  bool friction_anchors = true;
  // Contact ERP (si.m_erp2) and friction ERP: Bullet defaults, which the notes found adequate.
  double contact_erp = 0.2;
  double friction_erp = 0.2;
  // Start each step's multibody rows from the last step's impulses (Bullet's
  // SOLVER_USE_ARTICULATED_WARMSTARTING, factor 0.85). Off: it also warm-starts motor rows past
  // a bound that changed since (a row set to 0 N*m still pushed with the last step's torque).
  bool articulated_warmstarting = false;
  Eigen::Vector3d gravity_mps2{0.0, 0.0, -9.81};
  double dt_s() const { return 1.0 / rate_hz; }
};

// The static table the object rests on: its top surface is the plane z = top_z_m (world).
struct TableConfig {
  bool enabled = true;
  double top_z_m = 0.0;
  double centre_x_m = 0.0;  // world position of the top's centre
  double centre_y_m = 0.0;
  double half_extent_m = 0.5;  // square top, half side
  double thickness_m = 0.05;
  // Bullet multiplies the two bodies' coefficients: table-object μ = friction × object friction.
  double friction = 1.0;
};

// Throws std::invalid_argument("PhysicsConfig.rate_hz = ...: ...") on the first invalid field.
void validate(const PhysicsConfig& c);
void validate(const TableConfig& c);

}  // namespace fingerbench::sim
