// Every branch of the paper's finger readjustment state machine (paper section 4 and the contract
// in paper_policy.hpp), driven frame by frame with scripted per-finger pressures.
#include "fingerbench/core/paper_policy.hpp"

#include <gtest/gtest.h>

#include <tuple>
#include <vector>

#include "scripted_hand.hpp"

namespace fingerbench::core {
namespace {

using testing::RecordingSink;
using Step = std::tuple<int, Action, Reason>;  // finger (0 = none), action, reason

// Every finger: readjust below 20 kPa, stop below 10 kPa when increments are spent, stop on a
// jump of more than 15 kPa; 3 increments of 0.02 N*m per planner step; contact from 1 kPa.
Thresholds band() { return fingerbench::core::testing::band_thresholds(); }

constexpr FingerValues kGood{25.0, 25.0, 25.0};

// Plays the task loop's part: counts waypoints, applies torque deltas, numbers frames.
class Driver {
 public:
  Driver(Policy& policy, std::size_t waypoints) : policy_(policy), count_(waypoints) {}

  void reset(const FingerValues& p) {
    done_ = 0;
    policy_.reset(observation(p));
  }
  Command tick(const FingerValues& p) {
    sink.clear();
    const Command cmd = policy_.tick(observation(p), sink);
    if (cmd.advance) ++done_;
    for (std::size_t f = 0; f < kFingerCount; ++f) torque_nm_[f] += cmd.torque_delta_nm[f];
    return cmd;
  }
  std::vector<Step> steps() const {
    std::vector<Step> out;
    for (const Event& e : sink.events) out.emplace_back(e.finger, e.action, e.reason);
    return out;
  }
  std::size_t done() const { return done_; }
  const FingerValues& torque_nm() const { return torque_nm_; }

  RecordingSink sink;

 private:
  Observation observation(const FingerValues& p) {
    Observation obs;
    obs.time_s = static_cast<double>(seq_) / 30.0;
    obs.seq = seq_++;
    obs.finger_max_kpa = p;
    obs.torque_limit_nm = torque_nm_;
    obs.waypoints_done = done_;
    obs.waypoint_count = count_;
    return obs;
  }

  Policy& policy_;
  std::size_t count_;
  std::size_t done_ = 0;
  std::uint64_t seq_ = 0;
  FingerValues torque_nm_{0.1, 0.1, 0.1};
};

const Step kAdvance{0, Action::Advance, Reason::PlannerStep};
Step accept(int f) { return {f, Action::Accept, Reason::AboveReadjust}; }
Step readjust(int f) { return {f, Action::Readjust, Reason::BelowReadjust}; }

// A policy and driver that have executed the first waypoint from a good initial grasp.
struct Started {
  explicit Started(std::size_t waypoints = 5, const Thresholds& t = band(),
                   const PaperOptions& o = {})
      : policy(t, o), driver(policy, waypoints) {
    driver.reset(kGood);
    first = driver.tick(kGood);
  }
  PaperPolicy policy;
  Driver driver;
  Command first;
};

TEST(PaperPolicy, FirstFrameExecutesTheFirstWaypointWithoutChecking) {
  Started s;
  EXPECT_TRUE(s.first.advance);
  EXPECT_EQ(s.first.verdict, Verdict::Continue);
  EXPECT_EQ(s.driver.steps(), std::vector<Step>{kAdvance});
  EXPECT_EQ(s.driver.sink.events[0].value, 1.0);  // the waypoint number
}

TEST(PaperPolicy, SufficientPressureChecksF1F2F3ThenAdvancesInTheSameFrame) {
  Started s;
  const Command cmd = s.driver.tick(kGood);
  EXPECT_TRUE(cmd.advance);
  EXPECT_EQ(cmd.torque_delta_nm, FingerValues{});
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{accept(1), accept(2), accept(3), kAdvance}));
  // Events carry the frame's pressures and the waypoint count.
  EXPECT_EQ(s.driver.sink.events[1].pressures_kpa, kGood);
  EXPECT_EQ(s.driver.sink.events[1].waypoint, 1u);
}

