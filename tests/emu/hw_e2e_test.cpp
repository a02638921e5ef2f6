// End to end: the hw backend (BarrettHand + core::TaskLoop, the policy code the simulator runs)
// drives the puck emulator, whose hand is the simulator's Bullet hand holding the object, over
// a LoopbackBus, a socketpair carrying struct can_frame, and (when FINGERBENCH_KERNEL_CAN_IFACE
// names an interface, e.g. vcan0 inside the qemu guest) a kernel CAN socket. The trial's close,
// lift and judging are sim::run_trial's own (its task_driver hook), so the hardware path must end
// as the simulator's trial of the same scenario does.
#include <cstdlib>
#include <sstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "../hw/emulated_link.hpp"
#include "../hw/fake_hand.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/emu/sim_hand_model.hpp"
#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/hw/candump.hpp"
#include "fingerbench/hw/hw_task.hpp"
#include "fingerbench/hw/task_log_replay.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::hw {
namespace {

using emu::SimHandModel;
using testing::EmulatedLink;
using testing::Link;

// Every decision, for comparing a live run with its replay.
class RecordingSink final : public core::EventSink {
 public:
  explicit RecordingSink(core::EventSink* forward = nullptr) : forward_(forward) {}
  void on_event(const core::Event& e) noexcept override {
    events.push_back(e);
    if (forward_ != nullptr) forward_->on_event(e);
  }
  std::vector<core::Event> events;

