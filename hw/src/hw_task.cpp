#include "fingerbench/hw/hw_task.hpp"

#include <algorithm>
#include <cstdlib>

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
      limits_(hw::step_limits(hand.config().close_velocity, hand.config().open_velocity,
                              task.tactile_rate_hz)),
      period_s_(1.0 / task.tactile_rate_hz) {
  hand.set_step_limits(limits_);
}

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

namespace {

// Moves the fingers to the first waypoint before the task: one round of SET P per cycle, each
// step within the hand's step limits, until the targets sent are the waypoint.
class Approach final : public PhasedTask {
 public:
  Approach(BarrettHand& hand, const core::MotorCounts& target) : hand_(hand) {
    const BarrettHandConfig& c = hand.config();
    for (std::size_t m = 0; m < target_.size(); ++m)
      target_[m] = std::clamp(target[m], c.command_min[m], c.command_max[m]);
  }
  void read(double now_s) override { hand_.read_cycle(now_s); }
  bool decide(double) override {
    moving_ = !hand_.fault() && hand_.sent_targets() != target_;
    return moving_;
  }
  void command() override {
    if (!moving_) return;  // run_periodic commands after the last decide too
    hand_.command_positions(target_);
    hand_.command_cycle();
  }
  const CycleTraffic* traffic() const override { return &hand_.last_cycle_traffic(); }
  bool reached() const { return hand_.sent_targets() == target_; }
  // Cycles enough for the longest step at the limits, and two to spare.
  std::uint64_t cycles_needed(const StepLimits& l) const {
    std::int64_t n = 0;
    for (std::size_t m = 0; m < target_.size(); ++m) {
      const std::int64_t d = std::int64_t{target_[m]} - hand_.sent_targets()[m];
      const std::int64_t step = d > 0 ? l.close[m] : l.open[m];
      n = std::max<std::int64_t>(n, (std::llabs(d) + step - 1) / step);
    }
    return static_cast<std::uint64_t>(n) + 2;
  }

 private:
  BarrettHand& hand_;
  core::MotorCounts target_{};
  bool moving_ = false;
};

}  // namespace

HwRunResult run_hw_task(BarrettHand& hand, core::Policy& policy,
                        std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                        const core::TaskConfig& task, const RtConfig& rt,
                        const std::atomic<bool>* stop) {
  HwRunResult result;
  result.realtime = apply_realtime(rt);
  HwTaskSession session(hand, policy, trajectory, events, task);
  RealClock clock;
  RtConfig paced = rt;
  paced.rate_hz = task.tactile_rate_hz;
  try {
    if (!trajectory.empty()) {
      Approach approach(hand, trajectory.front());
      RtConfig bounded = paced;
      bounded.max_cycles = approach.cycles_needed(session.step_limits());
      const LoopStats moved = run_periodic(approach, clock, bounded, stop);
      if (!approach.reached()) {
        hand.make_safe();
        result.interrupted = moved.stopped;
        result.outcome.fault = hand.fault();
        if (hand.fault()) result.outcome.end = core::TaskEnd::Fault;
        result.timing = moved;
        return result;
      }
    }
    session.start(clock.now_s());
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
