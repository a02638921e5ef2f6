#pragma once
// The finger readjustment algorithm of the paper (section 4) as a non-blocking state machine
// stepped once per tactile frame, and the open-loop baseline.
//
// Per tick, after the planner's step, the contacting fingers are checked in order F1, F2, F3:
//  * "contacting" means the finger's maximum pressure is at or above Thresholds::contact_floor_kpa;
//    a finger below it is skipped (event Skip/NotInContact) and its previous pressure is reset;
//  * if |p - previous| > change_kpa the task stops (PressureChange). "previous" is the pressure
//    this finger had at its last check (the last frame on which the algorithm looked at it: a
//    planner-step check or a readjustment frame); at reset it is the initial grasp's pressure;
//  * p >= readjust_kpa: accepted, go on to the next finger in the same frame;
//  * p < readjust_kpa: one torque increment this frame; the same finger is checked again on the
//    next frame, until p >= readjust_kpa or max_readjustments increments were spent (per planner
//    step); then p < safety_kpa stops the task (WeakContact), otherwise go on to the next finger.
//  * after the last finger the next waypoint is commanded in that same frame; after the last
//    waypoint has been checked the task is Completed.
#include <array>
#include <cstdint>

#include "fingerbench/core/policy.hpp"
#include "fingerbench/core/thresholds.hpp"

namespace fingerbench::core {

struct PaperOptions {
  bool change_stop = true;  // ablation: false = never stop on a pressure change
  bool safety_stop = true;  // ablation: false = never stop on weak contact
};

class PaperPolicy final : public Policy {
 public:
  explicit PaperPolicy(const Thresholds& thresholds, const PaperOptions& options = {});
  std::string_view name() const noexcept override;
  void reset(const Observation& initial) override;
  Command tick(const Observation& obs, EventSink& events) override;

  const Thresholds& thresholds() const { return thresholds_; }
  // New thresholds for the rest of the task (already validated by the caller); the next tick
  // starts a fresh check of every finger from the current frame. Does not allocate.
  void retune(const Thresholds& thresholds, const Observation& now);

 private:
  enum class Phase : std::uint8_t { Start, Checking, Done };

  Thresholds thresholds_;
  PaperOptions options_;
  Phase phase_ = Phase::Start;
  int finger_ = 0;                              // finger under check, 0-based
  std::array<int, kFingerCount> increments_{};  // spent in the current planner step
  FingerValues previous_kpa_{};
  std::array<bool, kFingerCount> has_previous_{};
};

// Executes the waypoints one per frame; never readjusts, never stops.
class OpenLoopPolicy final : public Policy {
 public:
  std::string_view name() const noexcept override { return "open-loop"; }
  void reset(const Observation&) override {}
  Command tick(const Observation& obs, EventSink& events) override;
};

}  // namespace fingerbench::core
