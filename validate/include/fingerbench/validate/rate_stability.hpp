#pragma once
// rate-stability, its measurement-free parts: which sweep trials it draws, and the verdict from
// each case's outcomes at the physics rates (tests/validate/rate_dose_test.cpp feeds these
// synthetic cases).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fingerbench/bench/sweep_plan.hpp"
#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate::rate_stability {

// The physics rates compared (physics.rate_hz): the default and two finer ones.
inline constexpr double kRatesHz[] = {240.0, 480.0, 1000.0};
// The goal: the same outcome at every rate in at least this fraction of the cases.
inline constexpr double kGoalAgreement = 0.95;

// A deterministic draw of `per_policy` trials of each policy from a sweep plan: each policy's
// trials ordered by their trial id (a hash of the trial's settings, so a pseudo-random order
// that does not depend on the platform or the plan's order), the first `per_policy` taken.
// Policies in the order given; a policy with fewer trials gives all it has.
std::vector<bench::PlannedTrial> draw_trials(const bench::SweepPlan& plan,
                                             std::span<const std::string> policies,
                                             std::size_t per_policy);

// One trial run at each rate of kRatesHz.
struct RateCase {
  std::string group;  // "sweep open-loop", "sweep paper" or the paper scenario's name
  std::string label;  // e.g. "tin mu 0.3 m 0.15 seed 123"
  std::vector<std::string> outcomes;  // sim::to_string(TrialOutcome), one per rate
  std::vector<int> stop_fingers;      // 0 = none, one per rate
  std::vector<double> slip_mm;        // one per rate (details only)
  // The same TrialOutcome and the same stop finger at every rate.
  bool agrees() const;
};

// measured = the fraction of cases that agree, goal kGoalAgreement (at least). One failure line
// per disagreeing case and one for the headline when it is below the goal; a figure of the
// agreement per group (bars, in order of first appearance).
CheckResult evaluate(std::span<const RateCase> cases);

}  // namespace fingerbench::validate::rate_stability
