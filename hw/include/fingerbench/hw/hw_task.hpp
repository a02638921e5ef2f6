#pragma once
// The core task loop on the real hand, paced by the real-time loop: read = BarrettHand::read_cycle,
// decide = core::TaskLoop::tick (the very policy code the simulator runs), command =
// BarrettHand::command_cycle. However the task ends (outcome, fault, Ctrl-C) the hand is made safe.
// When the hand's bus keeps a log (LoggingBus), the session writes the marks `hw replay` needs to
// give the same decisions (host_marks.hpp).
#include <atomic>
#include <span>

#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/hw/motion_limits.hpp"
#include "fingerbench/hw/rt_loop.hpp"

namespace fingerbench::hw {

// One task on a started hand, phase by phase, for any driver (the real-time loop, a test
// stepping a simulator in lock-step).
class HwTaskSession final : public PhasedTask {
 public:
  // `hand`, `policy`, `trajectory` and `events` must outlive the session.
  HwTaskSession(BarrettHand& hand, core::Policy& policy,
                std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                const core::TaskConfig& task);
  // A lazy source (the simulator's planner): each waypoint is marked once it exists, before the
  // tick that first sees it.
  HwTaskSession(BarrettHand& hand, core::Policy& policy, core::Waypoints& trajectory,
                core::EventSink& events, const core::TaskConfig& task);
  HwTaskSession(const HwTaskSession&) = delete;  // trajectory_ may refer to span_trajectory_
  HwTaskSession& operator=(const HwTaskSession&) = delete;
  // Marks the task and its waypoints, reads the initial grasp and resets the policy on it.
  void start(double now_s);
  void read(double now_s) override;
  // Ticks the policy only on a new tactile frame: when a pad missed a FULL frame this cycle
  // (the hand published nothing new) the loop waits for the next cycle, and the watchdog's
  // StaleTactile follows if it goes on; a fault is always ticked (it ends the task).
  bool decide(double now_s) override;
  void command() override;
  const CycleTraffic* traffic() const override { return &hand_.last_cycle_traffic(); }
  const core::TaskLoop& loop() const { return loop_; }
  // When the next read cycle is due (the start plus one period per cycle read).
  double next_read_s() const { return start_s_ + static_cast<double>(cycles_) * period_s_; }
  // The per-cycle step limits the session set on the hand (BarrettHandConfig's velocities).
  const StepLimits& step_limits() const { return limits_; }
  // Cycles the policy waited through for want of a new tactile frame.
  std::uint64_t waits() const { return waits_; }

 private:
  HwTaskSession(BarrettHand& hand, core::Policy& policy, std::span<const core::MotorCounts> span,
                core::Waypoints* source, core::EventSink& events, const core::TaskConfig& task);
  // Marks the waypoints that became known since the last call.
  void mark_new_waypoints();

  BarrettHand& hand_;
  core::SpanWaypoints span_trajectory_;
  core::Waypoints& trajectory_;
  core::TaskConfig task_;
  core::TaskLoop loop_;
  std::size_t marked_waypoints_ = 0;
  StepLimits limits_;
  double start_s_ = 0.0;
  double period_s_;
  std::uint64_t cycles_ = 0;    // reads since the start
  std::uint64_t last_seq_ = 0;  // of the frame the policy last saw
  std::uint64_t waits_ = 0;
};

struct HwRunResult {
  core::TaskOutcome outcome;  // end == Running when stopped by a signal or max_cycles
  LoopStats timing;
  RtSetup realtime;
  bool interrupted = false;
};

// `hand` must be started. Applies the real-time settings to the calling thread. The fingers are
// first moved to the first waypoint within the step limits (a bounded-velocity move from where
// they are); a fault or a stop during that move ends the run before the task.
HwRunResult run_hw_task(BarrettHand& hand, core::Policy& policy,
                        std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                        const core::TaskConfig& task, const RtConfig& rt,
                        const std::atomic<bool>* stop = nullptr);

}  // namespace fingerbench::hw
