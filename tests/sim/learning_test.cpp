// The paper's threshold learning in simulation, on a tiny budget: one manipulation (the tin
// translated 5 mm along the palm's +y, which drops it at the measured minimum thresholds; along
// -y it has held at them since the worm holds a finger driven open), one seed, few bisection
// steps and rounds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/threshold_learning.hpp"

namespace fingerbench::sim {
namespace {

LearningOptions tiny_budget() {
  LearningOptions o;
  o.scenario = "default";
  o.object = "tin";
  o.manipulations = {default_manipulations().at(1)};
  o.seeds = {0};
  o.torque_bisection_steps = 3;
  o.max_raise_rounds = 4;
  o.readjust_lower_fraction = 0.5;
  return o;
}

TrialRequest set_trial(const LearningOptions& o, const core::Thresholds& t) {
  TrialRequest r;
  r.scenario = o.scenario;
  r.overrides = {{"object", o.object}, {"task.timeout_s", "20"}};
  const Manipulation& m = o.manipulations.front();
  r.overrides.insert(r.overrides.end(), m.overrides.begin(), m.overrides.end());
  const Overrides th = threshold_overrides(t);
  r.overrides.insert(r.overrides.end(), th.begin(), th.end());
  r.overrides.emplace_back("policy", o.policy);
  r.seed = o.seeds.front();
  return r;
}

class TinyLearning : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = std::make_unique<LearningResult>(learn_thresholds(tiny_budget()));
  }
  static void TearDownTestSuite() { result_.reset(); }
  static std::unique_ptr<LearningResult> result_;
};
std::unique_ptr<LearningResult> TinyLearning::result_;

TEST_F(TinyLearning, ThresholdsAreFiniteOrderedAndRaisedFromTheMeasuredMinimum) {
  const LearningResult& r = *result_;
  EXPECT_GT(r.holding_torque_nm, 0.0);
  EXPECT_LE(r.holding_torque_nm, load_scenario("default").hand.grasp_torque_nm);
  for (std::size_t f = 0; f < core::kFingerCount; ++f) {
    const core::FingerThresholds& init = r.initial.finger[f];
    const core::FingerThresholds& learned = r.learned.finger[f];
    EXPECT_DOUBLE_EQ(init.safety_kpa, r.holding_pressure_kpa[f]) << "F" << f + 1;
    EXPECT_NEAR(init.readjust_kpa, 1.5 * init.safety_kpa, 0.01) << "F" << f + 1;
    EXPECT_TRUE(std::isfinite(learned.safety_kpa) && std::isfinite(learned.readjust_kpa));
    EXPECT_GT(learned.safety_kpa, r.learned.contact_floor_kpa) << "F" << f + 1;
    EXPECT_LE(learned.safety_kpa, learned.readjust_kpa) << "F" << f + 1;
    EXPECT_GE(learned.safety_kpa, init.safety_kpa) << "F" << f + 1;
  }
  EXPECT_TRUE(core::threshold_error(r.learned).empty()) << core::threshold_error(r.learned);
}

TEST_F(TinyLearning, FollowsThePapersStagesAndCountsEveryTrial) {
  const LearningResult& r = *result_;
  ASSERT_TRUE(r.safety_converged) << "no raised set passed within the tiny budget";
  ASSERT_FALSE(r.sets.empty());
  int set_trials = 0;
  std::size_t first_pass = r.sets.size();
  for (std::size_t i = 0; i < r.sets.size(); ++i) {
    const SetRecord& s = r.sets[i];
    set_trials += s.trials;
    EXPECT_GE(s.trials, 1);
    if (s.stage == "raise") {
      // Raising stops at the first passing set; every earlier one failed.
      EXPECT_LT(i, first_pass) << "a raise set after the passing one";
      if (s.failures == 0) first_pass = i;
    } else {
      EXPECT_EQ(s.stage, "lower");
      EXPECT_GT(i, first_pass) << "lowering before safety was established";
      // Safety stays where raising left it; readjust only goes down.
      for (std::size_t f = 0; f < core::kFingerCount; ++f) {
        EXPECT_DOUBLE_EQ(s.thresholds.finger[f].safety_kpa, r.learned.finger[f].safety_kpa);
        EXPECT_LT(s.thresholds.finger[f].readjust_kpa,
                  r.sets[first_pass].thresholds.finger[f].readjust_kpa);
      }
    }
  }
  EXPECT_EQ(r.set_trials, set_trials);
  EXPECT_EQ(r.total_trials(), r.probe_trials + set_trials);
  EXPECT_GE(r.probe_trials, 2);  // the scenario's torque and the low end, at least
  // The learned thresholds are those of the last passing set.
  const SetRecord* last_good = nullptr;
  for (const SetRecord& s : r.sets)
    if (s.failures == 0) last_good = &s;
  ASSERT_NE(last_good, nullptr);
  for (std::size_t f = 0; f < core::kFingerCount; ++f)
    EXPECT_DOUBLE_EQ(last_good->thresholds.finger[f].readjust_kpa,
                     r.learned.finger[f].readjust_kpa);
}