 private:
  core::EventSink* forward_;
};

// What the hardware side saw, beside the trial's result.
struct HwTrial {
  sim::TrialResult trial;
  HandCounters counters;
  std::uint64_t emulator_frames = 0;
  core::TaskOutcome task;
  std::vector<core::Event> live_events;
  std::string log;  // the host's candump log with its marks
  // `hw replay` of that log, on the trial's own policy (reset by the replay's start).
  std::vector<core::Event> replay_events;
  TaskLogReplay replay;
};

// The host's settings for the emulated hand: the scenario's grasp torque and ceiling, idle at the
// end (a worm drive keeps the grasp, as SimHand::make_safe does), generous waits for slow guests.
BarrettHandConfig host_config(sim::TaskPhase& phase) {
  BarrettHandConfig c = testing::fast_config();
  const sim::FingerDriveConfig& drive = phase.scene.hand().config().drive;
  c.initial_torque_nm = phase.hand.torque_limit(1);
  c.torque_ceiling_nm = drive.max_torque_limit_nm;
  c.safe_action = SafeAction::Idle;
  c.property_timeout = std::chrono::microseconds(200000);
  c.read_timeout = std::chrono::microseconds(200000);
  return c;
}

// The trial's task phase through the hardware path, lock-step on simulated time, logged as
// `hw run --log` logs it; `faults` switch on once the task has run `fault_after_frames` host
// frames.
sim::TaskPhaseResult run_phase_on_hw(sim::TaskPhase& phase, Link link, const std::string& iface,
                                     HwTrial& seen, const PuckFaults* faults = nullptr,
                                     std::uint64_t fault_after_frames = 0) {
  SimHandModel model(phase.scene, phase.hand);
  PuckEmulator emulator(model);
  EmulatedLink bus(link, emulator, iface);
  std::ostringstream log;
  std::int64_t fake_ns = 1'700'000'000'000'000'000;  // a wall clock of 2023, 1 us per frame
  LoggingBus logging(bus.host(), log, [&] { return std::chrono::nanoseconds(fake_ns += 1000); });
  BarrettHand hand(logging, host_config(phase));
  hand.start();
  if (faults != nullptr)
    emulator.schedule_faults(emulator.frames_handled() + fault_after_frames, *faults);
  RecordingSink live(&phase.events);
  HwTaskSession session(hand, phase.policy, phase.trajectory, live, phase.config);
  session.start(phase.scene.time_s());
  sim::TaskPhaseResult result;
  for (;;) {
    const double now = phase.scene.time_s();
    session.read(now);
    const bool running = session.decide(now);
    session.command();
    bus.settle();  // the pucks have every command before the physics moves on
    if (!running) break;
    if (!phase.after_tick(session.loop().outcome())) {
      result.dropped = true;
      break;
    }
    phase.scene.step_until(session.next_read_s());
  }
  result.outcome = session.loop().outcome();
  seen.counters = hand.counters();
  seen.emulator_frames = emulator.frames_handled();
  seen.task = session.loop().outcome();
  seen.live_events = std::move(live.events);
  seen.log = log.str();
  RecordingSink replayed;
  seen.replay =
      replay_task_log(parse_candump_log(seen.log, "e2e.log"), "e2e.log", phase.policy, replayed);
  seen.replay_events = std::move(replayed.events);
  return result;
}

HwTrial run_trial_on_hw(sim::TrialRequest request, Link link, const std::string& iface = "",
                        const PuckFaults* faults = nullptr, std::uint64_t fault_after_frames = 0) {
  HwTrial seen;
  request.task_driver = [&](sim::TaskPhase& phase) {
    return run_phase_on_hw(phase, link, iface, seen, faults, fault_after_frames);
  };
  seen.trial = sim::run_trial(request);
  return seen;
}

sim::TrialRequest scenario_request(const std::string& scenario,
                                   std::vector<std::pair<std::string, std::string>> extra = {}) {
  sim::TrialRequest r;
  r.scenario = scenario;
  // The real hand's own pads: 3 fingertips and the palm, 24 cells each.
  r.overrides = {{"hand.tactile_layout", "bh8-280"}};
  for (auto& kv : extra) r.overrides.push_back(std::move(kv));
  r.seed = 7;
  return r;
}

sim::TrialRequest paper_sphere(std::vector<std::pair<std::string, std::string>> extra = {}) {
  return scenario_request("paper-sphere", std::move(extra));
}

// The simulator's own trial, its task outcome captured on the way.
struct SimTrial {
  sim::TrialResult trial;
  core::TaskOutcome task;
};
SimTrial run_reference(sim::TrialRequest request) {
  SimTrial ref;
  request.task_driver = [&](sim::TaskPhase& phase) {
    const sim::TaskPhaseResult r = sim::run_task_phase_simulated(phase);
    ref.task = r.outcome;
    return r;
  };
  ref.trial = sim::run_trial(request);
  return ref;
}

// The replay of the run's log took the live run's decisions, event for event, to the bit.
void expect_replay_as_live(const HwTrial& hw) {
  ASSERT_EQ(hw.replay_events.size(), hw.live_events.size());
  for (std::size_t i = 0; i < hw.live_events.size(); ++i) {
    const core::Event& a = hw.live_events[i];
    const core::Event& b = hw.replay_events[i];
    EXPECT_TRUE(a.time_s == b.time_s && a.seq == b.seq && a.waypoint == b.waypoint &&
                a.finger == b.finger && a.action == b.action && a.reason == b.reason &&
                a.pressures_kpa == b.pressures_kpa && a.value == b.value)
        << "event " << i << ": live " << core::to_string(a.action) << " "
        << core::to_string(a.reason) << " t=" << a.time_s << " seq " << a.seq << ", replay "
        << core::to_string(b.action) << " " << core::to_string(b.reason) << " t=" << b.time_s
        << " seq " << b.seq;
  }
  const core::TaskOutcome& live = hw.task;
  const core::TaskOutcome& replay = hw.replay.outcome;
  EXPECT_EQ(core::to_string(replay.end), std::string(core::to_string(live.end)));
  EXPECT_EQ(replay.fault.fault, live.fault.fault);
  EXPECT_EQ(replay.fault.motor, live.fault.motor);
  EXPECT_EQ(replay.finger, live.finger);
  EXPECT_EQ(replay.time_s, live.time_s);
  EXPECT_EQ(replay.ticks, live.ticks);
  EXPECT_EQ(replay.waypoints_done, live.waypoints_done);
  EXPECT_EQ(replay.readjustments, live.readjustments);
  EXPECT_EQ(replay.saturated_increments, live.saturated_increments);
  EXPECT_EQ(replay.pressures_kpa, live.pressures_kpa);
  EXPECT_EQ(hw.replay.cycles, hw.counters.cycles);
}

void expect_same_ending(const HwTrial& hw, const SimTrial& ref) {
  EXPECT_FALSE(hw.live_events.empty());
  expect_replay_as_live(hw);
  EXPECT_EQ(sim::to_string(hw.trial.outcome), std::string(sim::to_string(ref.trial.outcome)));
  EXPECT_EQ(hw.trial.stop_finger, ref.trial.stop_finger);
  // The task loop ended the same way (a fault, e.g. a torque over the ceiling, included).
  EXPECT_EQ(core::to_string(hw.task.end), std::string(core::to_string(ref.task.end)));
  EXPECT_EQ(hw.task.fault.fault, ref.task.fault.fault)
      << core::to_string(hw.task.fault.fault) << " vs " << core::to_string(ref.task.fault.fault);
  EXPECT_EQ(hw.task.waypoints_done, ref.task.waypoints_done);
  EXPECT_EQ(hw.task.readjustments, ref.task.readjustments);
  // The same physics to the last bit: the pucks got the torque limits (in MT units, which the
  // simulated drive applies too) and the targets the simulator's hand applies, so the object
  // ends where the simulator's trial left it.
  EXPECT_EQ(hw.trial.metrics.slip_mm, ref.trial.metrics.slip_mm);
  EXPECT_EQ(hw.trial.metrics.goal_error_mm, ref.trial.metrics.goal_error_mm);
  // The task really ran on the bus: one read per tick, the initial one and that of a tick that
  // ended the task before acting; every pad complete, nothing late or undecodable.
  EXPECT_GE(hw.counters.cycles, hw.task.ticks + 1);
  EXPECT_LE(hw.counters.cycles, hw.task.ticks + 2);
  EXPECT_EQ(hw.counters.tactile_frames, 20 * hw.counters.cycles);
  EXPECT_EQ(hw.counters.decode_errors, 0u);
  EXPECT_EQ(hw.counters.late_frames, 0u);
  EXPECT_GT(hw.emulator_frames, 3 * hw.counters.cycles);
}

TEST(HwEndToEnd, PaperSphereOverLoopbackEndsAsTheSimulator) {
  const SimTrial reference = run_reference(paper_sphere());
  const HwTrial hw = run_trial_on_hw(paper_sphere(), Link::Loopback);
  expect_same_ending(hw, reference);
}

// The other paper scenarios, whose tasks run longer and readjust: the torque increments (SET MT
// and the squeezed targets) must mean the same on both sides for the trials to stay together.
class HwEndToEndScenarios : public ::testing::TestWithParam<const char*> {};

TEST_P(HwEndToEndScenarios, OverLoopbackEndsAsTheSimulator) {
  const sim::TrialRequest request = scenario_request(GetParam());
  const SimTrial reference = run_reference(request);
  const HwTrial hw = run_trial_on_hw(request, Link::Loopback);
  expect_same_ending(hw, reference);
}

INSTANTIATE_TEST_SUITE_P(Paper, HwEndToEndScenarios,
                         ::testing::Values("paper-box", "paper-cylinder"),
                         [](const auto& scenario_info) {
                           std::string n = scenario_info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// Faults injected as the task starts, on the simulator-driven emulator: the live run ends as the
// fault makes it end (or rides through occasional drops), and the replay of its log takes the
// same decisions.
struct InjectedFault {
  PuckFaults faults;
  core::HandFault expected = core::HandFault::None;  // None: no fault, only dropped cycles
  std::uint64_t after_frames = 0;  // host frames into the task (immediate faults: some ticks in)
};

InjectedFault fault_case(const std::string& name) {
  InjectedFault f;
  if (name == "drops") {  // one reply in 20 lost on F3: incomplete cycles, never 4 in a row
    f.faults.drop_every[2] = 20;
  } else if (name == "stale_tactile") {
    f.faults.drop_tactile[1] = true;
    f.expected = core::HandFault::StaleTactile;
  } else if (name == "out_of_range") {
    f.faults.position_out_of_range[0] = true;
    f.expected = core::HandFault::ValueOutOfRange;
    f.after_frames = 9;
  } else if (name == "silent") {
    f.faults.silent[3] = true;
    f.expected = core::HandFault::PuckSilent;
  } else if (name == "bus_off") {
    f.faults.bus_off = true;
    f.expected = core::HandFault::BusOff;
    f.after_frames = 9;
  }
  return f;
}

class HwEndToEndFaults : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(HwEndToEndFaults, TheLogReplaysToTheLiveDecisions) {
  const auto [scenario, fault] = GetParam();
  const InjectedFault f = fault_case(fault);
  const HwTrial hw =
      run_trial_on_hw(scenario_request(scenario), Link::Loopback, "", &f.faults, f.after_frames);
  // The injected fault ends the task, unless the task ends first (paper-box's takes one tick;
  // the watchdog needs more than 3 cycles of missing data).
  if (f.expected != core::HandFault::None) {
    if (hw.task.end == core::TaskEnd::Fault)
      EXPECT_EQ(core::to_string(hw.task.fault.fault), std::string(core::to_string(f.expected)));
    else
      EXPECT_LE(hw.task.ticks, 5u)
          << "a task long enough for the fault ended without it: " << core::to_string(hw.task.end);
  }
  if (f.expected == core::HandFault::None) {
    EXPECT_NE(hw.task.end, core::TaskEnd::Fault) << core::to_string(hw.task.fault.fault);
    if (hw.task.ticks > 20) {
      EXPECT_GT(hw.replay.incomplete_cycles, 0u);
    }
  }
  expect_replay_as_live(hw);
}

INSTANTIATE_TEST_SUITE_P(Paper, HwEndToEndFaults,
                         ::testing::Combine(::testing::Values("paper-sphere", "paper-box",
                                                              "paper-cylinder"),
                                            ::testing::Values("drops", "stale_tactile",
                                                              "out_of_range", "silent", "bus_off")),
                         [](const auto& param_info) {
                           std::string n = std::string(std::get<0>(param_info.param)) + "_" +
                                           std::get<1>(param_info.param);
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(HwEndToEnd, PaperSphereOverSocketpairEndsAsTheSimulator) {
  // A shorter task (the same translation in fewer frames) keeps this second run quick.
  const auto request = paper_sphere({{"path.steps", "200"}});
  const SimTrial reference = run_reference(request);
  const HwTrial hw = run_trial_on_hw(request, Link::SocketPair);
  expect_same_ending(hw, reference);
}

TEST(HwEndToEnd, SimHandModelRefusesAHandWithoutBh8280Pads) {
  sim::TrialRequest r;
  r.scenario = "paper-sphere";  // PPS layout: 7 pads
  r.overrides = {{"path.steps", "1"}};
  bool threw = false;
  r.task_driver = [&](sim::TaskPhase& phase) {
    try {
      SimHandModel model(phase.scene, phase.hand);
    } catch (const std::invalid_argument& e) {
      threw = std::string(e.what()).find("bh8-280") != std::string::npos;
    }
    return sim::TaskPhaseResult{};
  };
  sim::run_trial(r);
  EXPECT_TRUE(threw);
}

// Inside the qemu guest (scripts/qemu-can/run.sh) or on a host with vcan: the same comparison
// over the kernel's CAN stack (CAN_RAW sockets, kernel filters, vcan's loopback).
TEST(KernelCan, PaperSphereOverKernelCanEndsAsTheSimulator) {
  const char* iface = std::getenv("FINGERBENCH_KERNEL_CAN_IFACE");
  if (iface == nullptr || *iface == '\0')
    GTEST_SKIP() << "FINGERBENCH_KERNEL_CAN_IFACE not set (run scripts/qemu-can/run.sh)";
  const char* steps = std::getenv("FINGERBENCH_KERNEL_CAN_STEPS");
  const auto request = paper_sphere({{"path.steps", steps != nullptr ? steps : "120"}});
  const SimTrial reference = run_reference(request);
  const HwTrial hw = run_trial_on_hw(request, Link::Kernel, iface);
  expect_same_ending(hw, reference);
}

}  // namespace
}  // namespace fingerbench::hw
