#pragma once
// The core task loop on the real hand, paced by the real-time loop: read = BarrettHand::read_cycle,
// decide = core::TaskLoop::tick (the very policy code the simulator runs), command =
// BarrettHand::command_cycle. However the task ends (outcome, fault, Ctrl-C) the hand is made safe.
#include <atomic>
#include <span>

#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/hw/rt_loop.hpp"

namespace fingerbench::hw {

struct HwRunResult {
  core::TaskOutcome outcome;  // end == Running when stopped by a signal or max_cycles
  LoopStats timing;
  RtSetup realtime;
  bool interrupted = false;
};

// `hand` must be started. Applies the real-time settings to the calling thread.
HwRunResult run_hw_task(BarrettHand& hand, core::Policy& policy,
                        std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                        const core::TaskConfig& task, const RtConfig& rt,
                        const std::atomic<bool>* stop = nullptr);

}  // namespace fingerbench::hw
