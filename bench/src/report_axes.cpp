#include "fingerbench/bench/report_axes.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "fingerbench/bench/report_figures.hpp"

namespace fingerbench::bench {
namespace {

struct Counts {
  int trials = 0, errors = 0, success = 0, stop = 0, drop = 0;
  void add(const std::string& outcome) {
    if (outcome == "error") {
      ++errors;
      return;
    }
    ++trials;
    success += outcome == "completed" ? 1 : 0;
    stop += is_stop_outcome(outcome) ? 1 : 0;
    drop += outcome == "dropped" ? 1 : 0;
  }
  AxisRate rate(const std::string& policy, const std::string& level, double value) const {
    return {policy,
            level,
            value,
            trials,
            errors,
            wilson_interval(success, trials),
            wilson_interval(stop, trials),
            wilson_interval(drop, trials)};
  }
};

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

std::optional<double> number(std::string_view text) {
  text = trimmed(text);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(x))
    return std::nullopt;
  return x;
}

// "[x, y, z]" in metres -> its length in mm, rounded to 1 nm so that one length written in
// different directions is one level.
std::optional<double> path_length_mm(std::string_view text) {
  text = trimmed(text);
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') return std::nullopt;
  text = text.substr(1, text.size() - 2);
  double squares = 0.0;
  int components = 0;
  for (std::size_t start = 0; start <= text.size(); ++components) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const auto x = number(text.substr(start, comma - start));
    if (!x) return std::nullopt;
    squares += *x * *x;
    start = comma + 1;
  }
  if (components != 3) return std::nullopt;
  return std::round(std::sqrt(squares) * 1e9) / 1e6;
}

std::string unit_of(std::string_view key) {
  if (key == "planner.bias_counts") return "counts per planned step";
  if (key == "planner.noise_counts") return "count std per planned step";
  if (key == "planner.size_error") return "fraction of the object's size";
  return "mm";
}

bool error_grows_before(double a, double b) {
  return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a < b;
}

struct TrialRow {
  std::string policy, outcome;
};

// One axis: each trial's level, from its stored override of `key`.
struct AxisLevels {
  std::string key, role;
  std::map<std::int64_t, double> value;  // by trial index
  std::map<double, std::string> text;    // the first text of each level
  std::string problem;                   // a level that is no number: the axis is left out
};

AxisLevels read_levels(const Database& db, const std::string& key, const std::string& role) {
  AxisLevels a{key, role, {}, {}, {}};
  Statement q(db, "SELECT trial_index, value FROM trial_params WHERE key = ? ORDER BY trial_index");
  q.bind(1, key);
  while (q.step()) {
    const std::string text = q.text(1);
    const auto v = key == kPathLengthKey ? path_length_mm(text) : number(text);
    if (!v) {
      a.problem = "the " + role + " axis is left out: trial " + std::to_string(q.int64(0)) +
                  " has " + key + " = '" + text + "', not " +
                  (key == kPathLengthKey ? "[x, y, z] in metres" : "a number");
      return a;
    }
    a.value[q.int64(0)] = *v;
    a.text.emplace(*v, text);
  }
  return a;
}

OutcomeAxis summarise(const AxisLevels& a, const std::map<std::int64_t, TrialRow>& trials,
                      const std::vector<std::string>& policies) {
  OutcomeAxis axis{a.role, a.key, unit_of(a.key), {}, {}};
  for (const auto& [value, text] : a.text) axis.levels.push_back(value);
  std::sort(axis.levels.begin(), axis.levels.end(), error_grows_before);
  std::map<std::pair<std::string, double>, Counts> counts;
  for (const auto& [index, value] : a.value) {
    if (const auto t = trials.find(index); t != trials.end())
      counts[{t->second.policy, value}].add(t->second.outcome);
  }
  for (const auto& p : policies) {
    for (const double v : axis.levels)
      axis.rates.push_back(counts[{p, v}].rate(p, a.text.at(v), v));
  }
  return axis;
}

std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

nlohmann::json to_json(const Proportion& p) {
  return {{"count", p.successes},
          {"of", p.trials},
          {"estimate", p.estimate},
          {"low", p.low},
          {"high", p.high}};
}

