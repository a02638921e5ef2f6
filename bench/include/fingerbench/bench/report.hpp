#pragma once
// `fingerbench report DB --out DIR`: report.md and report.html from a results database — first
// the figures: the success, stop and drop rates against the swept planner error and path length
// (report_axes.hpp; its table also as outcome_axes.json), the same rates per policy over each
// swept axis (heatmaps) and the other plots; then the tables: the rates of the first figure,
// success, stop and drop rates with 95 % Wilson intervals per policy and per policy x object x
// friction, median slip, goal error and peak pressure, mean readjustments, stop quality (justified
// and unjustified stops per policy and per policy x object), provenance — the PNG plots of
// results/report/plots.py (run with /usr/bin/python3 + matplotlib; it reads only the database)
// and the Figure-6 plots of a few chosen trials (report_figures.hpp).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "fingerbench/bench/report_axes.hpp"
#include "fingerbench/bench/report_document.hpp"
#include "fingerbench/bench/report_figures.hpp"
#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/stats.hpp"

namespace fingerbench::bench {

struct GroupSummary {
  std::string policy;
  std::string object;  // "" in the per-policy table
  // The object's friction coefficient as swept or in force ("" per policy); for a random axis
  // (more than 12 distinct values) a bin "lo–hi" of 10 equal-width bins.
  std::string friction;
  int trials = 0;      // with an outcome; the rates and medians are over these
  int errors = 0;      // trials that threw (outcome "error"): not in `trials`
  Proportion success;  // outcome "completed"
  Proportion stop;     // "weak_contact_stop" or "pressure_change_stop"
  Proportion drop;     // "dropped"
  int timeouts = 0;
  int faults = 0;  // outcome "fault": the hand reported a fault, the task ended safely
  double median_slip_mm = 0.0;
  double median_goal_error_mm = 0.0;
  double median_peak_pressure_kpa = 0.0;  // max over fingers of each trial's max pressure
  double mean_readjustments = 0.0;        // per trial, all fingers
};

// Stop quality (sim/stop_quality.hpp): of the trials that stopped, how many stops the
// counterfactual continuation with stops disabled justified (it dropped the object or slipped
// beyond the tolerance) and how many it did not.
struct StopQualitySummary {
  std::string policy;
  std::string object;     // "" in the per-policy table
  int stops = 0;          // trials that ended in a stop
  int evaluated = 0;      // of those, with a counterfactual verdict
  int not_evaluated = 0;  // evaluation tried, no verdict (no stop-free variant, diverged, error)
  int not_asked = 0;      // stored without an evaluation (stop quality off)
  Proportion justified;   // over `evaluated`
  int unjustified = 0;    // evaluated - justified
  int counterfactual_dropped = 0;
  double median_counterfactual_slip_mm = 0.0;  // NaN when none evaluated
};

struct ExperimentSummary {
  std::int64_t id = 0;
  std::string shard;  // "K/N"
  int jobs = 1;
  std::string git_revision, host, cpu_model, compiler, bullet_version, fingerbench_version;
  std::string started_at, finished_at, status;
};

struct ReportData {
  std::string database;
  PlanIdentity identity;
  std::int64_t stored_trials = 0;
  std::vector<ExperimentSummary> experiments;
  std::vector<GroupSummary> by_policy;
  std::vector<GroupSummary> by_policy_object_friction;
  std::vector<StopQualitySummary> stops_by_policy;         // every policy
  std::vector<StopQualitySummary> stops_by_policy_object;  // groups with a stop
  std::vector<std::string> stop_rules;                     // distinct justification rules
  // Why stops were not evaluated: distinct notes with their counts, most frequent first.
  std::vector<std::pair<std::string, int>> stop_notes;
  OutcomeAxes outcome_axes;  // the first figure's rates
};

struct Plot {
  std::string file;  // relative to the report directory
  std::string title;
  std::string caption;
};

ReportData compute_report(const std::filesystem::path& db);
// The report's content in reading order: the summary and definitions, every figure (the rates
// against planner error and path length, the policy x axis heatmaps, the other plots), then the
// tables, the chosen trials' Figure-6 plots and the provenance.
ReportDocument report_document(const ReportData& data, const std::vector<Plot>& plots,
                               const std::vector<Figure>& figures = {});
std::string report_markdown(const ReportData& data, const std::vector<Plot>& plots,
                            const std::vector<Figure>& figures = {});
std::string report_html(const ReportData& data, const std::vector<Plot>& plots,
                        const std::vector<Figure>& figures = {});

struct ReportOptions {
  bool plots = true;  // false: tables only (no plots.py, no figures)
  std::filesystem::path python = "/usr/bin/python3";
  std::filesystem::path script;  // default: results/report/plots.py of the source (or data) tree
  std::string plot_warning;      // out: why plots are missing, if they are
  FigureOptions figures;         // the Figure-6 plots of chosen trials (figures.python is ignored:
                                 // `python` runs both scripts)
  std::string figure_warning;    // out: figures left out, and why
};

// Writes DIR/report.md, DIR/report.html, DIR/outcome_axes.json, DIR/plots/*.png and
// DIR/figures/trial-N/ (each file atomically). A failing plot script or figure is not fatal: the
// report says so and `options.plot_warning` / `options.figure_warning` hold the reason.
ReportData write_report(const std::filesystem::path& db, const std::filesystem::path& out_dir,
                        ReportOptions& options);

// results/report/plots.py under $FINGERBENCH_DATA_DIR if set, else under the source tree.
std::filesystem::path default_plot_script();

}  // namespace fingerbench::bench
