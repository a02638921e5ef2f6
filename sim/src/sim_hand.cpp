#include "fingerbench/sim/sim_hand.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fingerbench::sim {

SimHand::SimHand(Scene& scene, const SimHandConfig& config)
    : scene_(scene),
      layout_(config.layout),
      model_(layout_, scene.hand().config().geometry, scene.object().spec(), config.tactile),
      period_s_(0.0),
      next_sample_s_(0.0),
      frame_(layout_.tactel_count()),
      pad_forces_(layout_.pads().size(), 0.0) {
  if (!std::isfinite(config.tactile_rate_hz) || config.tactile_rate_hz <= 0.0 ||
      config.tactile_rate_hz > 1.0 / scene.dt_s() + 1e-9) {
    throw std::invalid_argument(
        "SimHandConfig.tactile_rate_hz = " + std::to_string(config.tactile_rate_hz) +
        ": must be > 0 and at most the physics rate");
  }
  period_s_ = 1.0 / config.tactile_rate_hz;
  last_counts_ = scene_.hand().motor_counts();
  sample();
  next_sample_s_ = scene_.time_s() + period_s_;
  listener_id_ = scene_.add_step_listener([this] { on_step(); });
}

SimHand::~SimHand() { scene_.remove_step_listener(listener_id_); }

void SimHand::on_step() {
  if (scene_.time_s() < next_sample_s_ - 1e-9 * scene_.dt_s()) return;
  sample();
  next_sample_s_ += period_s_;
}

void SimHand::sample() {
  const auto t0 = std::chrono::steady_clock::now();
  const HandBody& hand = scene_.hand();
  if (!hand.state_finite()) {
    if (!fault_) fault_ = {core::HandFault::ValueOutOfRange, -1};
    return;  // keep the last frame; the task loop sees the fault
  }
  const HandContactForces& c = scene_.contacts();
  const auto pads = layout_.pads();
  for (std::size_t i = 0; i < pads.size(); ++i) {
    const core::PadSpec& pad = pads[i];
    const auto k = static_cast<std::size_t>(pad.finger > 0 ? pad.finger - 1 : 0);
    switch (pad.site) {
      case core::PadSite::Inner:
        pad_forces_[i] = c.proximal_object_n[k];
        break;
      case core::PadSite::Outer:
      case core::PadSite::Fingertip:
        pad_forces_[i] = c.distal_object_n[k];
        break;
      case core::PadSite::Palm:
        pad_forces_[i] = c.palm_object_n;
        break;
    }
  }
  ContactState state;
  state.joints = hand.joint_angles();
  state.palm_pose = hand.palm_pose();
  state.object_pose = scene_.object_pose();
  state.pad_link_normal_force_n = pad_forces_;
  model_.sample(state, scene_.time_s(), frame_.seq + 1, frame_);
  tactile_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

core::MotorCounts SimHand::positions() {
  if (!scene_.hand().state_finite()) {
    if (!fault_) fault_ = {core::HandFault::ValueOutOfRange, -1};
    return last_counts_;
  }
  last_counts_ = scene_.hand().motor_counts();
  return last_counts_;
}

void SimHand::command_positions(const core::MotorCounts& target) {
  scene_.hand().command_counts(target);
}

void SimHand::set_torque_limit(int finger, double torque_nm) {
  if (!scene_.hand().set_torque_limit(finger, torque_nm) && !fault_) {
    fault_ = {core::HandFault::TorqueOverLimit, finger - 1};
  }
}

double SimHand::torque_limit(int finger) const { return scene_.hand().torque_limit(finger); }

void SimHand::make_safe() {}

}  // namespace fingerbench::sim
