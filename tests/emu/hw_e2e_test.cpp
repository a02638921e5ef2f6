// End to end: the hw backend (BarrettHand + core::TaskLoop, the policy code the simulator runs)
// drives the puck emulator, whose hand is the simulator's Bullet hand holding the object, over
// a LoopbackBus, a socketpair carrying struct can_frame, and (when FINGERBENCH_KERNEL_CAN_IFACE
// names an interface, e.g. vcan0 inside the qemu guest) a kernel CAN socket. The trial's close,
// lift and judging are sim::run_trial's own (its task_driver hook), so the hardware path must end
// as the simulator's trial of the same scenario does.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "../hw/emulated_link.hpp"
#include "../hw/fake_hand.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/emu/sim_hand_model.hpp"
#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::hw {
namespace {

using emu::SimHandModel;
using testing::EmulatedLink;
using testing::Link;

// What the hardware side saw, beside the trial's result.
struct HwTrial {
  sim::TrialResult trial;
  HandCounters counters;
  std::uint64_t emulator_frames = 0;
  core::TaskOutcome task;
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

// The trial's task phase through the hardware path, lock-step on simulated time.
sim::TaskPhaseResult run_phase_on_hw(sim::TaskPhase& phase, Link link, const std::string& iface,
                                     HwTrial& seen) {
  SimHandModel model(phase.scene, phase.hand);
  PuckEmulator emulator(model);
  EmulatedLink bus(link, emulator, iface);
  BarrettHand hand(bus.host(), host_config(phase));
  hand.start();
  core::TaskLoop loop(hand, phase.policy, phase.trajectory, phase.events, phase.config);
  hand.read_cycle(phase.scene.time_s());
  loop.start(phase.scene.time_s());
  sim::TaskPhaseResult result;
  for (;;) {
    const double now = phase.scene.time_s();
    hand.read_cycle(now);
    const bool running = loop.tick(now);
    hand.command_cycle();
    bus.settle();  // the pucks have every command before the physics moves on
    if (!running) break;
    if (!phase.after_tick(loop.outcome())) {
      result.dropped = true;
      break;
    }
    phase.scene.step_until(loop.next_tick_s());
  }
  result.outcome = loop.outcome();
  seen.counters = hand.counters();
  seen.emulator_frames = emulator.frames_handled();
  seen.task = loop.outcome();
  return result;
}

HwTrial run_trial_on_hw(sim::TrialRequest request, Link link, const std::string& iface = "") {
  HwTrial seen;
  request.task_driver = [&](sim::TaskPhase& phase) {
    return run_phase_on_hw(phase, link, iface, seen);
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

void expect_same_ending(const HwTrial& hw, const SimTrial& ref) {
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
