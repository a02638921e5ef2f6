// error-dose: the paper's account of open loop (section 1): its trajectories run in simulation
// but fail on the real hand because small errors accumulate over long motions and the contacts
// lose pressure step after step. Given planner errors of growing size, open loop must fail more
// often, its pressures must decay over several steps (not collapse at the first waypoint), and
// the paper's readjustment must fail less often than open loop wherever there is error.
//
// Dose: level k scales all three of the planner's errors together, along one fixed direction
// per trial (the trial seed fixes the noise draws, so level 2's error path is exactly twice
// level 1's): bias -25 k counts per step (opening), noise 25 k counts per step, size error
// +1 k % (the planner believes the object larger, so it opens). Level 1 is about the default
// sweep's bias (-20); at level 4 the accumulated bias over a default path of ~17 planned 1 mm
// steps is ~1 700 counts, ~2.9 mm at the fingertip (~1.7 um per count, sim/planner.hpp), about
// the pads' whole 3 mm compliant layer: a grasp that follows such a plan open loop must lose its
// squeeze. Objects in their default presentation (the default sweep's) at mu 0.5, zero sensor
// noise.
#include <algorithm>
#include <cmath>
#include <map>

#include "checks.hpp"
#include "fingerbench/bench/stats.hpp"
#include "fingerbench/validate/error_dose.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace error_dose {
namespace {

constexpr double kBiasPerLevel = -25.0;      // counts per planned step
constexpr double kNoisePerLevel = 25.0;      // counts per planned step (std)
constexpr double kSizeErrorPerLevel = 0.01;  // fraction of the object's size
constexpr double kMu = 0.5;
const std::string kOpenLoop = "open-loop";
const std::string kPaper = "paper";

// Level k's value of one error (+ 0.0: level 0 is 0, not -0).
double dose(int level, double per_level) { return level * per_level + 0.0; }

std::string rate_text(int failed, int n) {
  return fmt(n > 0 ? static_cast<double>(failed) / n : kNaN, 2) + " (" + std::to_string(failed) +
         "/" + std::to_string(n) + ")";
}

}  // namespace

double collapse_waypoint(std::span<const sim::SeriesSample> series, double path_duration_s,
                         int planned_steps) {
  const auto first_task = std::find_if(
      series.begin(), series.end(), [](const sim::SeriesSample& s) { return s.phase == "task"; });
  if (first_task == series.end()) return 0.0;
  const core::FingerValues& start = first_task->max_pressure_kpa;
  bool any_touching = false;
  for (double p : start) any_touching = any_touching || p >= kTouchKpa;
  if (!any_touching) return 0.0;
  const double to_waypoints =
      path_duration_s > 0.0 ? static_cast<double>(planned_steps) / path_duration_s : 0.0;
  for (auto it = first_task; it != series.end() && it->phase == "task"; ++it) {
    for (std::size_t f = 0; f < start.size(); ++f) {
      if (start[f] >= kTouchKpa && it->max_pressure_kpa[f] < kCollapseFraction * start[f])
        return (it->time_s - first_task->time_s) * to_waypoints;
    }
  }
  return kNaN;
}

