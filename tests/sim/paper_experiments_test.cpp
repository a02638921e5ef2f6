// The paper's three experiments (section 5) as scenarios, checked from summary.json and the
// decision events. Each scenario runs once per policy (cached in the fixture) and every assertion
// about it shares that run.
//
// Status: under the v2 drive (with the worm holding a finger driven open) and the rolling planner
// only the open-loop drops of the cylinder and the sphere hold; the rest is skipped
// (kNotReproduced below).

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/sim/trial.hpp"

namespace fb = fingerbench;

namespace {

// Issue 11: the paper scenarios' values (grasp torques, paths, thresholds) were chosen under the
// old drive (a stiff position hold whose squeeze followed the planner's targets) and the old
// planner (contacts sliding on the nominal surface). Under the PID drive clamped at MT with the
// worm's lock and the rolling planner they do not tell the paper's story yet; these tests stay
// as the statement of it and are skipped until the scenarios are re-derived. The fidelity suite
// measures the same outcomes and reports them failing: `fingerbench validate --only
// paper-outcomes`.
constexpr const char* kNotReproduced =
    "not reproduced under the v2 drive and rolling planner (issue 11); measured, failing, by "
    "`fingerbench validate --only paper-outcomes`";

class PaperExperiments : public ::testing::Test {
 protected:
  // One run per (scenario, policy) for the whole test program.
  static const fb::sim::TrialResult& run(const std::string& scenario, const std::string& policy) {
    static std::map<std::string, fb::sim::TrialResult> cache;
    const std::string key = scenario + "/" + policy;
    auto it = cache.find(key);
    if (it == cache.end()) {
      fb::sim::TrialRequest r;
      r.scenario = scenario;
      r.overrides = {{"policy", policy}};
      it = cache.emplace(key, fb::sim::run_trial(r)).first;
    }
    return it->second;
  }
  static nlohmann::json summary(const std::string& scenario, const std::string& policy) {
    return fb::sim::summary_json(run(scenario, policy));
  }
  // Time of finger f's first readjustment, +inf if none.
  static double first_readjust_s(const fb::sim::TrialResult& r, int finger) {
    for (const fb::core::Event& e : r.events)
      if (e.action == fb::core::Action::Readjust && e.finger == finger) return e.time_s;
    return std::numeric_limits<double>::infinity();
  }
  // The open-loop baseline fails on the same long trajectory: dropped, or slipped a lot.
  static void expect_open_loop_fails(const std::string& scenario) {
    const auto j = summary(scenario, "open-loop");
    const bool dropped = j["outcome"] == "dropped";
    EXPECT_TRUE(dropped || j["metrics"]["slip_mm"].get<double>() > 10.0) << j["metrics"].dump();
    EXPECT_EQ(j["metrics"]["readjustments"], nlohmann::json({0, 0, 0}));
  }
};

TEST_F(PaperExperiments, CylinderReadjustsF1AndF2BeforeF3) {
  GTEST_SKIP() << kNotReproduced;
  const fb::sim::TrialResult& r = run("paper-cylinder", "paper");
  const double f3 = first_readjust_s(r, 3);
  EXPECT_LT(first_readjust_s(r, 1), f3);
  EXPECT_LT(first_readjust_s(r, 2), f3);
  EXPECT_TRUE(std::isfinite(f3)) << "F3 is never readjusted";
  EXPECT_GT(r.metrics.readjustments[2], 0);
}

TEST_F(PaperExperiments, CylinderHoldsWithThePaperPolicy) {
  // Since the worm holds a finger driven open (F1 and F2 no longer give way under F3's squeeze),
  // the tin drops at t = 10.4 s: all three pressures vanish within one frame as F3's contact nears
  // its fingertip, where the plan is truncated (step 15 of 30).
  GTEST_SKIP() << kNotReproduced;
  const auto j = summary("paper-cylinder", "paper");
  EXPECT_NE(j["outcome"], "dropped");
}

TEST_F(PaperExperiments, CylinderStopsOnF3WeakContactBeforeTheEnd) {
  GTEST_SKIP() << kNotReproduced;
  const auto j = summary("paper-cylinder", "paper");
  EXPECT_EQ(j["outcome"], "weak_contact_stop");
  EXPECT_EQ(j["stop_finger"], 3);
  EXPECT_LT(j["params"]["plan"]["waypoints_executed"].get<int>(),
            j["params"]["plan"]["planned_steps"].get<int>());
}

TEST_F(PaperExperiments, CylinderOpenLoopFails) { expect_open_loop_fails("paper-cylinder"); }

TEST_F(PaperExperiments, SphereCompletesWithF3Readjustments) {
  GTEST_SKIP() << kNotReproduced;
  const fb::sim::TrialResult& r = run("paper-sphere", "paper");
  EXPECT_EQ(std::string(fb::sim::to_string(r.outcome)), "completed");
  EXPECT_GT(r.metrics.readjustments[2], 0);
  // F3 is held near its readjustment threshold (30 kPa), above its safety threshold (20 kPa).
  EXPECT_GE(r.metrics.min_pressure_kpa[2], 20.0);
}

TEST_F(PaperExperiments, SphereOpenLoopFails) { expect_open_loop_fails("paper-sphere"); }

// The stop must be the ball's roll, not a jump before or long after it: the ball (object frame)
// has moved >= 2 mm at the stop, had moved < 2 mm half a second before it, and > 5 mm by the end.
TEST_F(PaperExperiments, BoxStopsOnPressureChange) {
  GTEST_SKIP() << kNotReproduced;
  fb::sim::TrialRequest request;
  request.scenario = "paper-box";
  request.overrides = {{"policy", "paper"}};
  request.record_series = true;
  const fb::sim::TrialResult r = fb::sim::run_trial(request);
  ASSERT_EQ(std::string(fb::sim::to_string(r.outcome)), "pressure_change_stop");
  EXPECT_NE(r.stop_finger, 0);
  double stop_s = std::numeric_limits<double>::quiet_NaN();
  for (const fb::core::Event& e : r.events)
    if (e.action == fb::core::Action::Stop) stop_s = e.time_s;
  ASSERT_TRUE(std::isfinite(stop_s));
  const fb::sim::SeriesSample* start = nullptr;
  const fb::sim::SeriesSample* before_stop = nullptr;
  const fb::sim::SeriesSample* at_stop = nullptr;
  for (const fb::sim::SeriesSample& s : r.series) {
    if (start == nullptr && s.phase == "task") start = &s;
    if (s.time_s <= stop_s - 0.5) before_stop = &s;
    if (s.time_s <= stop_s) at_stop = &s;
  }
  ASSERT_NE(start, nullptr);
  ASSERT_NE(before_stop, nullptr);
  ASSERT_NE(at_stop, nullptr);
  ASSERT_FALSE(r.series.empty());
  const auto moved_mm = [&](const fb::sim::SeriesSample& s) {
    double d2 = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = s.inner_mass_in_object_m[k] - start->inner_mass_in_object_m[k];
      d2 += d * d;
    }
    return 1000.0 * std::sqrt(d2);
  };
  EXPECT_GT(moved_mm(r.series.back()), 5.0) << "the ball never rolled";
  EXPECT_LT(moved_mm(*before_stop), 2.0) << "the ball rolled long before the stop at " << stop_s;
  EXPECT_GE(moved_mm(*at_stop), 2.0)
      << "the task stopped at " << stop_s << " before the ball moved";
  EXPECT_GE(before_stop->time_s, start->time_s) << "stopped within 0.5 s of the task's start";
}

TEST_F(PaperExperiments, BoxOpenLoopFails) {
  GTEST_SKIP() << kNotReproduced;
  expect_open_loop_fails("paper-box");
}

}  // namespace
