#pragma once
// Runs a sweep: its trials on N worker threads, each trial independent (the trial function builds
// its own world), results committed by this thread, the store's only writer, as they arrive.
// Rows are keyed by the trial's index in the plan, so the database does not depend on N or on
// completion order.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/sweep_file.hpp"
#include "fingerbench/bench/sweep_plan.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

// Must be safe to call from several threads at once (sim::run_trial is).
using TrialFunction = std::function<sim::TrialResult(const sim::TrialRequest&)>;
// Evaluates a stop of `result` (run from `request`), as sim::evaluate_stop does; called on the
// worker thread that ran the trial, so it must be thread-safe too.
using StopEvaluator =
    std::function<sim::StopQuality(const sim::TrialRequest& request, const sim::TrialResult& result,
                                   const sim::StopQualityOptions& options)>;

// "dropped or slip > 2 mm" (", or a new contact break" when that justifies too).
std::string stop_rule(const sim::StopQualityOptions& options);

struct RunOptions {
  int jobs = 1;
  Shard shard;
  std::ostream* progress = nullptr;           // none when null
  bool live_progress = false;                 // '\r' updates (a terminal) vs one line per 10 %
  const std::atomic<bool>* cancel = nullptr;  // set (e.g. by SIGINT): stop taking new trials
  // A trial that throws: false = store it with outcome "error" and its message, and go on
  // (a configuration the planner cannot grasp is a result too); true = stop the sweep.
  bool stop_on_error = false;
  // Evaluates each trial that ends in a stop (empty = stop quality off); sim::evaluate_stop for
  // real trials. Its result is stored with the trial; a throwing evaluation is stored as not
  // evaluated, with the message.
  StopEvaluator stop_evaluator;
  sim::StopQualityOptions stop_options;
};

struct RunStats {
  std::size_t in_shard = 0;        // trials of the plan in this shard
  std::size_t already_stored = 0;  // skipped: their id was in the database
  std::size_t ran = 0;             // run and committed now (errors included)
  std::size_t errors = 0;          // of those, trials that threw (outcome "error")
  std::string first_error;         // "trial I (...): message" of the first of them
  bool interrupted = false;
  double wall_s = 0.0;
  double db_write_s = 0.0;          // time inside ResultsStore::write_trials
  double trial_wall_s = 0.0;        // sum of the trials' own wall times (TrialResult::wall_time_s)
  std::size_t stops_evaluated = 0;  // stops with a counterfactual verdict
  double counterfactual_wall_s = 0.0;  // sum of the stop evaluations' wall times
};

// Runs the plan's trials of `options.shard` that `store` does not hold yet. A trial that throws
// is stored as an error, or with `stop_on_error` stops the sweep: running trials finish and are
// committed, then the exception is rethrown with the trial's index and overrides.
RunStats run_trials(const SweepPlan& plan, const TrialFunction& trial, ResultsStore& store,
                    std::int64_t experiment_id, const RunOptions& options);

// Everything `fingerbench sweep` does after parsing its arguments.
struct SweepJob {
  std::filesystem::path sweep_file;
  std::vector<std::string> sets;  // extra base overrides ("KEY=VALUE")
  std::filesystem::path out;
  // Continue `out` if it exists (it must hold the same plan): skip the trials it holds, except
  // errors, which run again.
  bool resume = false;
  // false (`--no-stop-quality`) turns stop quality off whatever the sweep file says; otherwise
  // the file's `stop_quality` decides (and its options replace run.stop_options).
  bool stop_quality = true;
  // The trials are fake_trial()'s (`--fake-trials`): recorded in the database's identity and
  // experiments row; resuming a database of the other kind is refused.
  bool fake_trials = false;
  RunOptions run;
};

struct SweepJobResult {
  RunStats stats;
  std::string status;  // "completed" or "interrupted"
  std::size_t plan_trials = 0;
  // On --resume: how the stored trials' code and machine differ from this run's
  // (ResultsStore::provenance_differences); empty otherwise.
  std::vector<std::string> provenance_differences;
};

// Loads and validates the sweep (nothing is written if that fails), creates or resumes the
// database as its only writer (ResultsStore: another writer is refused), records an experiments row
// with provenance, runs the trials, closes the row. Stops are evaluated with job.run.stop_evaluator
// when the job and the sweep file both want it.
SweepJobResult execute_sweep(const SweepJob& job, const TrialFunction& trial,
                             const RequestValidator& validate);

}  // namespace fingerbench::bench
