// Motion on the real hand: per-cycle step limits from the pucks' MCV/MOV, trajectories refused
// before anything moves, the first waypoint approached within the limits, and --no-home refused
// on a hand whose positions are outside the homed range.
#include <gtest/gtest.h>

#include "fake_hand.hpp"
#include "fingerbench/core/paper_policy.hpp"
#include "fingerbench/hw/hw_task.hpp"
#include "fingerbench/hw/loopback_bus.hpp"
#include "fingerbench/hw/motion_limits.hpp"

namespace fingerbench::hw {
namespace {

TEST(MotionLimits, StepsPerCycleFromTheVelocities) {
  // MCV = MOV = 200 counts/ms (fact sheet 2.8) at 30 Hz: 200 * 33.33 ms = 6666 counts.
  const StepLimits l = step_limits(200, 200, 30.0);
  EXPECT_EQ(l.close[0], 6666);
  EXPECT_EQ(l.open[3], 6666);
  EXPECT_EQ(step_limits(200, 50, 200.0).open[1], 250);
  EXPECT_THROW(step_limits(0, 200, 30.0), std::invalid_argument);
}

TEST(MotionLimits, ATrajectoryBeyondTheLimitsIsRefusedNamingTheWaypoint) {
  const StepLimits l = step_limits(200, 100, 30.0);  // close 6666, open 3333 per cycle
  const std::vector<core::MotorCounts> ok = {{0, 0, 0, 0}, {6666, 0, 0, 0}, {3333, 0, 0, 0}};
  EXPECT_NO_THROW(check_trajectory_steps(ok, l, "ok.csv"));
  const std::vector<core::MotorCounts> opens = {{9000, 9000, 9000, 0}, {9000, 5666, 9000, 0}};
  try {
    check_trajectory_steps(opens, l, "t.csv");
    FAIL() << "accepted an opening step of 3334 counts";
  } catch (const TrajectoryRefused& e) {
    EXPECT_STREQ(e.what(),
                 "t.csv: waypoint 2 (line 3): F2 steps -3334 counts in one cycle, more than the "
                 "3333 its open velocity allows (nothing was moved)");
  }
  EXPECT_EQ(limit_step({0, 9000, 0, 0}, {10000, 0, 5, 0}, l),
            (core::MotorCounts{6666, 5667, 5, 0}));
}

// Every SET P the pucks received, per motor.
struct RecordingModel final : testing::FakeHandModel {
  std::array<std::vector<std::int32_t>, 4> targets;
  void command_position(int m, std::int32_t c) override {
    targets[static_cast<std::size_t>(m)].push_back(c);
    FakeHandModel::command_position(m, c);
  }
};

TEST(MotionLimits, TheFirstWaypointIsApproachedWithinTheLimitsBeforeTheTask) {
  RecordingModel model;
  PuckEmulator emulator(model);
  LoopbackBus bus;
  auto port = bus.open_port();
  bus.attach(emulator);
  BarrettHand hand(*port, testing::fast_config());
  hand.start();  // HI: every motor at 0
  for (auto& pad : model.kpa) pad.fill(20.0);
  core::Thresholds t;
  for (auto& f : t.finger) f = {10.0, 5.0, 15.0};
  core::PaperPolicy policy(t);
  core::NullEventSink events;
  core::TaskConfig task;
  task.tactile_rate_hz = 200.0;  // 1000 counts per cycle
  RtConfig rt;
  rt.realtime = false;
  const std::vector<core::MotorCounts> trajectory = {{4500, 3000, 1000, 200},
                                                     {5000, 3500, 1500, 200}};
  const HwRunResult r = run_hw_task(hand, policy, trajectory, events, task, rt);
  bus.detach(emulator);
  EXPECT_EQ(r.outcome.end, core::TaskEnd::Completed);
  const auto& f1 = model.targets[0];
  ASSERT_GE(f1.size(), 6u);
  // 0 -> 4500 in steps of at most 1000: 1000, 2000, 3000, 4000, 4500, then the task's rounds.
  EXPECT_EQ(std::vector<std::int32_t>(f1.begin(), f1.begin() + 5),
            (std::vector<std::int32_t>{1000, 2000, 3000, 4000, 4500}));
  std::int32_t previous = 0;
  for (const std::int32_t c : f1) {
    EXPECT_LE(std::abs(c - previous), 1000);
    previous = c;
  }
  EXPECT_EQ(model.counts[0], 5000);
}

TEST(MotionLimits, NoHomeIsRefusedWhenAPositionIsOutsideTheHomedRange) {
  BarrettHandConfig c = testing::fast_config();
  c.initialise = false;
  {
    testing::FakeHandModel model;  // 1000, 2000, 3000, 500: inside 0..199000 / 0..35840
    PuckEmulator emulator(model);
    LoopbackBus bus;
    auto port = bus.open_port();
    bus.attach(emulator);
    BarrettHand hand(*port, c);
    EXPECT_NO_THROW(hand.start());
    EXPECT_EQ(model.homed[0], 0);
    bus.detach(emulator);
  }
  testing::FakeHandModel model;
  model.counts[2] = -3000;  // plausible for an encoder, but not a homed finger
  PuckEmulator emulator(model);
  LoopbackBus bus;
  auto port = bus.open_port();
  bus.attach(emulator);
  BarrettHand hand(*port, c);
  try {
    hand.start();
    FAIL() << "started an unhomed hand with --no-home";
  } catch (const HandStartupError& e) {
    EXPECT_NE(std::string(e.what()).find("puck 13 (F3): position -3000 is outside the homed range"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(model.mt[2] == 0) << "torque was set on an unhomed hand";
  bus.detach(emulator);
}

}  // namespace
}  // namespace fingerbench::hw