nlohmann::json to_json(const AxisRate& r) {
  return {{"policy", r.policy},      {"level", r.level},       {"value", r.value},
          {"trials", r.trials},      {"errors", r.errors},     {"success", to_json(r.success)},
          {"stop", to_json(r.stop)}, {"drop", to_json(r.drop)}};
}

}  // namespace

OutcomeAxes outcome_rates_by_axis(const Database& db, const std::vector<std::string>& swept_keys) {
  std::map<std::int64_t, TrialRow> trials;
  std::vector<std::string> policies;  // plan order
  {
    Statement q(db, "SELECT trial_index, policy, outcome FROM trials ORDER BY trial_index");
    while (q.step()) {
      trials[q.int64(0)] = {q.text(1), q.text(2)};
      if (std::find(policies.begin(), policies.end(), q.text(1)) == policies.end())
        policies.push_back(q.text(1));
    }
  }
  OutcomeAxes out;
  std::vector<AxisLevels> found;
  auto consider = [&](const std::string& key, const std::string& role, const std::string& absent) {
    if (key.empty()) {
      out.notes.push_back(absent);
      return;
    }
    AxisLevels a = read_levels(db, key, role);
    if (!a.problem.empty()) {
      out.notes.push_back(a.problem);
    } else if (a.text.size() < 2) {
      out.notes.push_back("the " + role + " (" + key + ") has " +
                          (a.text.empty() ? "no stored level" : "a single level") +
                          ", so it is no axis");
    } else {
      found.push_back(std::move(a));
    }
  };
  const auto error_key =
      std::find_if(swept_keys.begin(), swept_keys.end(), [](const std::string& k) {
        return std::find(kPlannerErrorKeys.begin(), kPlannerErrorKeys.end(), k) !=
               kPlannerErrorKeys.end();
      });
  consider(error_key == swept_keys.end() ? "" : *error_key, "planner error",
           "no planner error is swept (none of planner.bias_counts, planner.noise_counts, "
           "planner.size_error is a sweep axis)");
  const bool length_swept =
      std::find(swept_keys.begin(), swept_keys.end(), kPathLengthKey) != swept_keys.end();
  consider(length_swept ? std::string(kPathLengthKey) : "", "path length",
           "no path length is swept (path.translate_m is not a sweep axis; path.steps only sets "
           "how slowly a path is executed)");
  for (const auto& a : found) out.axes.push_back(summarise(a, trials, policies));

  if (out.axes.empty()) {
    out.skip_reason = out.notes.front() + "; " + out.notes.back();
    return out;
  }
  if (found.size() == 2 && found[0].text.contains(0.0)) {
    const double shortest = found[1].text.begin()->first;
    std::map<std::string, Counts> counts;
    for (const auto& [index, error] : found[0].value) {
      const auto length = found[1].value.find(index);
      const auto t = trials.find(index);
      if (error == 0.0 && length != found[1].value.end() && length->second == shortest &&
          t != trials.end())
        counts[t->second.policy].add(t->second.outcome);
    }
    const std::string cell = found[0].key + " = 0, path length " + format_number(shortest) + " mm";
    for (const auto& p : policies) out.baseline.push_back(counts[p].rate(p, cell, shortest));
  }
  return out;
}

nlohmann::json to_json(const OutcomeAxes& axes) {
  nlohmann::json j = {{"axes", nlohmann::json::array()},
                      {"notes", axes.notes},
                      {"skip_reason", axes.skip_reason},
                      {"baseline", nlohmann::json::array()}};
  for (const auto& a : axes.axes) {
    nlohmann::json rates = nlohmann::json::array();
    for (const auto& r : a.rates) rates.push_back(to_json(r));
    j["axes"].push_back({{"role", a.role},
                         {"key", a.key},
                         {"unit", a.unit},
                         {"title", axis_title(a)},
                         {"levels", a.levels},
                         {"rates", rates}});
  }
  for (const auto& r : axes.baseline) j["baseline"].push_back(to_json(r));
  return j;
}

std::string axis_title(const OutcomeAxis& axis) {
  return axis.role + " (" + axis.key + ", " + axis.unit + ")";
}

}  // namespace fingerbench::bench
