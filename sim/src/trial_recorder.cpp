#include "fingerbench/sim/trial_recorder.hpp"

#include <algorithm>
#include <limits>

namespace fingerbench::sim {

TrialRecorder::TrialRecorder(Scene& scene, SimHand& hand, bool record_series, double rate_hz,
                             bool record_replay)
    : scene_(scene), hand_(hand), record_series_(record_series), period_s_(1.0 / rate_hz) {
  if (record_replay) replay_.emplace(scene, hand, rate_hz);
  events_.reserve(1 << 14);
  if (record_series_) series_.reserve(1 << 13);
  min_kpa_.fill(std::numeric_limits<double>::infinity());
  max_kpa_.fill(0.0);
  next_sample_s_ = scene_.time_s();
  listener_ = scene_.add_step_listener([this] {
    if (scene_.time_s() + 1e-12 >= next_sample_s_) {
      sample();
      next_sample_s_ += period_s_;
    }
  });
}

TrialRecorder::~TrialRecorder() { scene_.remove_step_listener(listener_); }

void TrialRecorder::on_event(const core::Event& e) noexcept {
  // Reserved up front; a very long task may still grow it (outside the policy's own tick).
  try {
    events_.push_back(e);
  } catch (...) {
  }
}

void TrialRecorder::begin_task() {
  counting_ = true;
  for (int f = 1; f <= core::kFingerCount; ++f)
    touching_[static_cast<std::size_t>(f - 1)] = scene_.finger_touching(f);
  cone_use_at_start_ = scene_.contacts().cone_use;
}

void TrialRecorder::after_tick(const core::TaskOutcome& so_far) {
  for (std::size_t f = 0; f < core::kFingerCount; ++f) {
    min_kpa_[f] = std::min(min_kpa_[f], so_far.pressures_kpa[f]);
    max_kpa_[f] = std::max(max_kpa_[f], so_far.pressures_kpa[f]);
  }
}

void TrialRecorder::sample() {
  if (counting_) {
    for (int f = 1; f <= core::kFingerCount; ++f) {
      const auto i = static_cast<std::size_t>(f - 1);
      const bool now = scene_.finger_touching(f);
      if (touching_[i] && !now) ++breaks_[i];
      touching_[i] = now;
    }
  }
  if (replay_) {
    const auto phase = std::find(kReplayPhases.begin(), kReplayPhases.end(), phase_);
    replay_->sample(scene_.time_s(), static_cast<std::size_t>(phase - kReplayPhases.begin()));
  }
  if (!record_series_) return;
  SeriesSample s;
  s.time_s = scene_.time_s();
  s.counts = hand_.positions();
  s.target_counts = scene_.hand().commanded_counts();
  s.max_pressure_kpa =
      core::finger_max_pressure(hand_.tactile_layout(), hand_.tactile().pressures_kpa);
  const Eigen::Isometry3d pose = scene_.object_pose();
  const Eigen::Quaterniond q(pose.linear());
  s.object_pose = {pose.translation().x(),
                   pose.translation().y(),
                   pose.translation().z(),
                   q.w(),
                   q.x(),
                   q.y(),
                   q.z()};
  const HandContactForces& c = scene_.contacts();
  for (std::size_t f = 0; f < core::kFingerCount; ++f) {
    s.proximal_force_n[f] = c.proximal_object_n[f];
    s.distal_force_n[f] = c.distal_object_n[f];
    s.cone_use[f] = c.cone_use[f];
    s.torque_limit_nm[f] = hand_.torque_limit(static_cast<int>(f) + 1);
    const Eigen::Vector3d tip = scene_.fingertip_pose(static_cast<int>(f) + 1).translation();
    s.fingertip_m[f] = {tip.x(), tip.y(), tip.z()};
  }
  if (scene_.object().inner_mass_count() == 0) {
    s.inner_mass_in_object_m.fill(std::numeric_limits<double>::quiet_NaN());
  } else {
    const Eigen::Vector3d local = pose.inverse() * scene_.object().inner_mass_position(0);
    s.inner_mass_in_object_m = {local.x(), local.y(), local.z()};
  }
  s.phase = phase_;
  series_.push_back(std::move(s));
}

void TrialRecorder::fill_metrics(TrialMetrics& m) const {
  m.contact_breaks = breaks_;
  for (std::size_t f = 0; f < core::kFingerCount; ++f) {
    m.min_pressure_kpa[f] = std::isfinite(min_kpa_[f]) ? min_kpa_[f] : 0.0;
    m.max_pressure_kpa[f] = max_kpa_[f];
  }
  m.cone_use_at_start = cone_use_at_start_;
}

}  // namespace fingerbench::sim
