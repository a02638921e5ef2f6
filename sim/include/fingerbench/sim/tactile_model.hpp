#pragma once
// The tactile pad model: turns the geometry of the pads against the object, and the normal force
// Bullet computed on each link, into a pressure map per tactel; then the sensor (30 Hz sampling,
// 0-140 kPa, 0.7 kPa steps, seeded noise, offset drift and dead tactels). Evaluated at the sensor
// rate, never at every physics step.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/core/tactile.hpp"
#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::sim {

struct SensorModelConfig {
  core::SensorRange range{};       // clamp and quantisation
  double noise_std_kpa = 0.0;      // white Gaussian noise per tactel per frame
  double drift_kpa_per_s = 0.0;    // std of the random-walk offset rate per tactel
  double dead_fraction = 0.0;      // fraction of tactels that always read 0
  double layer_stiffness_kpa_per_mm = 40.0;  // compliant layer law (see tactile_model.cpp)
  std::uint64_t seed = 0;
};

// The normal force on each pad's link and the poses needed to place the pads, for one frame.
struct ContactState {
  core::kinematics::JointAngles joints;                // hand configuration
  Eigen::Isometry3d palm_pose = Eigen::Isometry3d::Identity();     // palm frame in world
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();   // object frame in world
  // Total normal force (N) Bullet applied between the object and the link carrying pad i, in
  // layout pad order (the same link may appear for several pads).
  std::span<const double> pad_link_normal_force_n;
};

class TactileModel {
 public:
  TactileModel(const core::TactileLayout& layout, const core::kinematics::HandGeometry& geometry,
               const objects::ObjectSpec& object, const SensorModelConfig& config);
  // Writes pressures (kPa) of every tactel into frame.pressures_kpa (sized to the layout), and
  // stamps time and seq. No allocation after construction.
  void sample(const ContactState& state, double time_s, std::uint64_t seq,
              core::TactileFrame& frame);
  // The noiseless, unquantised pressure map of the last sample (for tests and plots).
  std::span<const double> ideal_pressures_kpa() const { return ideal_; }

 private:
  struct Impl;
  std::vector<double> ideal_;
  std::shared_ptr<Impl> impl_;
};

}  // namespace fingerbench::sim
