#pragma once
// What a trial records: every decision event (the task loop's sink), the 30 Hz series (motor
// counts, per-finger maximum pressure, object pose, phase) when asked for, and the ground-truth
// tallies behind the metrics (contact breaks, pressure extremes during the task).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/sim/replay.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::sim {

class TrialRecorder final : public core::EventSink {
 public:
  // Samples at rate_hz on the scene's step hook; series rows are kept only when record_series,
  // replay frames (replay.hpp) only when record_replay.
  TrialRecorder(Scene& scene, SimHand& hand, bool record_series, double rate_hz,
                bool record_replay = false);
  ~TrialRecorder() override;
  TrialRecorder(const TrialRecorder&) = delete;
  TrialRecorder& operator=(const TrialRecorder&) = delete;

  void on_event(const core::Event& e) noexcept override;
  void set_phase(std::string phase) { phase_ = std::move(phase); }
  // From here on pressure extremes and contact breaks count (task and hold).
  void begin_task();
  void after_tick(const core::TaskOutcome& so_far);
  void fill_metrics(TrialMetrics& m) const;

  std::vector<core::Event> take_events() { return std::move(events_); }
  std::vector<SeriesSample> take_series() { return std::move(series_); }
  ReplayRecording take_replay() { return replay_ ? replay_->take() : ReplayRecording{}; }

 private:
  void sample();

  Scene& scene_;
  SimHand& hand_;
  bool record_series_;
  double period_s_;
  double next_sample_s_ = 0.0;
  std::size_t listener_ = 0;
  std::string phase_ = "close";
  std::optional<ReplayRecorder> replay_;
  bool counting_ = false;
  std::vector<core::Event> events_;
  std::vector<SeriesSample> series_;
  std::array<bool, core::kFingerCount> touching_{};
  std::array<int, core::kFingerCount> breaks_{};
  core::FingerValues min_kpa_{};
  core::FingerValues cone_use_at_start_{};
  core::FingerValues max_kpa_{};
};

}  // namespace fingerbench::sim
