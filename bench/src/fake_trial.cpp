#include "fingerbench/bench/fake_trial.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "fingerbench/bench/hashing.hpp"
#include "fingerbench/bench/sweep_plan.hpp"

namespace fingerbench::bench {
namespace {

double unit(std::uint64_t& state) {
  state = splitmix64(state);
  return static_cast<double>(state >> 11U) * 0x1.0p-53;
}

const std::string* find(const sim::TrialRequest& r, const std::string& key) {
  for (const auto& [k, v] : r.overrides) {
    if (k == key) return &v;
  }
  return nullptr;
}

double number(const sim::TrialRequest& r, const std::string& key, double fallback) {
  const auto* v = find(r, key);
  if (v == nullptr) return fallback;
  double x = fallback;
  std::from_chars(v->data(), v->data() + v->size(), x);
  return x;
}

}  // namespace

sim::TrialResult fake_trial(const sim::TrialRequest& request, const FakeTrialOptions& options) {
  std::uint64_t state = fnv1a64(trial_id(request));
  // Burn CPU in a chain the compiler cannot shorten; its result feeds the state.
  std::uint64_t burn = state;
  for (std::uint64_t i = 0; i < options.burn_iterations; ++i) burn = splitmix64(burn + i);
  state ^= burn & 1U;

  sim::TrialResult r;
  r.scenario = request.scenario;
  const auto* object = find(request, "object");
  const auto* policy = find(request, "policy");
  r.object = object != nullptr ? *object : "fake-object";
  r.policy = policy != nullptr ? *policy : "paper";
  r.seed = request.seed;
  r.params = nlohmann::json::object();
  for (const auto& [k, v] : request.overrides) r.params[k] = v;

  const double friction = number(request, "object.friction", 0.6);
  const double mass = number(request, "object.mass", 0.3);
  const double noise = number(request, "sensor.noise_std_kpa", 0.0);
  const bool open_loop = r.policy == "open-loop";
  const double p_success = std::clamp(1.4 * friction - 0.8 * mass - 0.05 * noise, 0.02, 0.98);
  const double u = unit(state);
  if (u < p_success) {
    r.outcome = sim::TrialOutcome::Completed;
  } else if (open_loop || u > 0.5 + 0.5 * p_success) {
    r.outcome = sim::TrialOutcome::Dropped;
  } else {
    r.outcome = unit(state) < 0.5 ? sim::TrialOutcome::WeakContactStop
                                  : sim::TrialOutcome::PressureChangeStop;
    r.stop_finger = 1 + static_cast<int>(unit(state) * 3.0);
  }
  auto& m = r.metrics;
  m.slip_mm = (open_loop ? 4.0 : 1.0) * -std::log(1.0 - unit(state)) / friction;
  m.goal_error_mm = 0.5 * m.slip_mm + unit(state);
  for (int f = 0; f < core::kFingerCount; ++f) {
    const auto i = static_cast<std::size_t>(f);
    m.readjustments[i] = open_loop ? 0 : static_cast<int>(unit(state) * 6.0);
    m.contact_breaks[i] = r.outcome == sim::TrialOutcome::Dropped ? 1 : 0;
    m.min_pressure_kpa[i] = 5.0 + 10.0 * unit(state);
    m.max_pressure_kpa[i] = m.min_pressure_kpa[i] + 20.0 * unit(state) + 30.0 * mass;
  }
  r.sim_time_s = 10.0 + 5.0 * unit(state);
  if (request.record_series && options.series) {
    for (int k = 0; k < 30; ++k) {
      sim::SeriesSample s;
      s.time_s = k / 30.0;
      s.counts = {1000 * k, 1000 * k, 1000 * k, 0};
      s.max_pressure_kpa = {unit(state) * 40.0, unit(state) * 40.0, unit(state) * 40.0};
      s.object_pose = {0.0, 0.0, 0.1 + 0.001 * k, 1.0, 0.0, 0.0, 0.0};
      s.phase = k < 10 ? "close" : "task";
      for (auto& tip : s.fingertip_m) tip.fill(std::numeric_limits<double>::quiet_NaN());
      r.series.push_back(s);
    }
    core::Event e;
    e.time_s = 0.5;
    e.finger = 2;
    e.action = core::Action::Readjust;
    e.reason = core::Reason::BelowReadjust;
    r.events.push_back(e);
  }
  return r;
}

sim::StopQuality fake_stop_quality(const sim::TrialRequest& request, const sim::TrialResult& result,
                                   const sim::StopQualityOptions& options) {
  sim::StopQuality q;
  q.note = sim::why_not_evaluable(result);
  if (!q.note.empty()) return q;
  const auto variant = sim::stop_free_variant(result.policy);
  std::uint64_t state = fnv1a64("counterfactual " + trial_id(request));
  q.evaluated = true;
  q.counterfactual_policy = *variant;
  const double u = unit(state);
  q.counterfactual_outcome = u < 0.4 ? sim::TrialOutcome::Dropped : sim::TrialOutcome::Completed;
  q.counterfactual_slip_mm = result.metrics.slip_mm + 3.0 * unit(state);
  q.counterfactual_contact_breaks = result.metrics.contact_breaks;
  if (unit(state) < 0.2) ++q.counterfactual_contact_breaks[0];
  q.justified = sim::counterfactual_justifies(q, result, options);
  return q;
}

}  // namespace fingerbench::bench
