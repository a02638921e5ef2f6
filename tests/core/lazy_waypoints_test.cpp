// The task loop on a lazy waypoint source (waypoints.hpp): it ends where it ends on the whole
// trajectory, commands the same waypoints, shows the policy the same "is there a next waypoint"
// and asks the source for no more than one waypoint past the last one commanded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "fingerbench/core/paper_policy.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "scripted_hand.hpp"

namespace fingerbench::core {
namespace {

using testing::RecordingSink;
using testing::ScriptedHand;
using testing::trajectory;

// Produces the waypoints of `all` one at a time as they are asked for, as a planner would, and
// ends early at `truncate_at` (a planner that finds a step infeasible).
class LazyWaypoints final : public Waypoints {
 public:
  explicit LazyWaypoints(std::vector<MotorCounts> all,
                         std::optional<std::size_t> truncate_at = std::nullopt)
      : all_(std::move(all)), end_(truncate_at.value_or(all_.size())) {
    produced_.reserve(all_.size());
  }
  bool has(std::size_t i) override {
    while (produced_.size() <= i && produced_.size() < end_)
      produced_.push_back(all_[produced_.size()]);
    return i < produced_.size();
  }
  const MotorCounts& at(std::size_t i) const override { return produced_.at(i); }
  std::size_t known_count() const override { return produced_.size(); }

 private:
  std::vector<MotorCounts> all_;
  std::size_t end_;
  std::vector<MotorCounts> produced_;
};

// What a policy was shown each frame: whether there is a next waypoint.
class NextWaypointSpy final : public Policy {
 public:
  explicit NextWaypointSpy(Policy& inner) : inner_(inner) {}
  std::string_view name() const noexcept override { return "spy"; }
  void reset(const Observation& initial) override {
    seen.push_back(initial.waypoints_done < initial.waypoint_count);
    inner_.reset(initial);
  }
  Command tick(const Observation& obs, EventSink& events) override {
    seen.push_back(obs.waypoints_done < obs.waypoint_count);
    return inner_.tick(obs, events);
  }
  std::vector<bool> seen;

 private:
  Policy& inner_;
};

struct TaskRun {
  TaskOutcome outcome;
  std::vector<MotorCounts> commands;
  std::vector<bool> next_seen;
};

// F2's pressure on the scripted hand: fixed, or rising 100 kPa per N*m of its torque limit.
struct F2 {
  double kpa;
  bool follows_torque;
};

// The paper policy on the scripted hand, F1 and F3 at 25 kPa.
TaskRun run_paper(Waypoints& source, F2 f2) {
  ScriptedHand hand;
  if (f2.follows_torque)
    hand.follow_torque({25.0, f2.kpa, 25.0}, 100.0);
  else
    hand.set_pressures({25.0, f2.kpa, 25.0});
  PaperPolicy paper(testing::band_thresholds());
  NextWaypointSpy spy(paper);
  RecordingSink sink;
  TaskLoop loop(hand, spy, source, sink);
  loop.start(0.0);
  for (int i = 0; i < 1000 && loop.tick(loop.next_tick_s()); ++i) {
  }
  TaskRun r{loop.outcome(), {}, spy.seen};
  for (std::size_t i = 0; i < hand.command_count(); ++i) r.commands.push_back(hand.command(i));
  return r;
}

void expect_same(const TaskRun& lazy, const TaskRun& eager) {
  EXPECT_EQ(lazy.outcome.end, eager.outcome.end);
  EXPECT_EQ(lazy.outcome.finger, eager.outcome.finger);
  EXPECT_EQ(lazy.outcome.waypoints_done, eager.outcome.waypoints_done);
  EXPECT_EQ(lazy.outcome.ticks, eager.outcome.ticks);
  EXPECT_EQ(lazy.outcome.time_s, eager.outcome.time_s);
  EXPECT_EQ(lazy.outcome.readjustments, eager.outcome.readjustments);
  EXPECT_EQ(lazy.commands, eager.commands);
  EXPECT_EQ(lazy.next_seen, eager.next_seen);
}

TEST(LazyWaypoints, ATaskEndsAsOnTheWholeTrajectoryAndReadsOneWaypointAhead) {
  // F2 at 25 kPa: completes; at 15 kPa rising with its torque: readjusted (3 frames per
  // waypoint); at 9 kPa: a weak contact stop after the first waypoint.
  for (const F2 f2 : {F2{25.0, false}, F2{15.0, true}, F2{9.0, false}}) {
    const std::vector<MotorCounts> all = trajectory(8);
    LazyWaypoints lazy(all);
    SpanWaypoints eager(all);
    const TaskRun l = run_paper(lazy, f2);
    const TaskRun e = run_paper(eager, f2);
    SCOPED_TRACE(f2.kpa);
    expect_same(l, e);
    // Just enough to tell the policy whether there is a next waypoint after the last commanded.
    EXPECT_EQ(lazy.known_count(), std::min(all.size(), l.outcome.waypoints_done + 1));
  }
  const std::vector<MotorCounts> all = trajectory(8);
  LazyWaypoints lazy(all);
  EXPECT_EQ(run_paper(lazy, F2{9.0, false}).outcome.end, TaskEnd::WeakContactStop);
  EXPECT_EQ(lazy.known_count(), 2u);  // of 8: the rest was never produced
}

TEST(LazyWaypoints, ATruncatedSourceEndsTheTaskWhereTheShorterTrajectoryWould) {
  const std::vector<MotorCounts> all = trajectory(6);
  LazyWaypoints truncated(all, 3);
  const std::vector<MotorCounts> first_three(all.begin(), all.begin() + 3);
  SpanWaypoints eager(first_three);
  const TaskRun l = run_paper(truncated, F2{25.0, false});
  expect_same(l, run_paper(eager, F2{25.0, false}));
  EXPECT_EQ(l.outcome.end, TaskEnd::Completed);
  EXPECT_EQ(l.outcome.waypoints_done, 3u);
  EXPECT_EQ(truncated.known_count(), 3u);
}

TEST(LazyWaypoints, AllWaypointsProducesTheSourceToItsEnd) {
  const std::vector<MotorCounts> all = trajectory(5);
  LazyWaypoints lazy(all, 4);
  EXPECT_EQ(all_waypoints(lazy), std::vector<MotorCounts>(all.begin(), all.begin() + 4));
  SpanWaypoints none;
  EXPECT_TRUE(all_waypoints(none).empty());
}

}  // namespace
}  // namespace fingerbench::core
