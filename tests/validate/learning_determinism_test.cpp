// learned-scaling and determinism can fail: learned-scaling's verdict on synthetic thresholds
// that do and do not scale with m / mu, and the check itself fed a simulated object that is not
// heavier than its goal says; determinism's comparisons on trial results and results databases
// that differ in one value, its verdict, and the check run end to end on its Tiny scope.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/validate/check.hpp"
#include "fingerbench/validate/determinism.hpp"
#include "fingerbench/validate/learned_scaling.hpp"
#include "run_check.hpp"

namespace fingerbench::validate {
namespace {

namespace fs = std::filesystem;

using test_support::any_failure_mentions;

bool any_line_mentions(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(FINGERBENCH_BINARY_DIR) / "test-validate-tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// ---- learned-scaling ----------------------------------------------------------------------

learned_scaling::LearnedCase learned(const std::string& label, double mass_kg, double friction,
                                     std::array<double, 3> safety_kpa) {
  learned_scaling::LearnedCase c;
  c.object = "tin";
  c.label = label;
  c.base = label == "base";
  c.mass_kg = mass_kg;
  c.friction = friction;
  c.initial_safety_kpa = safety_kpa;
  c.learned_safety_kpa = safety_kpa;
  c.converged = true;
  return c;
}

TEST(LearnedScaling, EvaluatePassesThresholdsThatScaleWithMassOverFriction) {
  const std::vector<learned_scaling::LearnedCase> cases{
      learned("base", 0.44, 0.5, {4.0, 6.0, 10.0}),
      learned("2m", 0.88, 0.5, {8.8, 12.0, 19.0}),          // 2.2, 2.0, 1.9 vs 2
      learned("2m mu/2", 0.88, 0.25, {16.0, 22.0, 42.0})};  // 4, 3.67, 4.2 vs 4
  const CheckResult r = learned_scaling::evaluate(cases);
  EXPECT_TRUE(r.passed) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_NEAR(r.measured, 0.1, 1e-9);  // 2m F1
  EXPECT_EQ(r.tolerance, 0.2);
}

TEST(LearnedScaling, EvaluateFailsAThresholdThatDoesNotDoubleWithTheMass) {
  const std::vector<learned_scaling::LearnedCase> cases{
      learned("base", 0.44, 0.5, {8.54, 15.38, 23.93}),
      learned("2m", 0.88, 0.5, {12.03, 16.41, 29.53})};
  const CheckResult r = learned_scaling::evaluate(cases);
  EXPECT_FALSE(r.passed);
  EXPECT_NEAR(r.measured, 1.0 - 16.41 / 15.38 / 2.0, 1e-9);
  EXPECT_TRUE(any_failure_mentions(r, "tin 2m: learned safety ratio")) << r.measured_text;
  EXPECT_TRUE(any_failure_mentions(r, "on F2")) << r.measured_text;
}

// Stage 1 scales exactly here, the learned thresholds do not: only the learned ones are judged.
TEST(LearnedScaling, EvaluateJudgesTheLearnedThresholdsNotTheInitialOnes) {
  std::vector<learned_scaling::LearnedCase> cases{learned("base", 0.44, 0.5, {4.0, 6.0, 10.0}),
                                                  learned("mu/2", 0.44, 0.25, {8.0, 12.0, 20.0})};
  cases[1].learned_safety_kpa = {5.0, 7.5, 12.5};  // 1.25 vs 2
  const CheckResult r = learned_scaling::evaluate(cases);
  EXPECT_FALSE(r.passed);
  EXPECT_NEAR(r.measured, 0.375, 1e-9);
  EXPECT_EQ(r.details.at("worst_initial_error").get<double>(), 0.0);
}

TEST(LearnedScaling, EvaluateFailsALearningThatDidNotConvergeOrThrew) {
  std::vector<learned_scaling::LearnedCase> cases{learned("base", 0.44, 0.5, {4.0, 6.0, 10.0}),
                                                  learned("2m", 0.88, 0.5, {8.0, 12.0, 20.0}),
                                                  learned("mu/2", 0.44, 0.25, {})};
  cases[1].converged = false;
  cases[2].error = "not lifted even at the scenario's grasp torque";
  const CheckResult r = learned_scaling::evaluate(cases);
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(any_failure_mentions(r, "tin 2m: safety did not converge")) << r.measured_text;
  EXPECT_TRUE(any_failure_mentions(r, "tin mu/2: learning failed")) << r.measured_text;
}

// The "2m" learning's simulated tin is pinned at the catalogue's mass while the goal still
// expects twice the base's safety thresholds, and the check must fail on that case. Measured at
// the rolling planner with wrapping (f2f737c): it fails because the 2m learning does not
// converge; the learned ratio itself came out 1.95 (the learned thresholds follow the scaled
// hand torques, not the load), so only stage 1 (0.50 off) and convergence see the pinned mass.
TEST(LearnedScaling, FailsWhenTheHeavierTinIsNotHeavier) {
  CheckContext ctx;
  ctx.scope = Scope::Tiny;
  ctx.jobs = 2;
  ctx.extra = {{"object.mass", "0.44"}};
  const CheckResult r = run_check(*find_check("learned-scaling"), ctx);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(any_failure_mentions(r, "tin 2m: ")) << r.measured_text;
  EXPECT_GT(r.details.at("worst_initial_error").get<double>(), 0.2) << r.measured_text;
}

// ---- determinism --------------------------------------------------------------------------

sim::TrialResult synthetic_trial() {
  sim::TrialResult t;
  t.scenario = "default";
  t.object = "tin";
  t.policy = "paper";
  t.seed = 3;
  t.params = {{"object.friction", 0.5}};
  t.outcome = sim::TrialOutcome::Completed;
  t.metrics.slip_mm = 0.25;
  t.sim_time_s = 12.0;
  t.wall_time_s = 1.5;
  for (int i = 0; i < 3; ++i) {
    sim::SeriesSample s;
    s.time_s = i / 30.0;
    s.max_pressure_kpa = {10.0 + i, 11.0, 20.0};
    s.inner_mass_in_object_m = {std::nan(""), std::nan(""), std::nan("")};
    s.phase = "task";
    t.series.push_back(s);
  }
  core::Event e;
  e.time_s = 0.5;
  e.finger = 2;
  e.value = 0.37;
  t.events.push_back(e);
  return t;
}

TEST(Determinism, CompareTrialsFindsNoDifferenceButTheWallTime) {
  const sim::TrialResult a = synthetic_trial();
  sim::TrialResult b = a;
  b.wall_time_s = 9.0;
  b.physics_wall_s = 3.0;
  EXPECT_TRUE(determinism::compare_trials(a, b).empty());
}

TEST(Determinism, CompareTrialsFindsOneSeriesValueOneBitApart) {
  const sim::TrialResult a = synthetic_trial();
  sim::TrialResult b = a;
  b.series[1].max_pressure_kpa[2] = std::nextafter(20.0, 21.0);
  const std::vector<std::string> d = determinism::compare_trials(a, b);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].find("series[1].max_pressure_kpa[2]"), std::string::npos) << d[0];
}

TEST(Determinism, CompareTrialsFindsASummaryMetricAndAnEvent) {
  const sim::TrialResult a = synthetic_trial();
  sim::TrialResult b = a;
  b.metrics.slip_mm = 0.2500001;
  b.events[0].value = 0.39;
  const std::vector<std::string> d = determinism::compare_trials(a, b);
  EXPECT_TRUE(any_line_mentions(d, "summary/metrics/slip_mm")) << d.size();
  EXPECT_TRUE(any_line_mentions(d, "events[0].value")) << d.size();
}

TEST(Determinism, CompareTrialsLimitsItsLines) {
  const sim::TrialResult a = synthetic_trial();
  sim::TrialResult b = a;
  for (sim::SeriesSample& s : b.series) s.object_pose = {1, 2, 3, 4, 5, 6, 7};
  const std::vector<std::string> d = determinism::compare_trials(a, b, 4);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d.back(), "... and 18 more differences");
}