TEST_F(TinyLearning, LearnedThresholdsKeepTheTrialTheInitialOnesFailed) {
  const LearningResult& r = *result_;
  const LearningOptions o = tiny_budget();
  ASSERT_TRUE(r.safety_converged);
  ASSERT_EQ(r.sets.front().failures, 1) << "precondition: the minimum thresholds should fail";
  const TrialResult initial = run_trial(set_trial(o, r.initial));
  const TrialResult learned = run_trial(set_trial(o, r.learned));
  EXPECT_FALSE(learning_failure(initial, o).empty());
  EXPECT_EQ(learning_failure(learned, o), "") << to_string(learned.outcome);
  EXPECT_NE(learned.outcome, TrialOutcome::Dropped);
}

TEST(ThresholdLearning, LearnedValuesSurviveTheFileAndTheScenarioOverrides) {
  core::Thresholds t = load_scenario("default").thresholds;
  t.finger[0] = {13.68, 10.94, 15.0};
  t.finger[1] = {29.05, 23.24, 15.0};
  t.finger[2] = {46.14, 36.91, 20.0};
  const std::filesystem::path file =
      std::filesystem::path(FINGERBENCH_BINARY_DIR) / "learning_test_thresholds.yaml";
  io::write_thresholds_file(file, t);
  const core::Thresholds from_file = io::read_thresholds_file(file);
  std::vector<std::string> texts;
  for (const auto& [k, v] : threshold_overrides(t)) texts.push_back(k + "=" + v);
  const core::Thresholds from_scenario = load_scenario("default", texts).thresholds;
  for (std::size_t f = 0; f < core::kFingerCount; ++f) {
    for (const core::Thresholds* read : {&from_file, &from_scenario}) {
      EXPECT_EQ(read->finger[f].readjust_kpa, t.finger[f].readjust_kpa);
      EXPECT_EQ(read->finger[f].safety_kpa, t.finger[f].safety_kpa);
      EXPECT_EQ(read->finger[f].change_kpa, t.finger[f].change_kpa);
    }
  }
  EXPECT_EQ(from_scenario.max_readjustments, t.max_readjustments);
  std::filesystem::remove(file);
}

// What `hw run --thresholds` and the replay read: every shipped file, header comment included.
TEST(ThresholdLearning, ShippedThresholdFilesReadAndValidate) {
  const std::filesystem::path dir = std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "thresholds";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const core::Thresholds t = io::read_thresholds_file(entry.path());
    EXPECT_TRUE(core::threshold_error(t).empty()) << entry.path();
    for (const core::FingerThresholds& f : t.finger) EXPECT_LE(f.safety_kpa, f.readjust_kpa);
  }
  EXPECT_GE(files, 1);
}

TEST(ThresholdLearning, JudgesTrialsAsThePaperDoes) {
  LearningOptions o;
  o.slip_tolerance_mm = 2.0;
  TrialResult r;
  r.outcome = TrialOutcome::Completed;
  r.metrics.slip_mm = 1.0;
  EXPECT_EQ(learning_failure(r, o), "");
  r.metrics.slip_mm = 2.5;
  EXPECT_NE(learning_failure(r, o).find("slip"), std::string::npos);
  r.metrics.slip_mm = 0.0;
  r.metrics.contact_breaks[2] = 1;
  EXPECT_NE(learning_failure(r, o).find("F3"), std::string::npos);
  o.contact_break_fails = false;
  EXPECT_EQ(learning_failure(r, o), "");
  r.outcome = TrialOutcome::WeakContactStop;
  EXPECT_EQ(learning_failure(r, o), "");  // the paper counts only slip and contact breaks
  o.stop_fails = true;
  EXPECT_NE(learning_failure(r, o), "");
  r.outcome = TrialOutcome::Dropped;
  EXPECT_EQ(learning_failure(r, o), "dropped");
}

TEST(ThresholdLearning, RejectsBadOptionsBeforeAnyTrial) {
  LearningOptions o = tiny_budget();
  o.manipulations.clear();
  EXPECT_THROW(learn_thresholds(o), std::invalid_argument);
  o = tiny_budget();
  o.safety_raise_factor = 1.0;
  EXPECT_THROW(learn_thresholds(o), std::invalid_argument);
  o = tiny_budget();
  o.object = "no-such-object";
  EXPECT_ANY_THROW(learn_thresholds(o));
}

}  // namespace
}  // namespace fingerbench::sim
