#include "fingerbench/hw/hw_task.hpp"

namespace fingerbench::hw {
namespace {

class HandTask final : public PhasedTask {
 public:
  HandTask(BarrettHand& hand, core::TaskLoop& loop) : hand_(hand), loop_(loop) {}
  void read(double now_s) override { hand_.read_cycle(now_s); }
  bool decide(double now_s) override { return loop_.tick(now_s); }
  void command() override { hand_.command_cycle(); }
  const CycleTraffic* traffic() const override { return &hand_.last_cycle_traffic(); }

 private:
  BarrettHand& hand_;
  core::TaskLoop& loop_;
};

}  // namespace

HwRunResult run_hw_task(BarrettHand& hand, core::Policy& policy,
                        std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                        const core::TaskConfig& task, const RtConfig& rt,
                        const std::atomic<bool>* stop) {
  HwRunResult result;
  result.realtime = apply_realtime(rt);
  core::TaskLoop loop(hand, policy, trajectory, events, task);
  RealClock clock;
  // The policy is reset on a fresh reading of the initial grasp.
  hand.read_cycle(clock.now_s());
  loop.start(clock.now_s());
  HandTask phased(hand, loop);
  RtConfig paced = rt;
  paced.rate_hz = task.tactile_rate_hz;
  try {
    result.timing = run_periodic(phased, clock, paced, stop);
  } catch (...) {
    hand.make_safe();
    throw;
  }
  result.outcome = loop.outcome();
  result.interrupted = result.timing.stopped;
  // TaskLoop already made the hand safe when the task ended; a stop or max_cycles did not.
  if (!loop.finished()) hand.make_safe();
  return result;
}

}  // namespace fingerbench::hw
