#pragma once
// Baselines and our own extension, behind the same Policy interface as the paper's algorithm.
//  * squeeze: raises every finger's torque limit to a high constant at the first frame, then
//    executes the waypoints like open-loop. Holds by brute force; shows the cost in over-pressure.
//  * pi: a proportional-integral regulator per finger that continuously keeps the maximum pressure
//    at the middle of the [safety, readjust] band, while the waypoints run one per frame. No stops.
//  * rebaseline: the paper's algorithm, but a pressure change (centre of mass moved) does not end
//    the task: the hand holds still for a few frames until the pressures settle, the thresholds
//    are re-established from the new equilibrium (each finger's band scaled by new/old pressure),
//    and the task continues (what the paper's future work asks for). Optionally it anticipates
//    slip: when a finger's pressure centroid moves along its pads faster than a limit, it adds one
//    torque increment before the pressure drops.
#include <array>
#include <cstdint>

#include "fingerbench/core/paper_policy.hpp"
#include "fingerbench/core/policy.hpp"
#include "fingerbench/core/thresholds.hpp"

namespace fingerbench::core {

struct PolicyParams {
  double squeeze_torque_nm = 1.2;    // squeeze: torque limit held from the first frame
  double pi_kp_nm_per_kpa = 0.004;   // pi: proportional gain
  double pi_ki_nm_per_kpa_s = 0.01;  // pi: integral gain
  double pi_min_torque_nm = 0.05;    // pi: torque limit range the regulator may use
  double pi_max_torque_nm = 2.0;
  int rebaseline_settle_frames = 15;    // rebaseline: frames held still after a change (0.5 s)
  int rebaseline_max = 3;               // rebaseline: changes absorbed before stopping as the paper
  double centroid_shift_tactels = 0.0;  // rebaseline: > 0 enables slip anticipation (tactels/frame)
};

class SqueezePolicy final : public Policy {
 public:
  explicit SqueezePolicy(const PolicyParams& params) : params_(params) {}
  std::string_view name() const noexcept override { return "squeeze"; }
  void reset(const Observation&) override { squeezed_ = false; }
  Command tick(const Observation& obs, EventSink& events) override;

 private:
  PolicyParams params_;
  bool squeezed_ = false;
};

class PiPolicy final : public Policy {
 public:
  PiPolicy(const Thresholds& thresholds, const PolicyParams& params);
  std::string_view name() const noexcept override { return "pi"; }
  void reset(const Observation& initial) override;
  Command tick(const Observation& obs, EventSink& events) override;

 private:
  Thresholds thresholds_;
  PolicyParams params_;
  FingerValues previous_error_kpa_{};
  double previous_time_s_ = 0.0;
  bool started_ = false;
};

class RebaselinePolicy final : public Policy {
 public:
  RebaselinePolicy(const Thresholds& thresholds, const PolicyParams& params);
  std::string_view name() const noexcept override { return "rebaseline"; }
  void reset(const Observation& initial) override;
  Command tick(const Observation& obs, EventSink& events) override;

 private:
  // Pressure centroid of finger f along its pads, in tactel index units (-1 when no pressure).
  static double centroid(const Observation& obs, int finger);

  Thresholds original_;
  Thresholds current_;
  PolicyParams params_;
  PaperPolicy paper_;
  FingerValues before_change_kpa_{};  // pressures of the last frame before the change
  FingerValues last_kpa_{};
  FingerValues last_centroid_{};
  int settle_left_ = 0;
  int rebaselines_ = 0;
};

}  // namespace fingerbench::core