TEST(PaperPolicy, CompletesAfterTheLastWaypointHasBeenChecked) {
  Started s(2);
  s.driver.tick(kGood);  // check waypoint 1, command waypoint 2
  ASSERT_EQ(s.driver.done(), 2u);
  const Command cmd = s.driver.tick(kGood);
  EXPECT_FALSE(cmd.advance);
  EXPECT_EQ(cmd.verdict, Verdict::Completed);
  EXPECT_EQ(s.driver.steps(),
            (std::vector<Step>{
                accept(1), accept(2), accept(3), {0, Action::Complete, Reason::LastWaypoint}}));
}

TEST(PaperPolicy, WithoutWaypointsTheTaskIsCompleteAtOnce) {
  PaperPolicy policy(band());
  Driver d(policy, 0);
  d.reset(kGood);
  EXPECT_EQ(d.tick(kGood).verdict, Verdict::Completed);
}

TEST(PaperPolicy, ExactlyAtTheReadjustmentThresholdIsSufficient) {
  Started s;
  s.driver.tick({20.0, 20.0, 20.0});
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{accept(1), accept(2), accept(3), kAdvance}));
}

TEST(PaperPolicy, LowPressureGetsOneIncrementPerFrameAndHoldsThePlanner) {
  Started s;
  const Command cmd = s.driver.tick({25.0, 15.0, 25.0});
  EXPECT_FALSE(cmd.advance);
  EXPECT_EQ(cmd.verdict, Verdict::Continue);
  EXPECT_EQ(cmd.torque_delta_nm, (FingerValues{0.0, 0.02, 0.0}));
  // F3 is not looked at while F2 is being readjusted.
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{accept(1), readjust(2)}));
  // The event reports the torque limit after the increment.
  EXPECT_NEAR(s.driver.sink.events[1].value, 0.12, 1e-12);
}

TEST(PaperPolicy, RecoveredAfterTwoIncrementsGoesOnToTheNextFinger) {
  Started s;
  s.driver.tick({15.0, 25.0, 25.0});
  EXPECT_EQ(s.driver.steps(), std::vector<Step>{readjust(1)});
  s.driver.tick({17.0, 25.0, 25.0});
  // The same finger is checked again; the other fingers are not.
  EXPECT_EQ(s.driver.steps(), std::vector<Step>{readjust(1)});
  const Command cmd = s.driver.tick({21.0, 25.0, 25.0});
  EXPECT_TRUE(cmd.advance);
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{accept(1), accept(2), accept(3), kAdvance}));
  EXPECT_NEAR(s.driver.torque_nm()[0], 0.14, 1e-12);
  EXPECT_EQ(s.driver.done(), 2u);
}

TEST(PaperPolicy, IncrementsSpentAboveSafetyContinuesWithTheNextFinger) {
  Started s;
  for (int i = 0; i < 3; ++i) {
    s.driver.tick({25.0, 25.0, 15.0});
    EXPECT_EQ(s.driver.steps(), (i == 0 ? std::vector<Step>{accept(1), accept(2), readjust(3)}
                                        : std::vector<Step>{readjust(3)}))
        << i;
  }
  const Command cmd = s.driver.tick({25.0, 25.0, 15.0});
  EXPECT_TRUE(cmd.advance);
  EXPECT_EQ(cmd.verdict, Verdict::Continue);
  EXPECT_EQ(cmd.torque_delta_nm, FingerValues{});  // no fourth increment
  EXPECT_EQ(s.driver.steps(),
            (std::vector<Step>{{3, Action::Accept, Reason::MaxReadjustmentsSafe}, kAdvance}));
  EXPECT_EQ(s.driver.sink.events[0].value, 3.0);  // increments spent
  EXPECT_NEAR(s.driver.torque_nm()[2], 0.16, 1e-12);
}

TEST(PaperPolicy, IncrementsSpentExactlyAtSafetyContinues) {
  Thresholds t = band();
  t.max_readjustments = 1;
  Started s(5, t);
  s.driver.tick({10.0, 25.0, 25.0});
  const Command cmd = s.driver.tick({10.0, 25.0, 25.0});
  EXPECT_EQ(cmd.verdict, Verdict::Continue);
  EXPECT_TRUE(cmd.advance);
}

