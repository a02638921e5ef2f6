#pragma once
// One check of the fidelity suite: a named unit that measures the simulator and compares the
// measurement with a goal that comes from physics or the paper (never from the simulator's own
// output). A check that fails reports its number; its tolerance is part of its definition.
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace fingerbench::validate {

using Overrides = std::vector<std::pair<std::string, std::string>>;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// How much a check runs. Full: the suite as the issue defines it. Quick (`--quick`, CI): fewer
// objects, levels and perturbations, where every check can still fail. Tiny: the smallest case
// set that still exercises the check end to end, for the unit tests that feed it broken
// configurations.
enum class Scope { Full, Quick, Tiny };

struct CheckContext {
  Scope scope = Scope::Full;
  int jobs = 1;  // worker threads for the check's trials
  // Applied after the check's own overrides to every trial it runs, but never to what the check
  // computes its goal from: how a test feeds a check a deliberately broken configuration (a
  // simulated object heavier than the catalogue says, a coarse physics rate, ...).
  Overrides extra;
  // The fingerbench executable, for checks that run a child process (the SSE2 libm variant).
  std::filesystem::path self_exe;
  std::filesystem::path scratch_dir;                 // for child processes' trial folders
  std::function<void(const std::string&)> progress;  // one line per step; may be empty
  bool full() const { return scope == Scope::Full; }
  bool tiny() const { return scope == Scope::Tiny; }
  void say(const std::string& line) const {
    if (progress) progress(line);
  }
};

// A figure as data; results/report/validation_plots.py draws it.
struct FigureSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  // optional error bars (absolute bounds of y), same length as y
};
struct FigureSpec {
  std::string kind = "lines";  // "lines", "points" or "bars" (x = category index)
  std::string title, xlabel, ylabel;
  std::vector<std::string> categories;  // x tick labels for "bars" (and category x axes)
  std::vector<FigureSeries> series;
  std::optional<std::pair<double, double>> goal_band;  // shaded: where y passes
  bool log_y = false;
};

struct CheckResult {
  std::string name;
  bool passed = false;
  double measured = kNaN;  // the headline number (worst case), in the goal's units
  double goal = kNaN;
  double tolerance = kNaN;
  std::string measured_text;  // the headline as a human reads it, e.g. "1.34 (soda-can mu 0.3)"
  std::string goal_text;      // e.g. "1.00 +- 0.10 (measured N / Coulomb N)"
  std::vector<std::string> failures;                  // one line per failing case
  nlohmann::json details = nlohmann::json::object();  // per-case measurements
  // Optional: the per-case numbers as a table for the report (validation.md / .html).
  std::vector<std::string> table_header;
  std::vector<std::vector<std::string>> table_rows;
  FigureSpec figure;
  double wall_s = 0.0;
  std::string error;  // set when the check could not run (an exception): it fails
};

struct CheckInfo {
  std::string_view name;
  std::string_view summary;
  CheckResult (*run)(const CheckContext&);
};

// Every check, in the order of the issue that defines the suite.
std::span<const CheckInfo> all_checks();
const CheckInfo* find_check(std::string_view name);  // nullptr when unknown

// Runs one check, timing it and turning an exception into a failing result with its message.
CheckResult run_check(const CheckInfo& check, const CheckContext& context);

nlohmann::json to_json(const CheckResult& r);
nlohmann::json to_json(const FigureSpec& f);

}  // namespace fingerbench::validate
