// error-dose and rate-stability: their verdicts on synthetic measurements that pass and that
// fail, and each check end to end (Tiny scope) failing on a deliberately broken configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fingerbench/validate/check.hpp"
#include "fingerbench/validate/error_dose.hpp"
#include "fingerbench/validate/rate_stability.hpp"
#include "run_check.hpp"

namespace fingerbench::validate {
namespace {

using test_support::any_failure_mentions;

CheckResult run_tiny(std::string_view name, Overrides extra) {
  return test_support::run_scoped(name, std::move(extra));
}

// --- error-dose -------------------------------------------------------------------------------

sim::SeriesSample sample(double t, const std::string& phase, core::FingerValues kpa) {
  sim::SeriesSample s;
  s.time_s = t;
  s.phase = phase;
  s.max_pressure_kpa = kpa;
  return s;
}

TEST(ErrorDose, CollapseIsWhereATouchingFingerFirstHalves) {
  // 20 planned steps over a 10 s path: 2 waypoints per second. F3 never touched (0.5 kPa) and is
  // ignored; F2 halves (8 -> 3.9) at 3 s into the task, waypoint 6.
  const std::vector<sim::SeriesSample> series = {
      sample(1.0, "lift", {0, 0, 0}),   sample(2.0, "task", {10, 8, 0.5}),
      sample(4.0, "task", {9, 6, 0.1}), sample(5.0, "task", {8, 3.9, 0.0}),
      sample(6.0, "task", {1, 1, 0.0}),
  };
  EXPECT_DOUBLE_EQ(error_dose::collapse_waypoint(series, 10.0, 20), 6.0);
}

TEST(ErrorDose, CollapseNeverAndNoTask) {
  const std::vector<sim::SeriesSample> steady = {sample(2.0, "task", {10, 8, 20}),
                                                 sample(3.0, "task", {6, 5, 12}),
                                                 sample(4.0, "hold", {0, 0, 0})};
  EXPECT_TRUE(std::isnan(error_dose::collapse_waypoint(steady, 10.0, 20)));
  const std::vector<sim::SeriesSample> not_lifted = {sample(1.0, "lift", {0, 0, 0}),
                                                     sample(2.0, "hold", {0, 0, 0})};
  EXPECT_EQ(error_dose::collapse_waypoint(not_lifted, 10.0, 20), 0.0);
  const std::vector<sim::SeriesSample> untouched = {sample(2.0, "task", {0.2, 0.1, 0})};
  EXPECT_EQ(error_dose::collapse_waypoint(untouched, 10.0, 20), 0.0);
}

error_dose::DoseTrial dose_trial(int level, const std::string& policy, int seed, bool fails,
                                 double collapse = kNaN) {
  error_dose::DoseTrial t;
  t.level = level;
  t.object = "tin";
  t.policy = policy;
  t.seed = static_cast<std::uint64_t>(seed);
  t.dropped = fails;
  t.outcome = fails ? "dropped" : "completed";
  t.slip_mm = 0.5;
  t.planned_steps = 17;
  t.collapse_waypoint = collapse;
  return t;
}

// Four seeds per level and policy; open loop fails on `open[k]` of them at level k (collapsing
// at `collapse`), paper on `paper[k]`.
std::vector<error_dose::DoseTrial> dose_trials(const std::vector<int>& open,
                                               const std::vector<int>& paper,
                                               double collapse = 8.0) {
  std::vector<error_dose::DoseTrial> trials;
  for (std::size_t k = 0; k < open.size(); ++k)
    for (int seed = 0; seed < 4; ++seed) {
      const int level = static_cast<int>(k);
      trials.push_back(dose_trial(level, "open-loop", seed, seed < open[k], collapse));
      trials.push_back(dose_trial(level, "paper", seed, seed < paper[k]));
    }
  return trials;
}

const std::vector<int> kLevels = {0, 1, 2};
const std::vector<std::string> kLabels = {"zero", "some", "more"};

TEST(ErrorDose, PassesWhenOpenLoopDegradesGraduallyAndPaperHelps) {
  const auto trials = dose_trials({0, 2, 4}, {0, 0, 1});
  const CheckResult r = error_dose::evaluate(trials, kLevels, kLabels);
  EXPECT_TRUE(r.passed) << r.measured_text;
  EXPECT_EQ(r.measured, 0.0);
  EXPECT_TRUE(r.failures.empty());
  ASSERT_EQ(r.figure.series.size(), 2u);
  EXPECT_DOUBLE_EQ(r.figure.series[0].y[2], 1.0);
  EXPECT_LT(r.figure.series[0].lo[1], 0.5);  // Wilson interval around 2 of 4
  EXPECT_GT(r.figure.series[0].hi[1], 0.5);
}

TEST(ErrorDose, FailsWhenOpenLoopsRateFallsOrStaysFlat) {
  const CheckResult falls =
      error_dose::evaluate(dose_trials({0, 3, 2}, {0, 0, 0}), kLevels, kLabels);
  EXPECT_FALSE(falls.passed);
  EXPECT_EQ(falls.measured, 1.0);
  EXPECT_TRUE(any_failure_mentions(falls, "falls from 0.75 (3/4) at level 1 to 0.50 (2/4)"))
      << falls.measured_text;
  // Every trial fails at every level (open loop flat at 1): no rise, and paper is not below.
  const CheckResult flat =
      error_dose::evaluate(dose_trials({4, 4, 4}, {4, 4, 4}), kLevels, kLabels);
  EXPECT_FALSE(flat.passed);
  EXPECT_EQ(flat.measured, 2.0);
  EXPECT_TRUE(any_failure_mentions(flat, "1.00 (4/4), is not above level 0's, 1.00 (4/4)"));
  EXPECT_TRUE(any_failure_mentions(flat, "(c) level 1: paper's drop-or-slip rate 1.00 (4/4)"));
}

TEST(ErrorDose, FailsWhenOpenLoopsPressureCollapsesAtTheFirstWaypoint) {
  const CheckResult r =
      error_dose::evaluate(dose_trials({0, 2, 4}, {0, 0, 1}, 1.2), kLevels, kLabels);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.measured, 1.0);
  EXPECT_EQ(r.failures.size(), 7u);  // the criterion's line, then every failing open-loop trial
  EXPECT_TRUE(any_failure_mentions(r,
                                   "(b) 6 of 6 failing open-loop trials halve their pressure "
                                   "within the first 3 planned waypoints (median 1.20"));
  EXPECT_TRUE(any_failure_mentions(r, "pressure halved at planned waypoint 1.20 of 17"));
}

TEST(ErrorDose, FailsWhenPaperIsNotBelowOpenLoop) {
  const CheckResult r = error_dose::evaluate(dose_trials({0, 2, 4}, {0, 2, 1}), kLevels, kLabels);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.measured, 1.0);
  EXPECT_TRUE(any_failure_mentions(r,
                                   "(c) level 1: paper's drop-or-slip rate 0.50 (2/4) is not "
                                   "below open loop's 0.50 (2/4)"));
  // Where open loop never fails, paper failing no more than it is enough.
  EXPECT_TRUE(error_dose::evaluate(dose_trials({0, 0, 4}, {0, 0, 1}), kLevels, kLabels).passed);
}

