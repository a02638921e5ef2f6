#pragma once
// determinism, its comparisons and verdict: what counts as "identical" for two runs of one trial
// and for two results databases of one sweep (tests/validate/learning_determinism_test.cpp feeds
// these results that differ in one value).
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "fingerbench/sim/trial.hpp"
#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate::determinism {

// How two runs of one trial request differ, one line per difference (at most max_lines; the last
// line then says how many more there are), empty when identical: the summary (summary_json, the
// wall time aside) compared as JSON text, so every number to its last bit; every field of every
// SeriesSample and of every event compared bit for bit (NaN payloads included). Wall times
// (wall_time_s, physics_wall_s, tactile_wall_s, planner_wall_s) differ between identical runs
// and are not compared.
std::vector<std::string> compare_trials(const sim::TrialResult& a, const sim::TrialResult& b,
                                        std::size_t max_lines = 8);

// How two results databases (bench/results_store.hpp) differ in their trials: every row of
// trials, trial_params, trial_series and trial_events, in key order, every column bit for bit,
// except those that differ between identical runs (experiment_id, wall_time_s, physics_wall_s,
// counterfactual_wall_s). Same line format as compare_trials.
std::vector<std::string> compare_databases(const std::filesystem::path& a,
                                           const std::filesystem::path& b,
                                           std::size_t max_lines = 8);

// One comparison of the check: a trial run twice, or a sweep run with --jobs 1 and --jobs 2.
struct CaseResult {
  std::string name;                      // e.g. "paper-box twice", "sweep (8 trials) --jobs 1 vs 2"
  int trials = 0;                        // trials in each of the two runs compared
  std::vector<std::string> differences;  // compare_trials / compare_databases
  std::string error;                     // non-empty: the case could not run
  bool identical() const { return error.empty() && differences.empty(); }
};

// measured = the number of cases that are not identical (goal 0, tolerance 0); a case that could
// not run counts as not identical.
CheckResult evaluate(std::span<const CaseResult> cases);

}  // namespace fingerbench::validate::determinism
