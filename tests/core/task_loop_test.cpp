// The task loop on a scripted in-memory hand: what it commands, what it counts and how each task
// ends (task_loop.hpp).
#include "fingerbench/core/task_loop.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "fingerbench/core/paper_policy.hpp"
#include "scripted_hand.hpp"

namespace fingerbench::core {
namespace {

using testing::ManualClock;
using testing::RecordingSink;
using testing::ScriptedHand;
using testing::trajectory;

constexpr double kPeriod = 1.0 / 30.0;

Thresholds band() { return fingerbench::core::testing::band_thresholds(); }

// Ticks the loop on its own schedule until it ends (or max_ticks, to keep a broken loop finite).
void run(TaskLoop& loop, int max_ticks = 1000) {
  for (int i = 0; i < max_ticks && loop.tick(loop.next_tick_s()); ++i) {
  }
}

TEST(TaskLoop, CompletesATrajectoryCommandingEveryWaypointInOrder) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 25.0, 25.0});
  PaperPolicy policy(band());
  RecordingSink sink;
  const auto path = trajectory(3);
  TaskLoop loop(hand, policy, path, sink);
  loop.start(2.0);
  run(loop);
  const TaskOutcome& out = loop.outcome();
  EXPECT_EQ(out.end, TaskEnd::Completed);
  EXPECT_EQ(out.finger, 0);
  EXPECT_EQ(out.waypoints_done, 3u);
  EXPECT_EQ(out.ticks, 4u);  // 3 waypoints, each checked on the following frame
  EXPECT_NEAR(out.time_s, 2.0 + 3 * kPeriod, 1e-12);
  EXPECT_EQ(out.readjustments, (std::array<std::uint32_t, 3>{0, 0, 0}));
  EXPECT_EQ(out.pressures_kpa, (FingerValues{25.0, 25.0, 25.0}));
  ASSERT_EQ(hand.command_count(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(hand.command(i), path[i]) << i;
  EXPECT_EQ(hand.make_safe_count(), 1);
  EXPECT_TRUE(loop.finished());
  // Once ended, further ticks do nothing.
  EXPECT_FALSE(loop.tick(10.0));
  EXPECT_EQ(hand.command_count(), 3u);
  EXPECT_EQ(hand.make_safe_count(), 1);
}

TEST(TaskLoop, ReadjustmentsRaiseTheHandsTorqueAndAreCountedPerFinger) {
  ScriptedHand hand;
  // F2 squeezes 100 kPa per N*m: from 15 kPa, three 0.02 N*m increments reach 21 kPa.
  hand.follow_torque({25.0, 15.0, 25.0}, 100.0);
  PaperPolicy policy(band());
  RecordingSink sink;
  const auto path = trajectory(2);
  TaskLoop loop(hand, policy, path, sink);
  loop.start(0.0);
  run(loop);
  const TaskOutcome& out = loop.outcome();
  EXPECT_EQ(out.end, TaskEnd::Completed);
  EXPECT_EQ(out.readjustments, (std::array<std::uint32_t, 3>{0, 3, 0}));
  EXPECT_NEAR(hand.torque_limit(2), 0.16, 1e-12);
  EXPECT_NEAR(hand.torque_limit(1), 0.10, 1e-12);
  EXPECT_NEAR(out.pressures_kpa[1], 21.0, 1e-9);
  EXPECT_EQ(out.waypoints_done, 2u);
  EXPECT_EQ(out.ticks, 6u);  // advance, 3 readjustment frames, accept + advance, complete
}

TEST(TaskLoop, IncrementsAreClippedAtTheTorqueCeilingAndCountedAsSaturated) {
  ScriptedHand hand;
  // F2 would need 0.16 N*m to reach its readjustment threshold; the ceiling is 0.13 N*m.
  hand.follow_torque({25.0, 15.0, 25.0}, 100.0);
  PaperPolicy policy(band());
  RecordingSink sink;
  const auto path = trajectory(2);
  TaskConfig config;
  config.max_torque_nm = 0.13;
  TaskLoop loop(hand, policy, path, sink, config);
  loop.start(0.0);
  run(loop);
  const TaskOutcome& out = loop.outcome();
  // 0.10 -> 0.12 is applied whole, the next increment only up to 0.13, the rest not at all.
  EXPECT_NEAR(hand.torque_limit(2), 0.13, 1e-12);
  EXPECT_LE(hand.torque_limit(2), 0.13 + 1e-15);
  EXPECT_GT(out.saturated_increments[1], 0u);
  EXPECT_EQ(out.readjustments[1] - out.saturated_increments[1], 1u);
  EXPECT_EQ(out.saturated_increments[0] + out.saturated_increments[2], 0u);
  EXPECT_LT(hand.pressure_kpa(2), 20.0);  // the saturated finger stays below its threshold
}

TEST(TaskLoop, RejectsANonPositiveTorqueCeiling) {
  ScriptedHand hand;
  PaperPolicy policy(band());
  RecordingSink sink;
  TaskConfig config;
  config.max_torque_nm = 0.0;
  EXPECT_THROW(TaskLoop(hand, policy, trajectory(1), sink, config), std::invalid_argument);
}

TEST(TaskLoop, WeakContactStopNamesTheFingerAndStopsCommanding) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 9.0, 25.0});  // F2 below safety, and increments will not help
  PaperPolicy policy(band());
  RecordingSink sink;
  const auto path = trajectory(5);
  TaskLoop loop(hand, policy, path, sink);
  loop.start(0.0);
  run(loop);
  const TaskOutcome& out = loop.outcome();
  EXPECT_EQ(out.end, TaskEnd::WeakContactStop);
  EXPECT_EQ(out.finger, 2);
  EXPECT_EQ(out.waypoints_done, 1u);
  EXPECT_EQ(out.readjustments, (std::array<std::uint32_t, 3>{0, 3, 0}));
  EXPECT_EQ(out.pressures_kpa, (FingerValues{25.0, 9.0, 25.0}));
  EXPECT_EQ(hand.command_count(), 1u);
  EXPECT_EQ(hand.make_safe_count(), 1);
  ASSERT_FALSE(sink.events.empty());
  EXPECT_EQ(sink.events.back().action, Action::Stop);
  EXPECT_EQ(sink.events.back().reason, Reason::WeakContact);
}

