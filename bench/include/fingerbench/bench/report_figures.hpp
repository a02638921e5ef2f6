#pragma once
// The report's Figure-6 plots (results/plots/figure6.py: motor counts above, per-finger maximum
// pressure with the thresholds and the policy's decisions below) of a few chosen trials of a
// results database. A trial's series comes from the database when the sweep recorded it, else the
// trial is re-run deterministically from its stored scenario, overrides (in their order) and seed:
// the re-run must reproduce the stored outcome, and the caption says when it does not (another
// build of the simulator, or a database of fake trials). Re-runs cost one trial each, so their
// number is bounded (FigureOptions::max_trials) and they can be skipped.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

// An outcome as the database stores it (sim::to_string) that is a policy's stop.
bool is_stop_outcome(std::string_view outcome);

struct FigureChoice {
  std::int64_t trial_index = 0;
  std::string why;  // "first stop of policy paper", "chosen (--figure-trial)"
};

// In plan order: the first stop of each policy, then the first completed trial of each policy,
// then the first drop of each policy; at most `max` trials.
std::vector<FigureChoice> choose_figure_trials(const Database& db, std::size_t max);

// The request that produced stored trial `trial_index`: its scenario, seed and overrides in their
// order (trial_params.position; by key depth then name for version-1 rows), checked against the
// stored trial id. Throws std::runtime_error when the trial is missing or the id does not match.
sim::TrialRequest stored_request(const Database& db, std::int64_t trial_index);

// The stored trial with its series and events, when the sweep recorded a series for it (metrics,
// params and outcome as stored; target counts, link forces and torque limits are not stored and
// read 0, the inner mass position NaN).
std::optional<sim::TrialResult> stored_trial(const Database& db, std::int64_t trial_index);

struct FigureOptions {
  bool enabled = true;
  std::vector<std::int64_t> trials;  // explicit trial indices; empty = choose_figure_trials
  std::size_t max_trials = 4;        // bound on the automatic choice
  std::filesystem::path python = "/usr/bin/python3";
  std::filesystem::path script;  // default: default_figure6_script()
  // Runs a trial for a figure; sim::run_trial when empty. Re-runs of several figures run in
  // parallel (one thread each), so it must be thread-safe.
  std::function<sim::TrialResult(const sim::TrialRequest&)> rerun;
};

struct Figure {
  std::int64_t trial_index = 0;
  std::string file;           // relative to the report directory: figures/trial-N/figure.png
  std::string title;          // "Trial 12: paper, tin, weak_contact_stop"
  std::string caption;        // why chosen, parameters, where the series came from
  std::string replay;         // relative to the report: figures/trial-N/replay.html, or empty
  bool rerun_matches = true;  // false: the re-run ended differently from the stored outcome
};

// Writes DIR/figures/trial-N/{series.csv,summary.json,figure.png} for each chosen trial and
// returns the figures drawn. Problems (a trial that cannot be rebuilt or re-run, a failing
// script) are not fatal: they are appended to `warning` and that figure is left out.
std::vector<Figure> write_figures(const std::filesystem::path& db,
                                  const std::filesystem::path& out_dir,
                                  const FigureOptions& options, std::string& warning);

}  // namespace fingerbench::bench