CheckResult evaluate(std::span<const DoseTrial> trials, std::span<const int> levels,
                     std::span<const std::string> level_labels) {
  struct Count {
    int failed = 0;
    int n = 0;
    double rate() const { return n > 0 ? static_cast<double>(failed) / n : kNaN; }
  };
  std::map<std::pair<std::string, int>, Count> counts;
  for (const DoseTrial& t : trials) {
    Count& c = counts[{t.policy, t.level}];
    ++c.n;
    if (t.failed()) ++c.failed;
  }
  auto count = [&counts](const std::string& policy, int level) {
    const auto it = counts.find({policy, level});
    return it == counts.end() ? Count{} : it->second;
  };

  CheckResult r;
  r.goal = 0.0;
  r.tolerance = 0.0;
  r.goal_text =
      "0 of 3 criteria fail: (a) open loop's drop-or-slip rate rises with the error, "
      "(b) its pressure halves after planned waypoint " +
      fmt(kEarliestCollapseWaypoint, 0) + ", (c) paper's rate below open loop's";

  // (a) open loop's rate rises with the error.
  std::vector<std::string> rises_failures;
  for (std::size_t i = 1; i < levels.size(); ++i) {
    const Count before = count(kOpenLoop, levels[i - 1]);
    const Count now = count(kOpenLoop, levels[i]);
    if (now.rate() < before.rate())
      rises_failures.push_back(
          "(a) open loop's drop-or-slip rate falls from " + rate_text(before.failed, before.n) +
          " at level " + std::to_string(levels[i - 1]) + " to " + rate_text(now.failed, now.n) +
          " at level " + std::to_string(levels[i]));
  }
  const Count zero = count(kOpenLoop, levels.front());
  const Count top = count(kOpenLoop, levels.back());
  if (!(top.rate() > zero.rate()))
    rises_failures.push_back("(a) open loop's drop-or-slip rate at the top level " +
                             std::to_string(levels.back()) + ", " + rate_text(top.failed, top.n) +
                             ", is not above level " + std::to_string(levels.front()) + "'s, " +
                             rate_text(zero.failed, zero.n));

  // (b) failing open-loop trials lose their pressure gradually.
  std::vector<std::string> early_failures;
  std::vector<double> early_waypoints;
  int failing_open_loop = 0;
  for (const DoseTrial& t : trials) {
    if (t.policy != kOpenLoop || !t.failed()) continue;
    ++failing_open_loop;
    if (!std::isnan(t.collapse_waypoint) && t.collapse_waypoint <= kEarliestCollapseWaypoint) {
      early_waypoints.push_back(t.collapse_waypoint);
      early_failures.push_back(
          "(b) open loop, level " + std::to_string(t.level) + ", " + t.object + ", seed " +
          std::to_string(t.seed) + ": " + t.outcome + ", pressure halved at planned waypoint " +
          fmt(t.collapse_waypoint, 2) + " of " + std::to_string(t.planned_steps) +
          " (goal: after " + fmt(kEarliestCollapseWaypoint, 0) + ")");
    }
  }

  // (c) paper stays below open loop wherever there is planner error.
  std::vector<std::string> paper_failures;
  for (int level : levels) {
    if (level == 0) continue;
    const Count open = count(kOpenLoop, level);
    const Count paper = count(kPaper, level);
    const bool below = open.failed > 0 ? paper.rate() < open.rate() : paper.rate() <= open.rate();
    if (!below)
      paper_failures.push_back("(c) level " + std::to_string(level) +
                               ": paper's drop-or-slip "
                               "rate " +
                               rate_text(paper.failed, paper.n) + " is not below open loop's " +
                               rate_text(open.failed, open.n));
  }

  const int failing = static_cast<int>(!rises_failures.empty()) +
                      static_cast<int>(!early_failures.empty()) +
                      static_cast<int>(!paper_failures.empty());
  // Each criterion's own lines first, the per-trial lines of (b) (possibly many) last.
  r.failures = rises_failures;
  r.failures.insert(r.failures.end(), paper_failures.begin(), paper_failures.end());
  if (!early_failures.empty())
    r.failures.push_back("(b) " + std::to_string(early_failures.size()) + " of " +
                         std::to_string(failing_open_loop) +
                         " failing open-loop trials halve their pressure within the first " +
                         fmt(kEarliestCollapseWaypoint, 0) + " planned waypoints (median " +
                         fmt(bench::median(early_waypoints), 2) + ", earliest " +
                         fmt(*std::min_element(early_waypoints.begin(), early_waypoints.end()), 2) +
                         ")");
  r.failures.insert(r.failures.end(), early_failures.begin(), early_failures.end());
  r.measured = failing;
  r.passed = failing == 0;
  r.measured_text = std::to_string(failing) + " of 3 fail: open loop " + fmt(zero.rate(), 2) +
                    " at level " + std::to_string(levels.front()) + ", " + fmt(top.rate(), 2) +
                    " at level " + std::to_string(levels.back()) + "; " +
                    std::to_string(early_failures.size()) + " of " +
                    std::to_string(failing_open_loop) + " failing open-loop trials collapse early";

  // The figure and the details: each policy's rate per level with its Wilson 95 % interval.
  r.figure.kind = "lines";
  r.figure.title = "Drop-or-slip rate against planner error";
  r.figure.xlabel = "planner error level k (bias -25k counts/step, noise 25k, size +k %)";
  r.figure.ylabel = "dropped or slip > 2 mm (Wilson 95 %)";
  nlohmann::json level_rows = nlohmann::json::array();
  for (const std::string& policy : {kOpenLoop, kPaper}) {
    FigureSeries s{policy, {}, {}, {}, {}};
    // Paper's points a little to the right, so equal rates do not hide each other.
    const double dodge = policy == kPaper ? 0.06 : 0.0;
    for (int level : levels) {
      const Count c = count(policy, level);
      const bench::Proportion p = bench::wilson_interval(c.failed, c.n);
      s.x.push_back(level + dodge);
      s.y.push_back(c.n > 0 ? p.estimate : kNaN);
      s.lo.push_back(p.low);
      s.hi.push_back(p.high);
    }
    r.figure.series.push_back(s);
  }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    nlohmann::json row = {{"level", levels[i]},
                          {"dose", i < level_labels.size() ? level_labels[i] : ""}};
    for (const std::string& policy : {kOpenLoop, kPaper}) {
      const Count c = count(policy, levels[i]);
      const bench::Proportion p = bench::wilson_interval(c.failed, c.n);
      row[policy] = {{"failed", c.failed},
                     {"trials", c.n},
                     {"rate", p.estimate},
                     {"wilson_low", p.low},
                     {"wilson_high", p.high}};
    }
    level_rows.push_back(row);
  }
  nlohmann::json trial_rows = nlohmann::json::array();
  for (const DoseTrial& t : trials) {
    nlohmann::json row = {{"level", t.level},     {"object", t.object},
                          {"policy", t.policy},   {"seed", t.seed},
                          {"outcome", t.outcome}, {"slip_mm", t.slip_mm},
                          {"failed", t.failed()}, {"planned_steps", t.planned_steps}};
    row["collapse_waypoint"] = std::isnan(t.collapse_waypoint)
                                   ? nlohmann::json(nullptr)
                                   : nlohmann::json(t.collapse_waypoint);
    trial_rows.push_back(row);
  }
  r.details = {
      {"criteria",
       {{"a_rate_rises", rises_failures.empty()},
        {"b_gradual_pressure_loss", early_failures.empty()},
        {"c_paper_below_open_loop", paper_failures.empty()}}},
      {"failure_definition", "dropped, or slip > " + fmt(kSlipLimitMm, 0) + " mm"},
      {"collapse_definition",
       "planned waypoint at which a finger touching at the task start (>= " + fmt(kTouchKpa, 0) +
           " kPa) first falls below " + fmt(kCollapseFraction, 2) +
           " of its task-start pressure; early when <= " + fmt(kEarliestCollapseWaypoint, 0)},
      {"levels", level_rows},
      {"trials", trial_rows}};
  return r;
}

}  // namespace error_dose