// An object too slippery to hold drops at every level: open loop's rate is flat at 1.
TEST(ErrorDose, FailsOnAnObjectTooSlipperyToHold) {
  const CheckResult r = run_tiny("error-dose", {{"object.friction", "0.01"}});
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_GE(r.measured, 1.0);
  EXPECT_TRUE(any_failure_mentions(r, "1.00 (1/1), is not above level 0's, 1.00 (1/1)"))
      << r.measured_text;
}

// --- rate-stability ---------------------------------------------------------------------------

rate_stability::RateCase rate_case(const std::string& group, std::vector<std::string> outcomes,
                                   std::vector<int> fingers) {
  rate_stability::RateCase c;
  c.group = group;
  c.label = "case";
  c.outcomes = std::move(outcomes);
  c.stop_fingers = std::move(fingers);
  c.slip_mm.assign(c.outcomes.size(), 0.0);
  return c;
}

std::vector<rate_stability::RateCase> rate_cases(int agreeing, int differing) {
  std::vector<rate_stability::RateCase> cases;
  for (int i = 0; i < agreeing; ++i)
    cases.push_back(rate_case(i % 2 ? "paper" : "open-loop",
                              {"weak_contact_stop", "weak_contact_stop", "weak_contact_stop"},
                              {3, 3, 3}));
  for (int i = 0; i < differing; ++i)
    cases.push_back(
        rate_case("paper-box", {"dropped", "pressure_change_stop", "dropped"}, {0, 2, 0}));
  return cases;
}