TEST(TaskLoop, PressureChangeStopNamesTheFinger) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 25.0, 25.0});
  PaperPolicy policy(band());
  RecordingSink sink;
  const auto path = trajectory(5);
  TaskLoop loop(hand, policy, path, sink);
  loop.start(0.0);
  ASSERT_TRUE(loop.tick(loop.next_tick_s()));
  ASSERT_TRUE(loop.tick(loop.next_tick_s()));
  hand.set_pressures({30.0, 25.0, 50.0});  // F3 jumps by 25 kPa: the ball rolled
  EXPECT_FALSE(loop.tick(loop.next_tick_s()));
  EXPECT_EQ(loop.outcome().end, TaskEnd::PressureChangeStop);
  EXPECT_EQ(loop.outcome().finger, 3);
  EXPECT_EQ(loop.outcome().waypoints_done, 2u);
  EXPECT_EQ(loop.outcome().ticks, 3u);
}

TEST(TaskLoop, TimesOutAfterTheConfiguredTaskTime) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 25.0, 25.0});
  PaperPolicy policy(band());
  RecordingSink sink;
  const auto path = trajectory(60);  // 2 s of waypoints at 30 Hz
  TaskLoop loop(hand, policy, path, sink, TaskConfig{.tactile_rate_hz = 30.0, .timeout_s = 0.5});
  loop.start(1.0);
  run(loop);
  const TaskOutcome& out = loop.outcome();
  EXPECT_EQ(out.end, TaskEnd::Timeout);
  EXPECT_EQ(out.finger, 0);
  EXPECT_GE(out.time_s - 1.0, 0.5);
  EXPECT_LT(out.time_s - 1.0, 0.5 + kPeriod);
  EXPECT_LT(out.waypoints_done, 60u);
  EXPECT_EQ(out.waypoints_done, out.ticks);  // one waypoint per frame while all is well
  EXPECT_EQ(hand.make_safe_count(), 1);
}

TEST(TaskLoop, AHandFaultEndsTheTaskBeforeThePolicyIsAsked) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 25.0, 25.0});
  PaperPolicy policy(band());
  RecordingSink sink;
  const auto path = trajectory(5);
  TaskLoop loop(hand, policy, path, sink);
  loop.start(0.0);
  ASSERT_TRUE(loop.tick(loop.next_tick_s()));
  ASSERT_TRUE(loop.tick(loop.next_tick_s()));
  const std::size_t events_before = sink.events.size();
  hand.set_fault({HandFault::PuckSilent, 2});
  EXPECT_FALSE(loop.tick(loop.next_tick_s()));
  const TaskOutcome& out = loop.outcome();
  EXPECT_EQ(out.end, TaskEnd::Fault);
  EXPECT_EQ(out.fault.fault, HandFault::PuckSilent);
  EXPECT_EQ(out.fault.motor, 2);
  EXPECT_EQ(out.waypoints_done, 2u);
  EXPECT_EQ(sink.events.size(), events_before);
  EXPECT_EQ(hand.command_count(), 2u);
  EXPECT_EQ(hand.make_safe_count(), 1);
}

// Records what the loop shows a policy; advances every frame.
class SpyPolicy final : public Policy {
 public:
  std::string_view name() const noexcept override { return "spy"; }
  void reset(const Observation& initial) override { seen.push_back(initial); }
  Command tick(const Observation& obs, EventSink&) override {
    seen.push_back(obs);
    Command cmd;
    cmd.advance = true;
    cmd.torque_delta_nm = {0.0, -0.01, 0.0};  // a decrease is applied but not a readjustment
    if (obs.waypoints_done == obs.waypoint_count) cmd.verdict = Verdict::Completed;
    return cmd;
  }
  std::vector<Observation> seen;
};

