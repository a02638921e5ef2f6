#include <chrono>
#include <cmath>
#include <exception>

#include "checks.hpp"

namespace fingerbench::validate {
namespace {

constexpr CheckInfo kChecks[] = {
    {"coulomb", "lightest holding squeeze vs m g / mu, corrected for the contact directions",
     check_coulomb},
    {"graspable", "every catalogue object is lifted and held 20 s, touched by every finger",
     check_graspable},
    {"grip-monotone", "more grasp torque never holds worse; a blocked finger pushes with its limit",
     check_grip_monotone},
    {"perfect-planner", "exact plan, no noise: open loop completes; contacts move with the object",
     check_perfect_planner},
    {"error-dose", "open loop fails more as the planner's error grows, gradually; paper helps",
     check_error_dose},
    {"rate-stability", "the same outcome at 240, 480 and 1000 Hz", check_rate_stability},
    {"paper-outcomes", "the paper's three experiments, perturbed and under both libm variants",
     check_paper_outcomes},
    {"paper-magnitudes", "paper-cylinder's pressures after closing: F1 12, F2 6, F3 39 kPa",
     check_paper_magnitudes},
    {"learned-scaling", "learned safety thresholds scale with m / mu", check_learned_scaling},
    {"determinism", "identical summaries and series on repeats and for --jobs 1 vs 2",
     check_determinism},
};

}  // namespace

std::span<const CheckInfo> all_checks() { return kChecks; }

const CheckInfo* find_check(std::string_view name) {
  for (const CheckInfo& c : kChecks)
    if (c.name == name) return &c;
  return nullptr;
}

CheckResult run_check(const CheckInfo& check, const CheckContext& context) {
  const auto start = std::chrono::steady_clock::now();
  CheckResult r;
  try {
    r = check.run(context);
  } catch (const std::exception& e) {
    r = CheckResult{};
    r.error = e.what();
    r.failures.push_back(std::string("could not run: ") + e.what());
  }
  r.name = std::string(check.name);
  if (!r.error.empty()) r.passed = false;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
nlohmann::json numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}
}  // namespace

nlohmann::json to_json(const FigureSpec& f) {
  nlohmann::json j;
  j["kind"] = f.kind;
  j["title"] = f.title;
  j["xlabel"] = f.xlabel;
  j["ylabel"] = f.ylabel;
  j["categories"] = f.categories;
  j["log_y"] = f.log_y;
  j["goal_band"] = f.goal_band
                       ? nlohmann::json{number(f.goal_band->first), number(f.goal_band->second)}
                       : nlohmann::json(nullptr);
  nlohmann::json series = nlohmann::json::array();
  for (const FigureSeries& s : f.series)
    series.push_back({{"label", s.label},
                      {"x", numbers(s.x)},
                      {"y", numbers(s.y)},
                      {"lo", numbers(s.lo)},
                      {"hi", numbers(s.hi)}});
  j["series"] = series;
  return j;
}

nlohmann::json to_json(const CheckResult& r) {
  nlohmann::json j;
  j["name"] = r.name;
  j["passed"] = r.passed;
  // measured: the headline number (null when it could not be measured, e.g. "never holds")
  j["measured"] = number(r.measured);
  j["goal"] = number(r.goal);
  j["tolerance"] = number(r.tolerance);
  j["measured_text"] = r.measured_text;
  j["goal_text"] = r.goal_text;
  j["failures"] = r.failures;
  j["details"] = r.details;
  if (!r.table_rows.empty()) j["table"] = {{"header", r.table_header}, {"rows", r.table_rows}};
  j["figure"] = to_json(r.figure);
  j["wall_s"] = r.wall_s;
  if (!r.error.empty()) j["error"] = r.error;
  return j;
}

}  // namespace fingerbench::validate
