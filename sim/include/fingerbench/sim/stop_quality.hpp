#pragma once
// Stop quality: was a stop (weak_contact_stop or pressure_change_stop) needed? A counterfactual
// continuation from the same world state with stops disabled tells whether the object would
// really have been dropped or slipped beyond a tolerance.
//
// Trials are bit-deterministic, so the continuation is the same TrialRequest re-run with the
// policy replaced by its stop-free variant (paper, paper-no-change, paper-no-safety ->
// paper-no-stops): every decision, and so the world state, is identical up to the stop frame,
// where the variant accepts the finger instead of stopping and the task goes on. evaluate_stop
// checks that: when the counterfactual's events differ from the original's before the stop event,
// the stop is not evaluated (note says why). Cost: one more trial per stop.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::sim {

struct StopQualityOptions {
  // The stop was justified when the counterfactual drops the object or slips more than this.
  double slip_tolerance_mm = 2.0;
  // Also call it justified when the counterfactual breaks a contact that the original kept.
  bool contact_break_justifies = false;
};

struct StopQuality {
  bool evaluated = false;  // false: not a stop, no stop-free variant, or the prefix diverged
  std::string note;        // why not evaluated; empty when evaluated
  bool justified = false;
  std::string counterfactual_policy;  // e.g. "paper-no-stops"
  TrialOutcome counterfactual_outcome = TrialOutcome::Timeout;
  double counterfactual_slip_mm = 0.0;
  std::array<int, core::kFingerCount> counterfactual_contact_breaks{};
  std::size_t stop_event = 0;  // index of the original's Stop event (== the common prefix length)
};

bool is_stop(TrialOutcome o);
// The policy that decides as `policy` does but never stops; empty when there is none with an
// identical prefix (open-loop, squeeze and pi never stop; rebaseline re-tunes its thresholds
// before it stops, which the paper variants do not).
std::optional<std::string> stop_free_variant(std::string_view policy);
// Number of leading events that are bit-identical in both streams.
std::size_t common_event_prefix(std::span<const core::Event> a, std::span<const core::Event> b);
bool same_event(const core::Event& a, const core::Event& b);

// Why `result` cannot be evaluated before any counterfactual runs (not a stop, or the policy has
// no stop-free variant); empty when it can.
std::string why_not_evaluable(const TrialResult& result);
// The verdict of a counterfactual whose outcome, slip and contact breaks are in `q`: dropped,
// slipped beyond the tolerance, or (when asked) broke a contact that `original` kept.
bool counterfactual_justifies(const StopQuality& q, const TrialResult& original,
                              const StopQualityOptions& options);

// `result` must be run_trial(request)'s result. Runs one counterfactual trial when the result is
// a stop of a policy with a stop-free variant; otherwise returns evaluated = false at no cost.
StopQuality evaluate_stop(const TrialRequest& request, const TrialResult& result,
                          const StopQualityOptions& options = {});

}  // namespace fingerbench::sim
