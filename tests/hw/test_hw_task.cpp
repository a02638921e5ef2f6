// The core task loop on BarrettHand over the in-memory bus and the puck emulator, paced by the
// real-time loop (at a high rate to keep the test short): outcomes, torque increments reaching
// the pucks, faults ending the task, and the percentile arithmetic of the timing table.
#include <gtest/gtest.h>

#include "fake_hand.hpp"
#include "fingerbench/core/paper_policy.hpp"
#include "fingerbench/hw/hw_task.hpp"
#include "fingerbench/hw/loopback_bus.hpp"

namespace fingerbench::hw {
namespace {

using core::Motor;

core::Thresholds thresholds() {
  core::Thresholds t;
  for (auto& f : t.finger) f = {10.0, 5.0, 15.0};
  t.max_readjustments = 3;
  t.torque_increment_nm = 0.05;
  return t;
}

struct TaskRig {
  testing::FakeHandModel model;
  PuckEmulator emulator{model};
  LoopbackBus bus;
  std::unique_ptr<CanBus> port = bus.open_port();
  BarrettHand hand{*port, testing::fast_config()};
  TaskRig() { bus.attach(emulator); }
  ~TaskRig() { bus.detach(emulator); }

  HwRunResult go(const std::vector<core::MotorCounts>& trajectory) {
    core::PaperPolicy policy(thresholds());
    core::NullEventSink events;
    core::TaskConfig task;
    task.tactile_rate_hz = 200.0;
    task.timeout_s = 5.0;
    RtConfig rt;
    rt.realtime = false;
    return run_hw_task(hand, policy, trajectory, events, task, rt);
  }
  void press_all(double kpa) {
    for (auto& pad : model.kpa) pad.fill(kpa);
  }
};

TEST(HwTask, SteadyGraspCompletesAndCommandsEveryWaypoint) {
  TaskRig r;
  r.hand.start();
  r.press_all(20.0);
  const auto result = r.go({{1000, 1000, 1000, 0}, {2000, 2000, 2000, 0}, {3000, 2900, 2800, 0}});
  EXPECT_EQ(result.outcome.end, core::TaskEnd::Completed);
  EXPECT_EQ(result.outcome.waypoints_done, 3u);
  EXPECT_FALSE(result.interrupted);
  // The last waypoint reached the pucks before the end...
  EXPECT_EQ(r.model.counts[2], 2800);
  // ...and the hand was made safe: MT 0.2 N*m * 20000 / 125 = 32.
  EXPECT_EQ(r.emulator.property(Motor::F1, Prop::MT), 32);
  EXPECT_GE(result.timing.cycles.size(), 3u);
}

TEST(HwTask, WeakContactRaisesTorqueOnThePuckThenStops) {
  TaskRig r;
  r.hand.start();
  r.press_all(20.0);
  for (auto& c : r.model.kpa[1]) c = 3.0;  // F2 in contact (> 1 kPa floor) but below safety 5
  std::vector<std::int32_t> f2_mt;
  struct Spy final : EmulatedHandModel {
    testing::FakeHandModel& inner;
    std::vector<std::int32_t>& seen;
    Spy(testing::FakeHandModel& i, std::vector<std::int32_t>& s) : inner(i), seen(s) {}
    std::int32_t position_counts(int m) override { return inner.position_counts(m); }
    void pad_pressures_kpa(int m, std::span<double, kCellsPerPad> o) override {
      inner.pad_pressures_kpa(m, o);
    }
    void command_position(int m, std::int32_t c) override { inner.command_position(m, c); }
    void set_torque_limit_mt(int m, std::int32_t v) override {
      if (m == 1) seen.push_back(v);
    }
    void set_mode(int m, int v) override { inner.set_mode(m, v); }
    void home(int m) override { inner.home(m); }
  } spy(r.model, f2_mt);
  PuckEmulator spied(spy);
  r.bus.detach(r.emulator);
  r.bus.attach(spied);
  BarrettHand hand(*r.port, testing::fast_config());
  hand.start();
  core::PaperPolicy policy(thresholds());
  core::NullEventSink events;
  core::TaskConfig task;
  task.tactile_rate_hz = 200.0;
  RtConfig rt;
  rt.realtime = false;
  const std::vector<core::MotorCounts> trajectory = {{1000, 1000, 1000, 0}, {2000, 2000, 2000, 0}};
  const auto result = run_hw_task(hand, policy, trajectory, events, task, rt);
  r.bus.detach(spied);
  r.bus.attach(r.emulator);  // the destructor detaches it
  EXPECT_EQ(result.outcome.end, core::TaskEnd::WeakContactStop);
  EXPECT_EQ(result.outcome.finger, 2);
  EXPECT_EQ(result.outcome.readjustments[1], 3u);
  // Start-up MT 56 (0.35 N*m), then three increments of 0.05 N*m = 8 units each, then safe 32.
  ASSERT_GE(f2_mt.size(), 5u);
  EXPECT_EQ(f2_mt[0], 56);
  EXPECT_EQ(f2_mt[1], 64);
  EXPECT_EQ(f2_mt[2], 72);
  EXPECT_EQ(f2_mt[3], 80);
  EXPECT_EQ(f2_mt.back(), 32);
}

TEST(HwTask, SilentPuckEndsTheTaskWithAFault) {
  TaskRig r;
  r.hand.start();
  r.press_all(20.0);
  r.emulator.faults().silent[3] = true;
  std::vector<core::MotorCounts> long_trajectory(100, core::MotorCounts{1000, 1000, 1000, 0});
  const auto result = r.go(long_trajectory);
  EXPECT_EQ(result.outcome.end, core::TaskEnd::Fault);
  EXPECT_EQ(result.outcome.fault.fault, core::HandFault::PuckSilent);
  EXPECT_EQ(result.outcome.fault.motor, 3);
  // Threshold 3: silent on the initial read and 3 more cycles, fault on the next tick.
  EXPECT_LE(result.outcome.ticks, 4u);
}

// Records the frame every tick saw; advances through the trajectory and never stops it.
class SeqRecorder final : public core::Policy {
 public:
  std::string_view name() const noexcept override { return "seq-recorder"; }
  void reset(const core::Observation& initial) override { seqs.push_back(initial.seq); }
  core::Command tick(const core::Observation& obs, core::EventSink&) override {
    seqs.push_back(obs.seq);
    core::Command c;
    c.advance = true;
    return c;
  }
  std::vector<std::uint64_t> seqs;  // the initial grasp's first
};

// Lock-step cycles of a session (no real-time pacing): how many the policy ticked in.
std::uint64_t run_cycles(HwTaskSession& session, int cycles) {
  for (int c = 0; c < cycles; ++c) {
    const double now = session.next_read_s();
    session.read(now);
    if (!session.decide(now)) break;
    session.command();
  }
  return session.loop().outcome().ticks;
}

TEST(HwTask, NoPolicyTickOnStaleTactileData) {
  TaskRig r;
  r.hand.start();
  r.press_all(20.0);
  SeqRecorder policy;
  core::NullEventSink events;
  const std::vector<core::MotorCounts> trajectory(100, core::MotorCounts{1000, 1000, 1000, 0});
  HwTaskSession session(r.hand, policy, trajectory, events, {});
  session.start(0.0);
  ASSERT_EQ(run_cycles(session, 3), 3u);
  // Every second reply of F2 lost for three cycles (6 replies a cycle, so each cycle loses two
  // or three of its pad's five FULL frames); three cycles stay within the watchdog's threshold.
  r.emulator.faults().drop_every[1] = 2;
  const std::uint64_t ticks = run_cycles(session, 3);
  r.emulator.faults().drop_every[1] = 0;
  EXPECT_EQ(ticks, 3u) << "the policy ticked on a frame missing a pad";
  EXPECT_EQ(session.waits(), 3u);
  EXPECT_FALSE(r.hand.fault()) << core::to_string(r.hand.fault().fault);
  EXPECT_EQ(run_cycles(session, 2), 5u);
  // Every tick saw a frame it had not seen before.
  for (std::size_t i = 1; i < policy.seqs.size(); ++i)
    EXPECT_GT(policy.seqs[i], policy.seqs[i - 1]) << "tick " << i;
  // Data that stays stale: the watchdog's StaleTactile ends the task at its next tick.
  r.emulator.faults().drop_tactile[1] = true;
  run_cycles(session, 10);
  EXPECT_EQ(session.loop().outcome().end, core::TaskEnd::Fault);
  EXPECT_EQ(session.loop().outcome().fault.fault, core::HandFault::StaleTactile);
  EXPECT_EQ(session.loop().outcome().ticks, 5u);
}

TEST(RtLoop, PercentilesNearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(i);
  const Percentiles p = percentiles(v);
  EXPECT_EQ(p.count, 1000u);
  EXPECT_EQ(p.p50, 500.0);  // ceil(0.5 * 1000) = 500th value
  EXPECT_EQ(p.p99, 990.0);
  EXPECT_EQ(p.p999, 999.0);
  EXPECT_EQ(p.max, 1000.0);
  EXPECT_EQ(percentiles({}).count, 0u);
}

TEST(RtLoop, StopsOnRequestAndAfterMaxCycles) {
  struct Count final : PhasedTask {
    int reads = 0;
    void read(double) override { ++reads; }
    bool decide(double) override { return true; }
    void command() override {}
  } task;
  RealClock clock;
  RtConfig rt;
  rt.realtime = false;
  rt.rate_hz = 1000.0;
  rt.max_cycles = 5;
  const LoopStats s = run_periodic(task, clock, rt);
  EXPECT_EQ(task.reads, 5);
  EXPECT_EQ(s.cycles.size(), 5u);
  std::atomic<bool> stop{true};
  const LoopStats stopped = run_periodic(task, clock, rt, &stop);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(task.reads, 5);
}

TEST(BusLoad, PlannedCycleMatchesTheFactSheetArithmetic) {
  // GET P 55 + 4 x 95 + GET TACT 55 + 20 x 111 + 4 SET P x 95 = 3090 bits per cycle.
  const CycleTraffic t = planned_cycle_traffic(4, true, 0);
  EXPECT_EQ(t.bits, 3090u);
  EXPECT_EQ(t.frames(), 30u);
  EXPECT_NEAR(t.max_rate_hz(), 1e6 / 3090.0, 1e-9);
  EXPECT_NEAR(t.share(30.0), 30.0 * 3090.0 / 1e6, 1e-12);
  // Position cycle alone (fact sheet 4): 1 GET (55) + 4 x 95 = 435 bits ~ 0.44 ms.
  EXPECT_EQ(planned_cycle_traffic(0, true, 0).bits - 4u * 95u, 435u);
}

}  // namespace
}  // namespace fingerbench::hw
