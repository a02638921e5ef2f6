// Every fault the puck emulator can inject, injected mid-task into the paper policy's task loop
// on BarrettHand, ends the task with the right core::HandFault within the watchdog's configured
// cycles and leaves the hand in a safe stop (safe torque on every finger that still listens,
// position held). Lock-step: one thread, the emulator pumped between the host's steps; faults
// that need time to pass (delays) sleep between cycles instead of running a real-time loop.
#include <cctype>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "emulated_link.hpp"
#include "fake_hand.hpp"
#include "fingerbench/core/paper_policy.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/hw/barrett_hand.hpp"

namespace fingerbench::hw {
namespace {

using core::HandFault;
using core::Motor;
using std::chrono::milliseconds;
using testing::EmulatedLink;
using testing::Link;

constexpr int kInjectAtTick = 5;
constexpr int kMaxTicks = 120;

struct FaultCase {
  const char* name;
  Link link;
  std::function<void(PuckEmulator&)> inject;
  HandFault expected;
  int motor;      // -1: not tied to a motor
  int max_ticks;  // ticks from the injection to the stop, the injection's tick included
  milliseconds cycle_gap{0};
};

struct Rig {
  testing::FakeHandModel model;
  PuckEmulator emulator{model};
  EmulatedLink link;
  BarrettHand hand;
  explicit Rig(Link l) : link(l, emulator), hand(link.host(), config()) {
    for (auto& pad : model.kpa) pad.fill(20.0);  // a steady grasp above every threshold
  }
  static BarrettHandConfig config() {
    BarrettHandConfig c = testing::fast_config();
    c.watchdog = {3, 3, 3};
    return c;
  }
};

core::Thresholds thresholds() {
  core::Thresholds t;
  for (auto& f : t.finger) f = {10.0, 5.0, 15.0};
  return t;
}

struct Stop {
  core::TaskOutcome outcome;
  int ticks_after_injection = -1;  // -1: the task did not stop
};

Stop run_until_stop(Rig& rig, const FaultCase& fc) {
  core::PaperPolicy policy(thresholds());
  core::NullEventSink events;
  const std::vector<core::MotorCounts> trajectory(kMaxTicks + 10, {1000, 2000, 3000, 500});
  core::TaskLoop loop(rig.hand, policy, trajectory, events, {});
  double t = 0.0;
  rig.hand.read_cycle(t);
  loop.start(t);
  Stop stop;
  for (int tick = 0; tick < kMaxTicks; ++tick) {
    if (tick == kInjectAtTick && fc.inject) fc.inject(rig.emulator);
    rig.hand.read_cycle(t);
    const bool running = loop.tick(t);
    rig.hand.command_cycle();
    rig.link.settle();
    if (!running) {
      stop.ticks_after_injection = tick - kInjectAtTick + 1;
      break;
    }
    t = loop.next_tick_s();
    if (fc.cycle_gap.count() > 0) std::this_thread::sleep_for(fc.cycle_gap);
  }
  stop.outcome = loop.outcome();
  return stop;
}

class InjectedFaults : public ::testing::TestWithParam<FaultCase> {};

TEST_P(InjectedFaults, EndInASafeStopWithTheRightReason) {
  const FaultCase& fc = GetParam();
  Rig rig(fc.link);
  rig.hand.start();
  const Stop stop = run_until_stop(rig, fc);
  ASSERT_EQ(stop.outcome.end, core::TaskEnd::Fault) << fc.name;
  EXPECT_EQ(stop.outcome.fault.fault, fc.expected)
      << fc.name << ": got " << core::to_string(stop.outcome.fault.fault);
  EXPECT_EQ(stop.outcome.fault.motor, fc.motor) << fc.name;
  EXPECT_GE(stop.ticks_after_injection, 1) << fc.name << ": stopped before the fault";
  EXPECT_LE(stop.ticks_after_injection, fc.max_ticks) << fc.name;
  // The safe stop: the safe torque (0.2 N*m * 20000 / 125 = 32) on every finger puck that still
  // hears the host, the spread holding in PID, positions held where the hand was.
  if (rig.link.host().state() == BusState::BusOff) {
    // Nothing reaches the pucks through a bus-off controller; the host still lowered its torques
    // and tried (the loopback bus refuses the frames, a socket takes them into the void).
    for (int finger = 1; finger <= 3; ++finger)
      EXPECT_DOUBLE_EQ(rig.hand.torque_limit(finger), 0.2) << fc.name;
    if (fc.link == Link::Loopback) {
      EXPECT_GT(rig.hand.counters().send_failures, 0u);
    }
    return;
  }
  for (const Motor m : {Motor::F1, Motor::F2, Motor::F3}) {
    const auto i = static_cast<std::size_t>(m);
    if (fc.expected == HandFault::PuckSilent && static_cast<int>(m) == fc.motor) continue;
    EXPECT_EQ(rig.emulator.property(m, Prop::MT), 32) << fc.name << " finger " << i + 1;
    EXPECT_EQ(rig.model.counts[i], rig.hand.positions()[i]) << fc.name;
  }
  EXPECT_EQ(rig.emulator.property(Motor::Spread, Prop::MODE), mode::kPid) << fc.name;
}

PuckFaults silent_puck(int motor) {
  PuckFaults f;
  f.silent[static_cast<std::size_t>(motor)] = true;
  return f;
}

INSTANTIATE_TEST_SUITE_P(
    Emulator, InjectedFaults,
    ::testing::Values(
        // Dropped replies: all of a puck's (it falls silent), every second one (6 replies a
        // cycle, so the same ones are lost every cycle: after the start-up's replies these are
        // the position reply and two of the pad's, and the position goes stale first), only its
        // positions.
        FaultCase{"drop all replies", Link::Loopback,
                  [](PuckEmulator& e) { e.faults().drop_every[1] = 1; }, HandFault::PuckSilent, 1,
                  4},
        FaultCase{"drop every second reply", Link::Loopback,
                  [](PuckEmulator& e) { e.faults().drop_every[0] = 2; }, HandFault::StalePosition,
                  0, 4},
        FaultCase{"drop positions", Link::SocketPair,
                  [](PuckEmulator& e) { e.faults().drop_positions[2] = true; },
                  HandFault::StalePosition, 2, 4},
        // Delays beyond the read window (2 ms): replies 30 ms late arrive in the next cycle
        // (50 ms later), so the data is stale though the puck talks; 2 s late is silence.
        FaultCase{"delay past the window", Link::SocketPair,
                  [](PuckEmulator& e) { e.faults().reply_delay[3] = milliseconds(30); },
                  HandFault::StalePosition, 3, 4, milliseconds(50)},
        // 5 cycles, not 4: over the real socket pair a reply the puck sent just before the
        // injection can still land in the cycle after it and count as alive (seen once under a
        // loaded CI run: 5 ticks).
        FaultCase{"delay past the silence threshold", Link::SocketPair,
                  [](PuckEmulator& e) { e.faults().reply_delay[0] = milliseconds(2000); },
                  HandFault::PuckSilent, 0, 5, milliseconds(20)},
        // One corrupted frame is enough.
        FaultCase{"one corrupted position frame", Link::Loopback,
                  [](PuckEmulator& e) { e.faults().corrupt_positions[3] = 1; },
                  HandFault::ValueOutOfRange, 3, 1},
        FaultCase{"corrupted tactile frames", Link::SocketPair,
                  [](PuckEmulator& e) { e.faults().corrupt_tactile[2] = true; },
                  HandFault::ValueOutOfRange, 2, 1},
        FaultCase{"position out of range", Link::Loopback,
                  [](PuckEmulator& e) { e.faults().position_out_of_range[0] = true; },
                  HandFault::ValueOutOfRange, 0, 1},
        // A puck that falls silent part-way through a cycle (scheduled by frame count).
        FaultCase{
            "silent puck", Link::Loopback,
            [](PuckEmulator& e) { e.schedule_faults(e.frames_handled() + 1, silent_puck(2)); },
            HandFault::PuckSilent, 2, 4},
        // Bus-off: the loopback bus's state, or an error frame on the socket.
        FaultCase{"bus-off (loopback)", Link::Loopback,
                  [](PuckEmulator& e) { e.faults().bus_off = true; }, HandFault::BusOff, -1, 1},
        FaultCase{"bus-off (error frame)", Link::SocketPair,
                  [](PuckEmulator& e) { e.faults().bus_off = true; }, HandFault::BusOff, -1, 1}),
    [](const auto& case_info) {
      std::string n = case_info.param.name;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(InjectedFaults, OccasionalDropsBelowTheThresholdDoNotStopTheTask) {
  // One reply in 13 of a puck that sends 6 per cycle: never two misses in consecutive cycles.
  Rig rig(Link::Loopback);
  rig.hand.start();
  FaultCase fc{"occasional",
               Link::Loopback,
               [](PuckEmulator& e) { e.faults().drop_every[2] = 13; },
               HandFault::None,
               -1,
               0};
  const Stop stop = run_until_stop(rig, fc);
  EXPECT_EQ(stop.ticks_after_injection, -1) << core::to_string(stop.outcome.fault.fault);
  EXPECT_GT(rig.emulator.frames_dropped(), 10u);
  EXPECT_FALSE(rig.hand.fault());
}

TEST(InjectedFaults, DelayWithinTheWindowIsHarmless) {
  Rig rig(Link::SocketPair);
  FaultCase fc{"short delay",
               Link::SocketPair,
               [](PuckEmulator& e) { e.faults().reply_delay[1] = std::chrono::microseconds(200); },
               HandFault::None,
               -1,
               0};
  // A 200 us delay inside a 200 ms window: the host waits for it.
  BarrettHandConfig c = Rig::config();
  c.read_timeout = std::chrono::microseconds(200000);
  BarrettHand patient(rig.link.host(), c);
  patient.start();
  core::PaperPolicy policy(thresholds());
  core::NullEventSink events;
  const std::vector<core::MotorCounts> trajectory(20, {1000, 2000, 3000, 500});
  core::TaskLoop loop(patient, policy, trajectory, events, {});
  fc.inject(rig.emulator);
  patient.read_cycle(0.0);
  loop.start(0.0);
  double t = 0.0;
  for (int tick = 0; tick < 10; ++tick) {
    patient.read_cycle(t);
    ASSERT_TRUE(loop.tick(t)) << core::to_string(patient.fault().fault);
    patient.command_cycle();
    t = loop.next_tick_s();
  }
  EXPECT_GT(rig.emulator.frames_delayed(), 50u);
  EXPECT_EQ(patient.counters().late_frames, 0u);
}

}  // namespace
}  // namespace fingerbench::hw