TEST(PaperPolicy, IncrementsSpentBelowSafetyStopsOnWeakContact) {
  Started s;
  FingerValues p{25.0, 12.0, 25.0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.driver.tick(p).verdict, Verdict::Continue);
    p[1] -= 0.5;  // the increments do not help: the pressure keeps falling slowly
  }
  const Command cmd = s.driver.tick(p);  // 10.5 after 3 increments: still above safety
  EXPECT_EQ(cmd.verdict, Verdict::Continue);
  EXPECT_TRUE(cmd.advance);

  // Next planner step: increments are counted afresh and this time the finger ends below safety.
  p = {25.0, 9.0, 25.0};
  for (int i = 0; i < 3; ++i) {
    const Command c = s.driver.tick(p);
    EXPECT_EQ(c.torque_delta_nm[1], 0.02) << i;
  }
  const Command stop = s.driver.tick(p);
  EXPECT_EQ(stop.verdict, Verdict::WeakContact);
  EXPECT_EQ(stop.stop_finger, 2);
  EXPECT_FALSE(stop.advance);
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{{2, Action::Stop, Reason::WeakContact}}));
  EXPECT_EQ(s.driver.sink.events[0].value, 9.0);
}

TEST(PaperPolicy, NoIncrementsAllowedComparesWithSafetyAtOnce) {
  Thresholds t = band();
  t.max_readjustments = 0;
  t.finger[2].safety_kpa = 15.0;
  Started s(5, t);
  const Command cmd = s.driver.tick({25.0, 25.0, 12.0});
  EXPECT_EQ(cmd.verdict, Verdict::WeakContact);
  EXPECT_EQ(cmd.stop_finger, 3);
  EXPECT_EQ(cmd.torque_delta_nm, FingerValues{});
}

TEST(PaperPolicy, FingersAreReadjustedInOrderF1ThenF3) {
  Started s;
  const FingerValues p{15.0, 25.0, 15.0};
  std::vector<int> readjusted;
  for (int i = 0; i < 8; ++i) {
    const Command cmd = s.driver.tick(p);
    for (int f = 0; f < kFingerCount; ++f) {
      if (cmd.torque_delta_nm[static_cast<std::size_t>(f)] > 0.0) readjusted.push_back(f + 1);
    }
    if (cmd.advance) break;
  }
  EXPECT_EQ(readjusted, (std::vector<int>{1, 1, 1, 3, 3, 3}));
  EXPECT_EQ(s.driver.done(), 2u);
}

TEST(PaperPolicy, PressureChangeUpStops) {
  Started s;
  const Command cmd = s.driver.tick({41.0, 25.0, 25.0});  // +16 since the initial grasp
  EXPECT_EQ(cmd.verdict, Verdict::PressureChange);
  EXPECT_EQ(cmd.stop_finger, 1);
  EXPECT_FALSE(cmd.advance);
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{{1, Action::Stop, Reason::PressureChange}}));
  EXPECT_DOUBLE_EQ(s.driver.sink.events[0].value, 16.0);
}

TEST(PaperPolicy, PressureChangeDownStops) {
  Started s;
  const Command cmd = s.driver.tick({25.0, 25.0, 9.0});  // F3 falls by 16
  EXPECT_EQ(cmd.verdict, Verdict::PressureChange);
  EXPECT_EQ(cmd.stop_finger, 3);
  EXPECT_EQ(s.driver.steps(),
            (std::vector<Step>{accept(1), accept(2), {3, Action::Stop, Reason::PressureChange}}));
  EXPECT_DOUBLE_EQ(s.driver.sink.events.back().value, -16.0);
}

TEST(PaperPolicy, ChangeIsMeasuredFromTheLastCheckNotFromTheInitialGrasp) {
  Started s;
  // +10 per planner step: 25 -> 35 -> 45 -> 55 never jumps by more than 15 at once.
  for (double p : {35.0, 45.0, 55.0}) {
    const Command cmd = s.driver.tick({p, 25.0, 25.0});
    EXPECT_EQ(cmd.verdict, Verdict::Continue) << p;
  }
  // A change of exactly the threshold is not "higher than" it.
  EXPECT_EQ(s.driver.tick({70.0, 25.0, 25.0}).verdict, Verdict::Continue);
  EXPECT_EQ(s.driver.tick({85.5, 25.0, 25.0}).verdict, Verdict::PressureChange);
}