TEST(RateStability, AStopByAnotherFingerIsADifferentOutcome) {
  EXPECT_TRUE(rate_case("g", {"completed", "completed", "completed"}, {0, 0, 0}).agrees());
  EXPECT_FALSE(
      rate_case("g", {"weak_contact_stop", "weak_contact_stop", "weak_contact_stop"}, {3, 3, 1})
          .agrees());
  EXPECT_FALSE(rate_case("g", {"dropped", "timeout", "dropped"}, {0, 0, 0}).agrees());
}

TEST(RateStability, PassesAtTheGoalAndFailsBelowIt) {
  const CheckResult at_goal = rate_stability::evaluate(rate_cases(19, 1));
  EXPECT_TRUE(at_goal.passed) << at_goal.measured_text;
  EXPECT_DOUBLE_EQ(at_goal.measured, 0.95);
  ASSERT_EQ(at_goal.figure.categories.size(), 3u);
  EXPECT_DOUBLE_EQ(at_goal.figure.series.at(0).y.at(2), 0.0);  // the paper-box group

  const CheckResult below = rate_stability::evaluate(rate_cases(18, 2));
  EXPECT_FALSE(below.passed);
  EXPECT_DOUBLE_EQ(below.measured, 0.9);
  EXPECT_TRUE(any_failure_mentions(below, "agreement 0.900 (18 of 20) is below 0.95"));
  EXPECT_TRUE(any_failure_mentions(
      below, "240 Hz dropped, 480 Hz pressure_change_stop F2, 1000 Hz dropped"));
}

bench::PlannedTrial planned(const std::string& id, const std::string& policy) {
  bench::PlannedTrial t;
  t.id = id;
  t.request.scenario = "default";
  t.request.overrides = {{"object", "tin"}, {"policy", policy}};
  return t;
}

TEST(RateStability, DrawsTheSmallestIdsOfEachPolicy) {
  bench::SweepPlan plan;
  plan.trials = {planned("c", "paper"),     planned("a", "squeeze"), planned("e", "open-loop"),
                 planned("b", "open-loop"), planned("d", "paper"),   planned("f", "paper")};
  const std::vector<std::string> policies = {"open-loop", "paper"};
  const auto drawn = rate_stability::draw_trials(plan, policies, 2);
  ASSERT_EQ(drawn.size(), 4u);
  EXPECT_EQ(drawn[0].id, "b");
  EXPECT_EQ(drawn[1].id, "e");
  EXPECT_EQ(drawn[2].id, "c");
  EXPECT_EQ(drawn[3].id, "d");
}

// One PGS iteration instead of 50: the contact solve no longer converges in a step, so how well
// it converges per second of simulated time depends on the rate, and so does the outcome. (Three
// iterations were enough to show it under the old drive; the stalled drive's explicit torque no
// longer depends on the solve, and the two tiny-scope trials then end alike.)
TEST(RateStability, FailsWhenTheContactSolveDoesNotConverge) {
  const CheckResult r = run_tiny("rate-stability", {{"physics.solver_iterations", "1"}});
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_LT(r.measured, 0.95) << r.measured_text;
  EXPECT_TRUE(any_failure_mentions(r, "is below 0.95")) << r.measured_text;
}

}  // namespace
}  // namespace fingerbench::validate
