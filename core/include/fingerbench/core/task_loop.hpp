#pragma once
// The 30 Hz task loop: runs a finger joint trajectory (waypoints in motor counts) through a
// policy on a hand, pulling each waypoint from a core::Waypoints source when it gets to it.
// TaskLoop::tick() is one tactile frame (read, decide, command) so that drivers can step it by hand
// (a simulator interleaving physics, a test); run_task() paces it with a clock.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/policy.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/core/waypoints.hpp"

namespace fingerbench::core {

struct TaskConfig {
  double tactile_rate_hz = 30.0;
  double timeout_s = 600.0;  // task time (from start) after which the outcome is Timeout
  // The drive's torque ceiling. A policy's increment that would raise a finger's limit above it
  // is clipped to the ceiling (the rest counted in TaskOutcome::saturated_increments), so the
  // hand never receives a command it must refuse: a saturated finger can no longer be
  // readjusted, which is how a real finger's pressure decays past what torque can recover.
  double max_torque_nm = std::numeric_limits<double>::infinity();
};

enum class TaskEnd : std::uint8_t {
  Running,
  Completed,
  WeakContactStop,
  PressureChangeStop,
  Fault,
  Timeout,
};
const char* to_string(TaskEnd e);

struct TaskOutcome {
  TaskEnd end = TaskEnd::Running;
  int finger = 0;                // finger that stopped the task (1..3), else 0
  double time_s = 0.0;           // when it ended
  FingerValues pressures_kpa{};  // per-finger maximum pressure in the final frame
  FaultStatus fault{};           // the hand's fault when end == Fault
  std::size_t waypoints_done = 0;
  std::uint64_t ticks = 0;
  std::array<std::uint32_t, kFingerCount> readjustments{};  // torque increments per finger
  // Increments clipped (partly or wholly) at TaskConfig::max_torque_nm.
  std::array<std::uint32_t, kFingerCount> saturated_increments{};
};

class TaskLoop {
 public:
  TaskLoop(Hand& hand, Policy& policy, std::span<const MotorCounts> trajectory, EventSink& events,
           const TaskConfig& config = {});
  // `trajectory` must outlive the loop. Each frame asks it whether the next waypoint exists (a
  // lazy source produces that one), so Observation::waypoint_count tells the policy what the
  // whole trajectory would.
  TaskLoop(Hand& hand, Policy& policy, Waypoints& trajectory, EventSink& events,
           const TaskConfig& config = {});
  TaskLoop(const TaskLoop&) = delete;  // trajectory_ may refer to span_trajectory_
  TaskLoop& operator=(const TaskLoop&) = delete;

  // Resets the policy on the hand's current frame; the first tick is due at t0_s.
  void start(double t0_s);
  // One tactile frame at time now_s. Returns false once the task has ended.
  bool tick(double now_s);
  double next_tick_s() const { return next_tick_s_; }
  bool finished() const { return outcome_.end != TaskEnd::Running; }
  const TaskOutcome& outcome() const { return outcome_; }

 private:
  // The span's waypoints, or `source`'s when it is given.
  TaskLoop(Hand& hand, Policy& policy, std::span<const MotorCounts> span, Waypoints* source,
           EventSink& events, const TaskConfig& config);
  Observation observe(double now_s);
  void finish(TaskEnd end, int finger, double now_s, const FingerValues& p);

  Hand& hand_;
  Policy& policy_;
  SpanWaypoints span_trajectory_;  // the span constructor's source
  Waypoints& trajectory_;
  EventSink& events_;
  TaskConfig config_;
  double period_s_;
  double start_s_ = 0.0;
  double next_tick_s_ = 0.0;
  std::uint64_t tick_index_ = 0;
  TaskOutcome outcome_{};
};

// start(clock.now_s()), then tick at every period until the task ends; make_safe() at the end.
TaskOutcome run_task(Hand& hand, Clock& clock, Policy& policy,
                     std::span<const MotorCounts> trajectory, EventSink& events,
                     const TaskConfig& config = {});
TaskOutcome run_task(Hand& hand, Clock& clock, Policy& policy, Waypoints& trajectory,
                     EventSink& events, const TaskConfig& config = {});

}  // namespace fingerbench::core
