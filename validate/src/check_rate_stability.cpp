// rate-stability: a simulation converged in its time step ends a trial the same way at any
// finer step. The same trial at 240, 480 and 1000 Hz (physics.rate_hz; every other setting, the
// seed and the 30 Hz tactile loop unchanged) must end with the same TrialOutcome and the same
// stop finger in at least 95 % of the cases (the goal). Cases: a deterministic draw of
// the default sweep's paper and open-loop trials (sweeps/default.yaml, parsed and expanded by
// bench's sweep loader, so the draw follows the sweep file), plus the paper's three scenarios.
#include <algorithm>
#include <filesystem>
#include <map>

#include "checks.hpp"
#include "fingerbench/bench/stats.hpp"
#include "fingerbench/bench/sweep_file.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/validate/rate_stability.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace rate_stability {
namespace {

const std::string* override_value(const sim::TrialRequest& r, const std::string& key) {
  const std::string* value = nullptr;
  for (const auto& [k, v] : r.overrides)
    if (k == key) value = &v;  // the last assignment wins, as in the scenario loader
  return value;
}

std::string value_or(const sim::TrialRequest& r, const std::string& key,
                     const std::string& fallback) {
  const std::string* v = override_value(r, key);
  return v ? *v : fallback;
}

std::string rate_text(double hz) { return fmt(hz, 0) + " Hz"; }

std::string outcome_text(const RateCase& c, std::size_t i) {
  std::string s = c.outcomes[i];
  if (c.stop_fingers[i] != 0) s += " F" + std::to_string(c.stop_fingers[i]);
  return s;
}

}  // namespace

std::vector<bench::PlannedTrial> draw_trials(const bench::SweepPlan& plan,
                                             std::span<const std::string> policies,
                                             std::size_t per_policy) {
  std::vector<bench::PlannedTrial> drawn;
  for (const std::string& policy : policies) {
    std::vector<bench::PlannedTrial> of_policy;
    for (const bench::PlannedTrial& t : plan.trials)
      if (value_or(t.request, "policy", "") == policy) of_policy.push_back(t);
    std::sort(
        of_policy.begin(), of_policy.end(),
        [](const bench::PlannedTrial& a, const bench::PlannedTrial& b) { return a.id < b.id; });
    of_policy.resize(std::min(per_policy, of_policy.size()));
    drawn.insert(drawn.end(), of_policy.begin(), of_policy.end());
  }
  return drawn;
}

bool RateCase::agrees() const {
  for (std::size_t i = 1; i < outcomes.size(); ++i)
    if (outcomes[i] != outcomes[0] || stop_fingers[i] != stop_fingers[0]) return false;
  return true;
}

CheckResult evaluate(std::span<const RateCase> cases) {
  CheckResult r;
  r.goal = kGoalAgreement;
  r.tolerance = 0.0;
  r.goal_text = ">= " + fmt(kGoalAgreement, 2) +
                " of the trials end alike (outcome, stop finger) "
                "at 240, 480 and 1000 Hz";
  std::vector<std::string> groups;
  std::map<std::string, std::pair<int, int>> per_group;  // agreeing, total
  int agreeing = 0;
  nlohmann::json rows = nlohmann::json::array();
  for (const RateCase& c : cases) {
    if (std::find(groups.begin(), groups.end(), c.group) == groups.end()) groups.push_back(c.group);
    auto& [good, total] = per_group[c.group];
    ++total;
    const bool same = c.agrees();
    if (same) {
      ++good;
      ++agreeing;
    } else {
      std::string line = c.group + " " + c.label + ":";
      for (std::size_t i = 0; i < c.outcomes.size(); ++i)
        line += std::string(i == 0 ? " " : ", ") +
                (i < std::size(kRatesHz) ? rate_text(kRatesHz[i]) : "?") + " " + outcome_text(c, i);
      r.failures.push_back(line);
    }
    nlohmann::json per_rate = nlohmann::json::array();
    for (std::size_t i = 0; i < c.outcomes.size(); ++i)
      per_rate.push_back({{"rate_hz", i < std::size(kRatesHz) ? kRatesHz[i] : kNaN},
                          {"outcome", c.outcomes[i]},
                          {"stop_finger", c.stop_fingers[i]},
                          {"slip_mm", i < c.slip_mm.size() ? c.slip_mm[i] : kNaN}});
    rows.push_back({{"group", c.group}, {"label", c.label}, {"agrees", same}, {"rates", per_rate}});
  }
  const int n = static_cast<int>(cases.size());
  r.measured = n > 0 ? static_cast<double>(agreeing) / n : kNaN;
  r.passed = n > 0 && r.measured >= kGoalAgreement;
  r.measured_text =
      fmt(r.measured, 3) + " (" + std::to_string(agreeing) + " of " + std::to_string(n) + " agree)";
  if (!r.passed)
    r.failures.insert(r.failures.begin(),
                      "agreement " + fmt(r.measured, 3) + " (" + std::to_string(agreeing) + " of " +
                          std::to_string(n) + ") is below " + fmt(kGoalAgreement, 2));

  r.figure.kind = "bars";
  r.figure.title = "Same outcome at 240, 480 and 1000 Hz";
  r.figure.xlabel = "group (default-sweep trials by policy, paper scenarios)";
  r.figure.ylabel = "fraction of trials that agree";
  r.figure.categories = groups;
  r.figure.goal_band = {{kGoalAgreement, 1.0}};
  FigureSeries bars{"agreement (Wilson 95 %)", {}, {}, {}, {}};
  nlohmann::json group_rows = nlohmann::json::array();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto [good, total] = per_group[groups[g]];
    bars.x.push_back(static_cast<double>(g));
    const bench::Proportion p = bench::wilson_interval(good, total);
    bars.y.push_back(p.estimate);
    bars.lo.push_back(p.low);
    bars.hi.push_back(p.high);
    group_rows.push_back({{"group", groups[g]}, {"agree", good}, {"trials", total}});
  }
  r.figure.series.push_back(bars);
  r.details = {{"rates_hz", kRatesHz},
               {"same_outcome", "same TrialOutcome and same stop finger at every rate"},
               {"groups", group_rows},
               {"cases", rows}};
  return r;
}

}  // namespace rate_stability