CheckResult check_error_dose(const CheckContext& ctx) {
  using error_dose::DoseTrial;
  std::vector<int> levels = {0, 1, 2, 3, 4};
  std::vector<std::string> objects = {"tin", "soda-can", "wooden-block", "plastic-ball"};
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  if (ctx.scope == Scope::Quick) {
    levels = {0, 2, 4};
    objects = {"tin", "soda-can", "wooden-block"};
    seeds = {1, 2};
  } else if (ctx.tiny()) {
    levels = {0, 4};
    objects = {"tin"};
    seeds = {1};
  }
  const std::vector<std::string> policies = {error_dose::kOpenLoop, error_dose::kPaper};
  std::vector<std::string> level_labels;
  for (int k : levels)
    level_labels.push_back(
        "bias " + fmt(error_dose::dose(k, error_dose::kBiasPerLevel), 0) + " counts/step, noise " +
        fmt(error_dose::dose(k, error_dose::kNoisePerLevel), 0) + " counts, size error " +
        fmt(error_dose::dose(k, error_dose::kSizeErrorPerLevel), 2));

  std::vector<DoseTrial> plan;
  for (int level : levels)
    for (const std::string& object : objects)
      for (std::uint64_t seed : seeds)
        for (const std::string& policy : policies) {
          DoseTrial t;
          t.level = level;
          t.object = object;
          t.seed = seed;
          t.policy = policy;
          plan.push_back(t);
        }
  const auto trials = parallel_map<DoseTrial>(ctx.jobs, plan.size(), [&](std::size_t i) {
    DoseTrial t = plan[i];
    Overrides o = default_presentation(t.object);
    o.emplace_back("object.friction", fmt(error_dose::kMu, 2));
    o.emplace_back("policy", t.policy);
    o.emplace_back("planner.bias_counts",
                   fmt(error_dose::dose(t.level, error_dose::kBiasPerLevel), 1));
    o.emplace_back("planner.noise_counts",
                   fmt(error_dose::dose(t.level, error_dose::kNoisePerLevel), 1));
    o.emplace_back("planner.size_error",
                   fmt(error_dose::dose(t.level, error_dose::kSizeErrorPerLevel), 3));
    const bool open_loop = t.policy == error_dose::kOpenLoop;
    const sim::TrialResult result =
        sim::run_trial(make_request("default", o, ctx, t.seed, /*record_series=*/open_loop));
    t.outcome = sim::to_string(result.outcome);
    t.dropped = result.outcome == sim::TrialOutcome::Dropped;
    t.slip_mm = result.metrics.slip_mm;
    t.planned_steps = result.params["plan"]["planned_steps"].get<int>();
    if (open_loop) {
      const double path_s = result.params["plan"]["executed_steps"].get<double>() /
                            result.params["task"]["tactile_rate_hz"].get<double>();
      t.collapse_waypoint = error_dose::collapse_waypoint(result.series, path_s, t.planned_steps);
    }
    ctx.say("level " + std::to_string(t.level) + " " + t.object + " seed " +
            std::to_string(t.seed) + " " + t.policy + ": " + t.outcome + ", slip " +
            fmt(t.slip_mm, 1) + " mm");
    return t;
  });
  CheckResult r = error_dose::evaluate(trials, levels, level_labels);
  r.details["objects"] = objects;
  r.details["seeds"] = seeds;
  r.details["mu"] = error_dose::kMu;
  return r;
}

}  // namespace fingerbench::validate
