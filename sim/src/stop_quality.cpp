#include "fingerbench/sim/stop_quality.hpp"

#include <algorithm>

namespace fingerbench::sim {
namespace {

// Index of the (last) Stop event: the frame where the original and the counterfactual part.
std::optional<std::size_t> stop_event_index(std::span<const core::Event> events) {
  for (std::size_t i = events.size(); i-- > 0;)
    if (events[i].action == core::Action::Stop) return i;
  return std::nullopt;
}

}  // namespace

bool is_stop(TrialOutcome o) {
  return o == TrialOutcome::WeakContactStop || o == TrialOutcome::PressureChangeStop;
}

std::optional<std::string> stop_free_variant(std::string_view policy) {
  if (policy == "paper" || policy == "paper-no-change" || policy == "paper-no-safety" ||
      policy == "paper-no-stops")
    return std::string("paper-no-stops");
  return std::nullopt;
}

bool same_event(const core::Event& a, const core::Event& b) {
  // Exact comparisons on purpose: the continuation must be bit-identical up to the stop.
  return a.time_s == b.time_s && a.seq == b.seq && a.waypoint == b.waypoint &&
         a.finger == b.finger && a.action == b.action && a.reason == b.reason &&
         a.pressures_kpa == b.pressures_kpa && a.value == b.value;
}

std::size_t common_event_prefix(std::span<const core::Event> a, std::span<const core::Event> b) {
  const std::size_t n = std::min(a.size(), b.size());
  std::size_t i = 0;
  while (i < n && same_event(a[i], b[i])) ++i;
  return i;
}

std::string why_not_evaluable(const TrialResult& result) {
  if (!is_stop(result.outcome))
    return std::string("not a stop (") + to_string(result.outcome) + ")";
  if (!stop_free_variant(result.policy))
    return "policy '" + result.policy + "' has no stop-free variant with an identical prefix";
  return {};
}

bool counterfactual_justifies(const StopQuality& q, const TrialResult& original,
                              const StopQualityOptions& options) {
  if (q.counterfactual_outcome == TrialOutcome::Dropped ||
      q.counterfactual_slip_mm > options.slip_tolerance_mm)
    return true;
  if (!options.contact_break_justifies) return false;
  for (std::size_t f = 0; f < core::kFingerCount; ++f)
    if (q.counterfactual_contact_breaks[f] > original.metrics.contact_breaks[f]) return true;
  return false;
}

StopQuality evaluate_stop(const TrialRequest& request, const TrialResult& result,
                          const StopQualityOptions& options) {
  StopQuality q;
  q.note = why_not_evaluable(result);
  if (!q.note.empty()) return q;
  const std::optional<std::string> variant = stop_free_variant(result.policy);
  const std::optional<std::size_t> stop = stop_event_index(result.events);
  if (!stop) {
    q.note = "the trial stopped but recorded no Stop event";
    return q;
  }
  q.stop_event = *stop;
  q.counterfactual_policy = *variant;

  TrialRequest counterfactual = request;
  counterfactual.overrides.emplace_back("policy", *variant);  // applied last, so it wins
  counterfactual.record_series = false;
  counterfactual.task_driver = nullptr;  // the simulated task loop, not a paced one
  const TrialResult c = run_trial(counterfactual);

  const std::size_t common = common_event_prefix(result.events, c.events);
  if (common < *stop) {
    q.note = "the counterfactual diverged at event " + std::to_string(common) +
             ", before the stop at event " + std::to_string(*stop);
    return q;
  }
  q.evaluated = true;
  q.counterfactual_outcome = c.outcome;
  q.counterfactual_slip_mm = c.metrics.slip_mm;
  q.counterfactual_contact_breaks = c.metrics.contact_breaks;
  q.justified = counterfactual_justifies(q, result, options);
  return q;
}

}  // namespace fingerbench::sim
