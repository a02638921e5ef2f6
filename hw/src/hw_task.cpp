#include "fingerbench/hw/hw_task.hpp"

#include "fingerbench/hw/host_marks.hpp"

namespace fingerbench::hw {

HwTaskSession::HwTaskSession(BarrettHand& hand, core::Policy& policy,
                             std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                             const core::TaskConfig& task)
    : HwTaskSession(hand, policy, trajectory, nullptr, events, task) {}

HwTaskSession::HwTaskSession(BarrettHand& hand, core::Policy& policy, core::Waypoints& trajectory,
                             core::EventSink& events, const core::TaskConfig& task)
    : HwTaskSession(hand, policy, {}, &trajectory, events, task) {}

HwTaskSession::HwTaskSession(BarrettHand& hand, core::Policy& policy,
                             std::span<const core::MotorCounts> span, core::Waypoints* source,
                             core::EventSink& events, const core::TaskConfig& task)
    : hand_(hand),
      span_trajectory_(span),
      trajectory_(source != nullptr ? *source : span_trajectory_),
      task_(task),
      loop_(hand, policy, trajectory_, events, task),
      period_s_(1.0 / task.tactile_rate_hz) {}

void HwTaskSession::mark_new_waypoints() {
  // The loop asks only for the next waypoint (TaskLoop::observe); asking first changes nothing
  // for a lazy source and puts the waypoint's mark before the tick that uses it.
  trajectory_.has(loop_.outcome().waypoints_done);
  for (; marked_waypoints_ < trajectory_.known_count(); ++marked_waypoints_)
    hand_.annotate(format_waypoint_mark(trajectory_.at(marked_waypoints_)));
}

void HwTaskSession::start(double now_s) {
  if (hand_.takes_marks()) {
    TaskMark m;
    m.task = task_;
    const BarrettHandConfig& c = hand_.config();
    m.torque_ceiling_nm = c.torque_ceiling_nm;
    for (int f = 1; f <= core::kFingerCount; ++f)
      m.initial_torque_nm[static_cast<std::size_t>(f - 1)] = hand_.torque_limit(f);
    for (std::size_t i = 0; i < m.pads.size(); ++i)
      m.pads[i] = hand_.puck(static_cast<core::Motor>(i)).pad_read;
    m.min_counts = c.min_counts;
    m.max_counts = c.max_counts;
    hand_.annotate(format_task_mark(m));
  }
  // The policy is reset on a fresh reading of the initial grasp.
  hand_.read_cycle(now_s);
  if (hand_.takes_marks()) {
    mark_new_waypoints();
    hand_.annotate(format_time_mark(MarkKind::Start, now_s));
  }
  start_s_ = now_s;
  cycles_ = 0;
  last_seq_ = hand_.tactile().seq;
  loop_.start(now_s);
}

void HwTaskSession::read(double now_s) {
  hand_.read_cycle(now_s);
  ++cycles_;
}

bool HwTaskSession::decide(double now_s) {
  if (loop_.finished()) return false;
  if (hand_.tactile().seq == last_seq_ && !hand_.fault()) {
    ++waits_;
    return true;
  }
  last_seq_ = hand_.tactile().seq;
  if (hand_.takes_marks()) {
    mark_new_waypoints();
    hand_.annotate(format_time_mark(MarkKind::Tick, now_s));
  }
  return loop_.tick(now_s);
}

void HwTaskSession::command() { hand_.command_cycle(); }

HwRunResult run_hw_task(BarrettHand& hand, core::Policy& policy,
                        std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                        const core::TaskConfig& task, const RtConfig& rt,
                        const std::atomic<bool>* stop) {
  HwRunResult result;
  result.realtime = apply_realtime(rt);
  HwTaskSession session(hand, policy, trajectory, events, task);
  RealClock clock;
  session.start(clock.now_s());
  RtConfig paced = rt;
  paced.rate_hz = task.tactile_rate_hz;
  try {
    result.timing = run_periodic(session, clock, paced, stop);
  } catch (...) {
    hand.make_safe();
    throw;
  }
  result.outcome = session.loop().outcome();
  result.interrupted = result.timing.stopped;
  // TaskLoop already made the hand safe when the task ended; a stop or max_cycles did not.
  if (!session.loop().finished()) hand.make_safe();
  return result;
}

}  // namespace fingerbench::hw
