// Stop quality: a counterfactual continuation with stops disabled is identical up to the stop and
// tells a needed stop from an unneeded one.
//
// The stops are provoked at the first check with `paper` and no readjustments allowed: a safety
// (or change) threshold the grasp cannot meet. The counterfactual (paper-no-stops, still without
// readjustments) then runs the path open-loop: a planner whose every 1 mm step opens the fingers
// by 600 counts more (3 000 over 5 mm, three times the ~980-count squeeze margin) drops the tin,
// an exact 1 mm translation keeps it. (A 1 degree rotation about the palm's z, the gentle path
// before the rolling planner wrapped F3, is truncated at its first step now: F3 cannot roll it.)
#include <gtest/gtest.h>

#include "fingerbench/sim/stop_quality.hpp"

namespace fingerbench::sim {
namespace {

using Overrides = std::vector<std::pair<std::string, std::string>>;

TrialRequest stopping_request(const Overrides& path, const Overrides& thresholds) {
  TrialRequest r;
  r.scenario = "default";
  r.overrides = {{"object", "tin"},
                 {"policy", "paper"},
                 {"task.timeout_s", "20"},
                 {"path.steps", "20"},
                 {"thresholds.max_readjustments", "0"}};
  r.overrides.insert(r.overrides.end(), path.begin(), path.end());
  r.overrides.insert(r.overrides.end(), thresholds.begin(), thresholds.end());
  r.seed = 3;
  return r;
}

// Safety = readjust far above any grasp pressure: a weak-contact stop at the first check.
const Overrides kUnreachableSafety = {
    {"thresholds.F1.safety_kpa", "200"}, {"thresholds.F1.readjust_kpa", "200"},
    {"thresholds.F2.safety_kpa", "200"}, {"thresholds.F2.readjust_kpa", "200"},
    {"thresholds.F3.safety_kpa", "200"}, {"thresholds.F3.readjust_kpa", "200"}};
// A change threshold below the sensor's resolution: a pressure-change stop at the first change.
const Overrides kTinyChange = {{"thresholds.F1.change_kpa", "0.1"},
                               {"thresholds.F2.change_kpa", "0.1"},
                               {"thresholds.F3.change_kpa", "0.1"}};
const Overrides kDroppingPath = {{"path.translate_m", "[0, -0.005, 0]"},
                                 {"planner.bias_counts", "-600"}};
const Overrides kGentlePath = {{"path.translate_m", "[0, -0.001, 0]"}};

TEST(StopQuality, CounterfactualIsIdenticalUpToTheStop) {
  const TrialRequest request = stopping_request(kGentlePath, kUnreachableSafety);
  const TrialResult original = run_trial(request);
  ASSERT_EQ(original.outcome, TrialOutcome::WeakContactStop);
  TrialRequest counterfactual = request;
  counterfactual.overrides.emplace_back("policy", "paper-no-stops");
  const TrialResult c = run_trial(counterfactual);
  ASSERT_FALSE(original.events.empty());
  const std::size_t stop = original.events.size() - 1;
  ASSERT_EQ(original.events[stop].action, core::Action::Stop);
  // Every event before the stop is bit-identical; at the stop frame the variant accepts instead.
  EXPECT_EQ(common_event_prefix(original.events, c.events), stop);
  ASSERT_GT(c.events.size(), stop + 1);
  EXPECT_EQ(c.events[stop].seq, original.events[stop].seq);
  EXPECT_EQ(c.events[stop].time_s, original.events[stop].time_s);
  EXPECT_EQ(c.events[stop].pressures_kpa, original.events[stop].pressures_kpa);
  EXPECT_EQ(c.events[stop].action, core::Action::Accept);
  EXPECT_EQ(c.events[stop].reason, core::Reason::WeakContact);
}

TEST(StopQuality, StopBeforeADropIsJustified) {
  const TrialRequest request = stopping_request(kDroppingPath, kTinyChange);
  const TrialResult original = run_trial(request);
  ASSERT_EQ(original.outcome, TrialOutcome::PressureChangeStop);
  const StopQuality q = evaluate_stop(request, original);
  ASSERT_TRUE(q.evaluated) << q.note;
  EXPECT_EQ(q.counterfactual_policy, "paper-no-stops");
  EXPECT_EQ(q.counterfactual_outcome, TrialOutcome::Dropped);
  EXPECT_TRUE(q.justified);
  EXPECT_EQ(q.stop_event, original.events.size() - 1);
}

TEST(StopQuality, StopOnAGraspThatWouldHoldIsUnjustified) {
  const TrialRequest request = stopping_request(kGentlePath, kUnreachableSafety);
  const TrialResult original = run_trial(request);
  ASSERT_EQ(original.outcome, TrialOutcome::WeakContactStop);
  StopQualityOptions options;
  options.slip_tolerance_mm = 3.0;
  const StopQuality q = evaluate_stop(request, original, options);
  ASSERT_TRUE(q.evaluated) << q.note;
  EXPECT_NE(q.counterfactual_outcome, TrialOutcome::Dropped);
  EXPECT_LE(q.counterfactual_slip_mm, options.slip_tolerance_mm);
  EXPECT_FALSE(q.justified);
  // A tolerance below the continuation's own slip makes the same stop justified.
  options.slip_tolerance_mm = q.counterfactual_slip_mm * 0.5;
  EXPECT_TRUE(evaluate_stop(request, original, options).justified);
}

TEST(StopQuality, OnlyStopsOfPoliciesWithAStopFreeVariantAreEvaluated) {
  EXPECT_EQ(stop_free_variant("paper"), "paper-no-stops");
  EXPECT_EQ(stop_free_variant("paper-no-change"), "paper-no-stops");
  EXPECT_EQ(stop_free_variant("paper-no-safety"), "paper-no-stops");
  EXPECT_FALSE(stop_free_variant("rebaseline").has_value());
  EXPECT_FALSE(stop_free_variant("open-loop").has_value());
  EXPECT_TRUE(is_stop(TrialOutcome::WeakContactStop));
  EXPECT_FALSE(is_stop(TrialOutcome::Dropped));

  TrialResult completed;  // no trial is run for these: the request is never looked at
  completed.policy = "paper";
  completed.outcome = TrialOutcome::Completed;
  const TrialRequest unused{"no-such-scenario", {}, 0, false, false, {}};
  EXPECT_FALSE(evaluate_stop(unused, completed).evaluated);
  TrialResult rebaseline_stop = completed;
  rebaseline_stop.policy = "rebaseline";
  rebaseline_stop.outcome = TrialOutcome::PressureChangeStop;
  const StopQuality q = evaluate_stop(unused, rebaseline_stop);
  EXPECT_FALSE(q.evaluated);
  EXPECT_NE(q.note.find("rebaseline"), std::string::npos);
}

}  // namespace
}  // namespace fingerbench::sim