CheckResult check_rate_stability(const CheckContext& ctx) {
  using rate_stability::RateCase;
  // Full: 30 trials of each policy from the sweep and the three paper scenarios (63 cases);
  // Quick: 6 of each and the paper scenarios; Tiny: the two cheapest cases, open-loop sweep
  // trials (the paper policy's trials and scenarios run several times longer).
  std::vector<std::string> policies = {"open-loop", "paper"};
  std::size_t per_policy = 30;
  std::vector<std::string> paper_scenarios = {"paper-cylinder", "paper-sphere", "paper-box"};
  if (ctx.scope == Scope::Quick) per_policy = 6;
  if (ctx.tiny()) {
    policies = {"open-loop"};
    per_policy = 2;
    paper_scenarios.clear();
  }
  const std::filesystem::path sweep_path =
      sim::scenario_directory().parent_path() / "sweeps" / "default.yaml";
  const bench::LoadedSweep sweep =
      bench::load_sweep(sweep_path, {}, [](const sim::TrialRequest&) {});
  const std::vector<bench::PlannedTrial> drawn =
      rate_stability::draw_trials(sweep.plan, policies, per_policy);

  struct Case {
    std::string group, label;
    sim::TrialRequest request;  // without the rate and the context's extra overrides
  };
  std::vector<Case> cases;
  for (const bench::PlannedTrial& t : drawn) {
    const sim::TrialRequest& q = t.request;
    const std::string label = rate_stability::value_or(q, "object", "?") + " mu " +
                              rate_stability::value_or(q, "object.friction", "?") + " m " +
                              rate_stability::value_or(q, "object.mass", "?") + " seed " +
                              std::to_string(q.seed);
    cases.push_back({"sweep " + rate_stability::value_or(q, "policy", "?"), label, q});
  }
  for (const std::string& s : paper_scenarios) {
    sim::TrialRequest q;
    q.scenario = s;
    cases.push_back({s, "seed 0", q});
  }

  // Every (case, rate) is its own job, so the slow 1000 Hz runs spread over the workers.
  constexpr std::size_t kRates = std::size(rate_stability::kRatesHz);
  struct RateRun {
    std::string outcome;
    int stop_finger = 0;
    double slip_mm = 0.0;
  };
  const auto runs = parallel_map<RateRun>(ctx.jobs, cases.size() * kRates, [&](std::size_t i) {
    const Case& c = cases[i / kRates];
    const double hz = rate_stability::kRatesHz[i % kRates];
    Overrides own = c.request.overrides;
    own.emplace_back("physics.rate_hz", fmt(hz, 0));
    const sim::TrialResult result =
        sim::run_trial(make_request(c.request.scenario, own, ctx, c.request.seed));
    ctx.say(c.group + " " + c.label + " at " + fmt(hz, 0) +
            " Hz: " + sim::to_string(result.outcome) +
            (result.stop_finger ? " F" + std::to_string(result.stop_finger) : ""));
    return RateRun{sim::to_string(result.outcome), result.stop_finger, result.metrics.slip_mm};
  });
  std::vector<RateCase> measured;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    RateCase rc{cases[k].group, cases[k].label, {}, {}, {}};
    for (std::size_t j = 0; j < kRates; ++j) {
      const RateRun& run = runs[k * kRates + j];
      rc.outcomes.push_back(run.outcome);
      rc.stop_fingers.push_back(run.stop_finger);
      rc.slip_mm.push_back(run.slip_mm);
    }
    measured.push_back(rc);
  }
  CheckResult r = rate_stability::evaluate(measured);
  r.details["sweep"] = sweep_path.string();
  r.details["draw"] =
      "per policy, the sweep trials with the smallest trial ids (hashes of "
      "their settings): " +
      std::to_string(per_policy) + " of each";
  r.details["paper_scenarios"] = paper_scenarios;
  return r;
}

}  // namespace fingerbench::validate