TEST(Determinism, EvaluateCountsTheCasesThatDiffer) {
  std::vector<determinism::CaseResult> cases(3);
  cases[0].name = "paper-box twice";
  cases[1].name = "tin paper twice";
  cases[1].differences = {"series[4].time_s: 0.1 vs 0.2"};
  cases[2].name = "sweep";
  const CheckResult same = determinism::evaluate(std::span(cases).subspan(2));
  EXPECT_TRUE(same.passed);
  EXPECT_EQ(same.measured, 0.0);
  const CheckResult r = determinism::evaluate(cases);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.measured, 1.0);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("tin paper twice: differs: series[4].time_s"), std::string::npos)
      << r.failures[0];
}

// Two copies of one (fake-trial) sweep database are identical; one changed metric is found, a
// changed wall time is not a difference.
TEST(Determinism, CompareDatabasesFindsAChangedTrialValue) {
  const fs::path dir = scratch("CompareDatabases");
  const fs::path exe = fs::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";
  const fs::path a = dir / "a.sqlite", b = dir / "b.sqlite";
  const std::string command = exe.string() + " sweep " + FINGERBENCH_SOURCE_DIR +
                              "/sweeps/quick.yaml --fake-trials --jobs 1 --out " + a.string() +
                              " > " + (dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  fs::copy_file(a, b);
  EXPECT_TRUE(determinism::compare_databases(a, b).empty());
  {
    bench::Database db(b, bench::Database::Mode::ReadWrite);
    db.exec("UPDATE trials SET wall_time_s = wall_time_s + 1");
  }
  EXPECT_TRUE(determinism::compare_databases(a, b).empty());
  {
    bench::Database db(b, bench::Database::Mode::ReadWrite);
    db.exec("UPDATE trials SET slip_mm = slip_mm + 1e-9 WHERE trial_index = 3");
  }
  const std::vector<std::string> d = determinism::compare_databases(a, b);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].find("trials[trial_index 3].slip_mm"), std::string::npos) << d[0];
  fs::remove_all(dir);
}

// The check runs end to end: every case (a paper scenario twice, a noisy default trial twice, a
// sweep at --jobs 1 and 2 in child processes) ran and was compared.
TEST(Determinism, TinyScopeRunsEveryCase) {
  CheckContext ctx;
  ctx.scope = Scope::Tiny;
  ctx.jobs = 2;
  ctx.self_exe = fs::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";
  ctx.scratch_dir = scratch("DeterminismTiny");
  const CheckResult r = run_check(*find_check("determinism"), ctx);
  EXPECT_TRUE(r.error.empty()) << r.error;
  const nlohmann::json& cases = r.details.at("cases");
  ASSERT_EQ(cases.size(), 3u);
  for (const nlohmann::json& c : cases) EXPECT_FALSE(c.contains("error")) << c.dump();
  EXPECT_EQ(cases[2].at("trials").get<int>(), 2);
  EXPECT_EQ(r.measured, static_cast<double>(r.failures.size()));
  EXPECT_EQ(r.passed, r.failures.empty());
  fs::remove_all(ctx.scratch_dir);
}

}  // namespace
}  // namespace fingerbench::validate
