#include "fingerbench/core/task_loop.hpp"

#include <stdexcept>

namespace fingerbench::core {

TaskLoop::TaskLoop(Hand& hand, Policy& policy, std::span<const MotorCounts> trajectory,
                   EventSink& events, const TaskConfig& config)
    : TaskLoop(hand, policy, trajectory, nullptr, events, config) {}

TaskLoop::TaskLoop(Hand& hand, Policy& policy, Waypoints& trajectory, EventSink& events,
                   const TaskConfig& config)
    : TaskLoop(hand, policy, {}, &trajectory, events, config) {}

TaskLoop::TaskLoop(Hand& hand, Policy& policy, std::span<const MotorCounts> span, Waypoints* source,
                   EventSink& events, const TaskConfig& config)
    : hand_(hand),
      policy_(policy),
      span_trajectory_(span),
      trajectory_(source != nullptr ? *source : span_trajectory_),
      events_(events),
      config_(config) {
  if (!(config_.tactile_rate_hz > 0.0))
    throw std::invalid_argument("task: tactile_rate_hz must be > 0");
  if (!(config_.timeout_s > 0.0)) throw std::invalid_argument("task: timeout_s must be > 0");
  if (!(config_.max_torque_nm > 0.0))
    throw std::invalid_argument("task: max_torque_nm must be > 0");
  period_s_ = 1.0 / config_.tactile_rate_hz;
}

Observation TaskLoop::observe(double now_s) {
  const TactileFrame& frame = hand_.tactile();
  const TactileLayout& layout = hand_.tactile_layout();
  Observation obs;
  obs.time_s = now_s;
  obs.seq = frame.seq;
  obs.frame = &frame;
  obs.layout = &layout;
  obs.finger_max_kpa = finger_max_pressure(layout, frame.pressures_kpa);
  obs.positions = hand_.positions();
  for (int f = 1; f <= kFingerCount; ++f)
    obs.torque_limit_nm[static_cast<std::size_t>(f - 1)] = hand_.torque_limit(f);
  obs.waypoints_done = outcome_.waypoints_done;
  // Policies ask only whether there is a next waypoint (waypoints_done < waypoint_count): a lazy
  // source answers by producing it, and the count below includes it exactly when it exists.
  trajectory_.has(outcome_.waypoints_done);
  obs.waypoint_count = trajectory_.known_count();
  return obs;
}

void TaskLoop::start(double t0_s) {
  outcome_ = TaskOutcome{};
  start_s_ = t0_s;
  next_tick_s_ = t0_s;
  tick_index_ = 0;
  policy_.reset(observe(t0_s));
}

void TaskLoop::finish(TaskEnd end, int finger, double now_s, const FingerValues& p) {
  outcome_.end = end;
  outcome_.finger = finger;
  outcome_.time_s = now_s;
  outcome_.pressures_kpa = p;
  hand_.make_safe();
}

bool TaskLoop::tick(double now_s) {
  if (finished()) return false;
  if (const FaultStatus fault = hand_.fault()) {
    outcome_.fault = fault;
    finish(TaskEnd::Fault, 0, now_s, outcome_.pressures_kpa);
    return false;
  }
  const Observation obs = observe(now_s);
  if (now_s - start_s_ >= config_.timeout_s) {
    finish(TaskEnd::Timeout, 0, now_s, obs.finger_max_kpa);
    return false;
  }
  const Command cmd = policy_.tick(obs, events_);
  for (int f = 0; f < kFingerCount; ++f) {
    const auto i = static_cast<std::size_t>(f);
    double delta = cmd.torque_delta_nm[i];
    if (delta == 0.0) continue;
    if (delta > 0.0) ++outcome_.readjustments[i];
    const double headroom = config_.max_torque_nm - obs.torque_limit_nm[i];
    if (delta > headroom) {
      ++outcome_.saturated_increments[i];
      delta = headroom;
      if (delta <= 0.0) continue;
    }
    hand_.increment_torque(f + 1, delta);
  }
  if (cmd.advance && outcome_.waypoints_done < obs.waypoint_count) {
    hand_.command_positions(trajectory_.at(outcome_.waypoints_done));
    ++outcome_.waypoints_done;
  }
  ++tick_index_;
  outcome_.ticks = tick_index_;
  outcome_.pressures_kpa = obs.finger_max_kpa;
  next_tick_s_ = start_s_ + static_cast<double>(tick_index_) * period_s_;
  switch (cmd.verdict) {
    case Verdict::Continue:
      return true;
    case Verdict::Completed:
      finish(TaskEnd::Completed, 0, now_s, obs.finger_max_kpa);
      break;
    case Verdict::WeakContact:
      finish(TaskEnd::WeakContactStop, cmd.stop_finger, now_s, obs.finger_max_kpa);
      break;
    case Verdict::PressureChange:
      finish(TaskEnd::PressureChangeStop, cmd.stop_finger, now_s, obs.finger_max_kpa);
      break;
  }
  return false;
}

TaskOutcome run_task(Hand& hand, Clock& clock, Policy& policy,
                     std::span<const MotorCounts> trajectory, EventSink& events,
                     const TaskConfig& config) {
  SpanWaypoints source(trajectory);
  return run_task(hand, clock, policy, source, events, config);
}

TaskOutcome run_task(Hand& hand, Clock& clock, Policy& policy, Waypoints& trajectory,
                     EventSink& events, const TaskConfig& config) {
  TaskLoop loop(hand, policy, trajectory, events, config);
  loop.start(clock.now_s());
  while (loop.tick(clock.now_s())) clock.sleep_until(loop.next_tick_s());
  return loop.outcome();
}

}  // namespace fingerbench::core
