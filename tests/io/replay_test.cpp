#include "fingerbench/io/replay.hpp"

#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/io/trajectory.hpp"

namespace fingerbench::io {
namespace {

class CountingSink final : public core::EventSink {
 public:
  void on_event(const core::Event& e) noexcept override { events.push_back(e); }
  std::size_t count(core::Action a) const {
    std::size_t n = 0;
    for (const core::Event& e : events) n += e.action == a ? 1 : 0;
    return n;
  }
  std::vector<core::Event> events;
};

core::Thresholds thresholds() {
  core::Thresholds t;
  t.finger = {{{10, 5, 15}, {10, 5, 15}, {20, 10, 15}}};
  t.max_readjustments = 3;
  t.torque_increment_nm = 0.1;
  return t;
}

// A BH8-280 log whose fingertip pads carry the given per-finger pressures, one frame per entry.
TactileLog make_log(const std::vector<core::FingerValues>& pressures) {
  TactileLog log{"bh8_280", core::TactileLayout::bh8_280(), {}};
  for (std::size_t k = 0; k < pressures.size(); ++k) {
    core::TactileFrame f(log.layout.tactel_count());
    f.time_s = static_cast<double>(k) / 30.0;
    f.seq = 100 + k;
    for (int finger = 1; finger <= 3; ++finger) {
      const core::TactelRange r = log.layout.finger_ranges(finger)[0];
      f.pressures_kpa[r.begin + 5] = pressures[k][static_cast<std::size_t>(finger - 1)];
    }
    log.frames.push_back(f);
  }
  return log;
}

TEST(LogHand, ServesFramesInPlaceAndRecordsCommands) {
  const TactileLog log = make_log({{11, 12, 21}, {13, 14, 23}});
  LogHand hand(log, {0.5, 0.5, 0.5});
  const core::TactileFrame& frame = hand.tactile();
  EXPECT_EQ(frame.seq, 100u);
  hand.select_frame(1);
  EXPECT_EQ(&hand.tactile(), &frame);  // same object, overwritten
  EXPECT_EQ(frame.seq, 101u);
  EXPECT_EQ(frame.pressures_kpa, log.frames[1].pressures_kpa);
  hand.command_positions({1, 2, 3, 4});
  EXPECT_EQ(hand.positions(), (core::MotorCounts{1, 2, 3, 4}));
  ASSERT_EQ(hand.commanded_positions().size(), 1u);
  hand.increment_torque(2, 0.25);
  EXPECT_DOUBLE_EQ(hand.torque_limit(2), 0.75);
  EXPECT_DOUBLE_EQ(hand.torque_limit(1), 0.5);
  EXPECT_THROW(hand.torque_limit(4), std::out_of_range);
  EXPECT_FALSE(hand.fault());
}

TEST(Replay, SteadyGraspCompletesOnTheLastFrame) {
  // N frames, N - 1 waypoints: the first tick advances, every later tick verifies and advances,
  // and the last one verifies the last waypoint.
  const TactileLog log = make_log(std::vector<core::FingerValues>(6, {12, 12, 25}));
  const auto policy = core::make_policy("paper", thresholds());
  const Trajectory trajectory(log.frames.size() - 1, core::MotorCounts{});
  CountingSink sink;
  const ReplayResult r = replay_log(log, *policy, trajectory, sink);
  EXPECT_EQ(r.outcome.end, core::TaskEnd::Completed);
  EXPECT_EQ(r.frames_used, log.frames.size());
  EXPECT_EQ(r.outcome.waypoints_done, trajectory.size());
  EXPECT_EQ(sink.count(core::Action::Advance), trajectory.size());
  EXPECT_EQ(sink.count(core::Action::Readjust), 0u);
}

TEST(Replay, WeakContactStopsAfterTheIncrementsAreSpent) {
  // F2 falls below its safety threshold and stays there.
  std::vector<core::FingerValues> p(3, {12, 12, 25});
  for (int k = 0; k < 6; ++k) p.push_back({12, 4, 25});
  const TactileLog log = make_log(p);
  const auto policy = core::make_policy("paper", thresholds());
  const Trajectory trajectory(20, core::MotorCounts{});
  CountingSink sink;
  const ReplayResult r =
      replay_log(log, *policy, trajectory, sink, {.initial_torque_nm = {1, 1, 1}});
  EXPECT_EQ(r.outcome.end, core::TaskEnd::WeakContactStop);
  EXPECT_EQ(r.outcome.finger, 2);
  EXPECT_EQ(r.outcome.readjustments[1], 3u);
  ASSERT_FALSE(sink.events.empty());
  EXPECT_EQ(sink.events.back().action, core::Action::Stop);
  EXPECT_EQ(sink.events.back().reason, core::Reason::WeakContact);
  // The readjustment events carry the torque limit after the increment, from the initial one.
  std::vector<double> limits;
  for (const core::Event& e : sink.events)
    if (e.action == core::Action::Readjust) limits.push_back(e.value);
  ASSERT_EQ(limits.size(), 3u);
  EXPECT_NEAR(limits.back(), 1.3, 1e-12);
  EXPECT_LT(r.frames_used, log.frames.size());
}

TEST(Replay, ALogThatEndsFirstLeavesTheTaskRunning) {
  const TactileLog log = make_log(std::vector<core::FingerValues>(4, {12, 12, 25}));
  const auto policy = core::make_policy("paper", thresholds());
  const Trajectory trajectory(10, core::MotorCounts{});
  CountingSink sink;
  const ReplayResult r = replay_log(log, *policy, trajectory, sink);
  EXPECT_TRUE(r.log_ended());
  EXPECT_EQ(r.frames_used, 4u);
  EXPECT_EQ(r.outcome.waypoints_done, 4u);
}

TEST(Replay, EmptyLogIsRejected) {
  const TactileLog log = make_log({});
  const auto policy = core::make_policy("paper", thresholds());
  CountingSink sink;
  EXPECT_THROW(replay_log(log, *policy, {}, sink), std::invalid_argument);
}

TEST(Replay, ShippedExampleEndsInWeakContactAfterReadjustments) {
  // examples/make_example_log.py scripts: F2 recovers after a few increments, F3 spends its
  // increments above safety and goes on, F1 loses contact and stops the task.
  const std::filesystem::path examples = std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "examples";
  const TactileLog log = read_tactile_log(examples / "cylinder-weak-contact.csv");
  EXPECT_EQ(log.layout_name, "pps_robotouch");
  const core::Thresholds t = read_thresholds_file(examples / "thresholds-cylinder.yaml");
  const auto policy = core::make_policy("paper", t);
  const Trajectory trajectory(log.frames.size() - 1, core::MotorCounts{});
  CountingSink sink;
  const ReplayResult r = replay_log(log, *policy, trajectory, sink);
  EXPECT_EQ(r.outcome.end, core::TaskEnd::WeakContactStop);
  EXPECT_EQ(r.outcome.finger, 1);
  EXPECT_EQ(r.outcome.readjustments[0], static_cast<std::uint32_t>(t.max_readjustments));
  EXPECT_GT(r.outcome.readjustments[1], 0u);
  EXPECT_LT(r.outcome.readjustments[1], static_cast<std::uint32_t>(t.max_readjustments));
  EXPECT_LT(r.outcome.pressures_kpa[0], t.finger[0].safety_kpa);
  bool spent_above_safety = false;
  for (const core::Event& e : sink.events)
    spent_above_safety |= e.finger == 3 && e.reason == core::Reason::MaxReadjustmentsSafe;
  EXPECT_TRUE(spent_above_safety);
}

}  // namespace
}  // namespace fingerbench::io
