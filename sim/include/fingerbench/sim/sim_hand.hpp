#pragma once
// core::Hand on the simulated BH8-280 of a Scene. Motor positions are the multibody's joint
// angles in counts (core::kinematics); position commands become the puck PD targets; the torque
// limit is the proximal joint's (N*m). Tactile frames come from sim::TactileModel, fed with the
// per-pad-link normal force of Bullet's manifolds (applied impulse / dt, read after the step) and
// the measured poses, once per sensor period (30 Hz by default), never every physics step. The
// frame due at time t is taken right after the physics step that reaches t.
#include <cstdint>
#include <vector>

#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/tactile.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/tactile_model.hpp"

namespace fingerbench::sim {

struct SimHandConfig {
  core::TactileLayout layout = core::TactileLayout::pps_robotouch();
  TactileModelConfig tactile{};
  double tactile_rate_hz = 30.0;  // the PPS pads' sampling rate (paper section 3)
};

class SimHand final : public core::Hand {
 public:
  // The scene must outlive the hand. Samples a first frame at the scene's current time.
  SimHand(Scene& scene, const SimHandConfig& config);
  ~SimHand() override;
  SimHand(const SimHand&) = delete;
  SimHand& operator=(const SimHand&) = delete;

  const core::TactileLayout& tactile_layout() const override { return layout_; }
  // Measured counts; when the physics state is not finite, the last good counts and a latched
  // ValueOutOfRange fault.
  core::MotorCounts positions() override;
  const core::TactileFrame& tactile() override { return frame_; }
  void command_positions(const core::MotorCounts& target) override;
  // Throws std::invalid_argument for a bad finger or a NaN/negative torque. A torque above the
  // hand's ceiling (HandConfig::drive.max_torque_limit_nm) is clamped and latches TorqueOverLimit,
  // as a puck refuses an MT above its limit.
  void set_torque_limit(int finger, double torque_nm) override;
  double torque_limit(int finger) const override;
  // increment_torque is core::Hand's: the limit rises by delta, and so does the squeeze of a
  // finger whose drive is stalled at it (the puck's PID is clamped at MT, hand_config.hpp).
  core::FaultStatus fault() const override { return fault_; }
  // Keeps the current position targets and torque limits: the grasp is held as it is (commanding
  // the measured positions instead would release the squeeze and drop the object).
  void make_safe() override;

  // ---- for trials, tests and benchmarks -------------------------------------------------
  const TactileModel& tactile_model() const { return model_; }
  std::uint64_t frames_sampled() const { return frame_.seq; }
  double tactile_wall_s() const { return tactile_wall_s_; }  // wall time inside sample()
  // The per-pad-link forces of the last frame, layout pad order.
  const std::vector<double>& pad_link_forces_n() const { return pad_forces_; }

 private:
  void on_step();
  void sample();

  Scene& scene_;
  core::TactileLayout layout_;
  TactileModel model_;
  double period_s_;
  double next_sample_s_;
  core::TactileFrame frame_;
  std::vector<double> pad_forces_;
  core::MotorCounts last_counts_{};
  core::FaultStatus fault_{};
  double tactile_wall_s_ = 0.0;
  std::size_t listener_id_ = 0;
};

}  // namespace fingerbench::sim