TEST(PaperPolicy, ChangeIsAlsoCheckedBetweenReadjustmentFrames) {
  Started s;
  s.driver.tick({12.0, 25.0, 25.0});                      // readjust F1 at 12
  const Command cmd = s.driver.tick({28.0, 25.0, 25.0});  // +16 after one increment
  EXPECT_EQ(cmd.verdict, Verdict::PressureChange);
  EXPECT_EQ(cmd.stop_finger, 1);
}

TEST(PaperPolicy, ChangeOfAFingerIsJudgedAgainstItsOwnThreshold) {
  Thresholds t = band();
  t.finger[1].change_kpa = 30.0;
  Started s(5, t);
  EXPECT_EQ(s.driver.tick({25.0, 50.0, 25.0}).verdict, Verdict::Continue);  // F2: +25 < 30
}

TEST(PaperPolicy, FingersNotInContactAreSkipped) {
  PaperPolicy policy(band());
  Driver d(policy, 5);
  d.reset({25.0, 0.0, 25.0});  // F2 does not touch the object in the initial grasp
  d.tick({25.0, 0.0, 25.0});
  const Command skip = d.tick({25.0, 0.5, 25.0});
  EXPECT_TRUE(skip.advance);
  EXPECT_EQ(skip.torque_delta_nm, FingerValues{});  // a non-contacting finger is not readjusted
  EXPECT_EQ(
      d.steps(),
      (std::vector<Step>{accept(1), {2, Action::Skip, Reason::NotInContact}, accept(3), kAdvance}));
  // When it touches, it is checked from then on; the jump from "no contact" is not a change.
  const Command touch = d.tick({25.0, 30.0, 25.0});
  EXPECT_EQ(touch.verdict, Verdict::Continue);
  EXPECT_EQ(d.steps(), (std::vector<Step>{accept(1), accept(2), accept(3), kAdvance}));
  // ... and from then on its changes count.
  EXPECT_EQ(d.tick({25.0, 10.0, 25.0}).verdict, Verdict::PressureChange);
}

TEST(PaperPolicy, SuddenLossOfContactIsAPressureChangeNotASkip) {
  Started s;
  const Command cmd = s.driver.tick({25.0, 0.0, 25.0});
  EXPECT_EQ(cmd.verdict, Verdict::PressureChange);
  EXPECT_EQ(cmd.stop_finger, 2);
}

TEST(PaperPolicy, SkippingForgetsTheFingersPreviousPressure) {
  Started s(9, band(), PaperOptions{.change_stop = true, .safety_stop = false});
  // F3 fades (small steps, readjustments spent, no safety stop) until it drops below the floor.
  for (double kpa : {15.0, 10.0, 5.0, 1.5}) {
    for (int i = 0; i < 4; ++i)
      ASSERT_EQ(s.driver.tick({25.0, 25.0, kpa}).verdict, Verdict::Continue);
  }
  s.driver.tick({25.0, 25.0, 0.5});
  EXPECT_EQ(
      s.driver.steps(),
      (std::vector<Step>{accept(1), accept(2), {3, Action::Skip, Reason::NotInContact}, kAdvance}));
  // Touching again at 40 kPa is a new contact, not a jump of 39.5 kPa.
  EXPECT_EQ(s.driver.tick({25.0, 25.0, 40.0}).verdict, Verdict::Continue);
}

TEST(PaperPolicy, AblationWithoutChangeStopIgnoresJumps) {
  Started s(5, band(), PaperOptions{.change_stop = false});
  EXPECT_EQ(s.policy.name(), "paper-no-change");
  const Command cmd = s.driver.tick({60.0, 25.0, 2.0});
  EXPECT_EQ(cmd.verdict, Verdict::Continue);
  // F3 is still readjusted: only the change stop is disabled.
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{accept(1), accept(2), readjust(3)}));
}

TEST(PaperPolicy, AblationWithoutChangeStopStillStopsOnWeakContact) {
  Started s(5, band(), PaperOptions{.change_stop = false});
  for (int i = 0; i < 3; ++i) s.driver.tick({25.0, 5.0, 25.0});
  EXPECT_EQ(s.driver.tick({25.0, 5.0, 25.0}).verdict, Verdict::WeakContact);
}