TEST(TaskLoop, ThePolicySeesTheHandsStateAndItsCommandsAreApplied) {
  ScriptedHand hand;
  hand.set_pressures({11.0, 22.0, 33.0});
  SpyPolicy policy;
  RecordingSink sink;
  const auto path = trajectory(2);
  TaskLoop loop(hand, policy, path, sink);
  loop.start(0.0);
  run(loop);
  ASSERT_EQ(policy.seen.size(), 4u);  // reset + 3 ticks
  for (std::size_t i = 0; i < policy.seen.size(); ++i) {
    const Observation& o = policy.seen[i];
    EXPECT_EQ(o.finger_max_kpa, (FingerValues{11.0, 22.0, 33.0})) << i;
    EXPECT_EQ(o.waypoint_count, 2u);
    ASSERT_NE(o.frame, nullptr);
    EXPECT_EQ(o.layout, &hand.tactile_layout());
    if (i > 0) {
      EXPECT_GT(o.seq, policy.seen[i - 1].seq);
    }
  }
  EXPECT_EQ(policy.seen[1].waypoints_done, 0u);
  EXPECT_EQ(policy.seen[2].waypoints_done, 1u);
  EXPECT_EQ(policy.seen[2].positions, path[0]);  // the commanded waypoint, reached
  EXPECT_NEAR(policy.seen[2].torque_limit_nm[1], 0.09, 1e-12);
  EXPECT_NEAR(policy.seen[2].time_s, kPeriod, 1e-12);
  EXPECT_EQ(loop.outcome().end, TaskEnd::Completed);
  EXPECT_EQ(loop.outcome().readjustments, (std::array<std::uint32_t, 3>{0, 0, 0}));
  EXPECT_NEAR(hand.torque_limit(2), 0.07, 1e-12);
}

TEST(TaskLoop, TicksAreDueAtTheTactileRateFromTheStart) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 25.0, 25.0});
  OpenLoopPolicy policy;
  NullEventSink sink;
  const auto path = trajectory(10);
  TaskLoop loop(hand, policy, path, sink, TaskConfig{.tactile_rate_hz = 50.0});
  loop.start(3.0);
  EXPECT_EQ(loop.next_tick_s(), 3.0);
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(loop.tick(loop.next_tick_s()));
    EXPECT_NEAR(loop.next_tick_s(), 3.0 + 0.02 * i, 1e-12) << i;
  }
}

TEST(TaskLoop, RejectsANonPositiveRateOrTimeout) {
  ScriptedHand hand;
  OpenLoopPolicy policy;
  NullEventSink sink;
  const auto path = trajectory(1);
  EXPECT_THROW(TaskLoop(hand, policy, path, sink, TaskConfig{.tactile_rate_hz = 0.0}),
               std::invalid_argument);
  EXPECT_THROW(TaskLoop(hand, policy, path, sink, TaskConfig{.timeout_s = -1.0}),
               std::invalid_argument);
}

TEST(RunTask, PacesTheLoopWithTheClockAndMakesTheHandSafe) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 25.0, 25.0});
  PaperPolicy policy(band());
  RecordingSink sink;
  ManualClock clock(7.0);
  const auto path = trajectory(3);
  const TaskOutcome out = run_task(hand, clock, policy, path, sink);
  EXPECT_EQ(out.end, TaskEnd::Completed);
  EXPECT_EQ(out.ticks, 4u);
  ASSERT_EQ(clock.sleeps().size(), 3u);  // between the 4 ticks
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(clock.sleeps()[i], 7.0 + static_cast<double>(i + 1) * kPeriod, 1e-12);
  EXPECT_NEAR(out.time_s, 7.0 + 3 * kPeriod, 1e-12);
  EXPECT_EQ(hand.make_safe_count(), 1);
}

TEST(RunTask, EndsWithTheFirstStopAndReportsIt) {
  ScriptedHand hand;
  hand.set_pressures({25.0, 25.0, 8.0});  // F3 never gets enough
  PaperPolicy policy(band());
  RecordingSink sink;
  ManualClock clock;
  const auto path = trajectory(3);
  const TaskOutcome out = run_task(hand, clock, policy, path, sink);
  EXPECT_EQ(out.end, TaskEnd::WeakContactStop);
  EXPECT_EQ(out.finger, 3);
  EXPECT_EQ(out.readjustments[2], 3u);
  EXPECT_EQ(hand.make_safe_count(), 1);
  EXPECT_STREQ(to_string(out.end), to_string(TaskEnd::WeakContactStop));
}

}  // namespace
}  // namespace fingerbench::core
