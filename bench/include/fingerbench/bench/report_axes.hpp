#pragma once
// The report's first figure and the table behind it: success, stop and drop rates (95 % Wilson
// intervals) per policy against the sweep's planner error and against its path length, each
// pooled over every other axis and the seeds, plus the rates at zero error on the shortest path.
// The axes are found from the sweep's swept keys, not from one sweep's levels: the planner error
// is the first swept key of kPlannerErrorKeys, the path length the norm of a swept
// `path.translate_m` (in mm; `path.steps` only sets how slowly a path is executed, so it is no
// length). A key with a single level is no axis. With neither axis the figure is skipped and
// OutcomeAxes::skip_reason says why.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/stats.hpp"

namespace fingerbench::bench {

inline constexpr std::array<std::string_view, 3> kPlannerErrorKeys{
    "planner.bias_counts", "planner.noise_counts", "planner.size_error"};
inline constexpr std::string_view kPathLengthKey = "path.translate_m";
// The figure's file as results/report/plots.py writes it (under the report's plots/).
inline constexpr std::string_view kOutcomeAxesPlot = "outcome_rates_by_axis.png";

struct AxisRate {
  std::string policy;
  std::string level;   // the value as swept: "-20", "[0, -0.01, 0]"
  double value = 0.0;  // in the axis' unit (OutcomeAxis::unit)
  int trials = 0;      // with an outcome; the rates are over these
  int errors = 0;      // trials that threw: not in `trials`
  Proportion success;  // "completed"
  Proportion stop;     // "weak_contact_stop" or "pressure_change_stop"
  Proportion drop;     // "dropped"
};

struct OutcomeAxis {
  std::string role;  // "planner error" or "path length"
  std::string key;   // the swept key
  std::string unit;  // of AxisRate::value
  // Levels in the order error or length grows: by distance from zero, then by value.
  std::vector<double> levels;
  std::vector<AxisRate> rates;  // per policy (plan order), per level in `levels` order
};

struct OutcomeAxes {
  std::vector<OutcomeAxis> axes;   // the planner error first, then the path length; those found
  std::vector<std::string> notes;  // an axis not found or left out, and why
  std::string skip_reason;         // non-empty: neither axis found, no figure
  // Per policy at zero planner error on the shortest path; empty unless both axes are swept and
  // zero is an error level. AxisRate::level says which cell.
  std::vector<AxisRate> baseline;
};

// From the trials of `db`; `swept_keys` in axis order (PlanIdentity::swept_keys). An axis with a
// level that is not a number ([x, y, z] for the path) is left out, with a note naming the trial,
// key and value.
OutcomeAxes outcome_rates_by_axis(const Database& db, const std::vector<std::string>& swept_keys);

nlohmann::json to_json(const OutcomeAxes& axes);

// "planner error against planner.bias_counts (counts per planned step)"
std::string axis_title(const OutcomeAxis& axis);

}  // namespace fingerbench::bench