TEST(PaperPolicy, AblationWithoutSafetyStopGoesOnWithAWeakFinger) {
  Started s(5, band(), PaperOptions{.safety_stop = false});
  EXPECT_EQ(s.policy.name(), "paper-no-safety");
  for (double kpa : {17.0, 12.0, 8.0}) {  // three increments that do not help
    EXPECT_EQ(s.driver.tick({kpa, 25.0, 25.0}).verdict, Verdict::Continue);
  }
  const Command cmd = s.driver.tick({5.0, 25.0, 25.0});  // spent and below safety
  EXPECT_EQ(cmd.verdict, Verdict::Continue);
  EXPECT_TRUE(cmd.advance);
  EXPECT_EQ(s.driver.steps(),
            (std::vector<Step>{
                {1, Action::Accept, Reason::WeakContact}, accept(2), accept(3), kAdvance}));
}

TEST(PaperPolicy, AblationWithoutSafetyStopStillStopsOnAChange) {
  Started s(5, band(), PaperOptions{.safety_stop = false});
  EXPECT_EQ(s.driver.tick({25.0, 45.0, 25.0}).verdict, Verdict::PressureChange);
}

TEST(PaperPolicy, NoStopsAblationIsNamed) {
  PaperPolicy policy(band(), PaperOptions{.change_stop = false, .safety_stop = false});
  EXPECT_EQ(policy.name(), "paper-no-stops");
  EXPECT_EQ(PaperPolicy(band()).name(), "paper");
}

TEST(PaperPolicy, ResetStartsTheTaskAgain) {
  Started s;
  ASSERT_EQ(s.driver.tick({60.0, 25.0, 25.0}).verdict, Verdict::PressureChange);
  s.driver.reset({60.0, 25.0, 25.0});
  EXPECT_TRUE(s.driver.tick({60.0, 25.0, 25.0}).advance);
  EXPECT_EQ(s.driver.tick({60.0, 25.0, 25.0}).verdict, Verdict::Continue);  // new baseline
}

TEST(PaperPolicy, RetuneChecksEveryFingerAgainWithTheNewThresholds) {
  Started s;
  s.driver.tick({15.0, 25.0, 25.0});  // F1 being readjusted under the old band
  Thresholds lower = band();
  for (FingerThresholds& f : lower.finger) f = {12.0, 8.0, 15.0};
  Observation now;
  now.finger_max_kpa = {15.0, 25.0, 40.0};
  s.policy.retune(lower, now);
  EXPECT_EQ(s.policy.thresholds().finger[0].readjust_kpa, 12.0);
  // Not an advance: the interrupted planner step is verified again, from the new baseline (F3's
  // 40 kPa is the new previous pressure, so it is no jump).
  const Command cmd = s.driver.tick({15.0, 25.0, 40.0});
  EXPECT_EQ(cmd.verdict, Verdict::Continue);
  EXPECT_EQ(s.driver.steps(), (std::vector<Step>{accept(1), accept(2), accept(3), kAdvance}));
  EXPECT_EQ(s.driver.done(), 2u);
}

TEST(PaperPolicy, RejectsInvalidThresholds) {
  Thresholds t = band();
  t.finger[0].safety_kpa = 30.0;
  EXPECT_THROW(PaperPolicy{t}, InvalidThresholds);
}

TEST(OpenLoopPolicy, NeverReadjustsAndNeverStops) {
  OpenLoopPolicy policy;
  Driver d(policy, 4);
  d.reset(kGood);
  // Weak, jumping and absent pressures: none of them matter to the open-loop baseline.
  const std::vector<FingerValues> frames{
      kGood, {2.0, 0.0, 90.0}, {0.0, 0.0, 0.0}, {139.0, 1.0, 3.0}};
  for (const FingerValues& p : frames) {
    const Command cmd = d.tick(p);
    EXPECT_TRUE(cmd.advance);
    EXPECT_EQ(cmd.verdict, Verdict::Continue);
    EXPECT_EQ(cmd.torque_delta_nm, FingerValues{});
    EXPECT_EQ(d.steps(), std::vector<Step>{kAdvance});
  }
  const Command last = d.tick({0.0, 0.0, 0.0});
  EXPECT_EQ(last.verdict, Verdict::Completed);
  EXPECT_FALSE(last.advance);
  EXPECT_EQ(d.done(), 4u);
}

}  // namespace
}  // namespace fingerbench::core
