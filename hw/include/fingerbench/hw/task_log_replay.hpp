#pragma once
// `hw replay` of a log the host wrote with its marks (host_marks.hpp): the log is walked line by
// line and the task loop is driven exactly as the live run drove it. Each read cycle's window
// (between `read` and `window-end`) is decoded as BarrettHand decoded it live (positions in
// their plausible range, a tactile frame when every pad read completed within the window), the
// watchdog's faults come from the `fault` marks, torque limits and their ceiling are the host's,
// and the policy is reset at `start` and ticked at every `tick` at the recorded loop time. So the
// replay takes the live run's decisions, event for event.
#include <cstddef>
#include <string_view>
#include <vector>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/policy.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/hw/candump.hpp"

namespace fingerbench::hw {

struct TaskLogReplay {
  core::TaskOutcome outcome;  // end == Running when the log ends with the task running
  std::vector<core::MotorCounts> waypoints;  // the trajectory from the marks
  std::size_t cycles = 0;                    // read windows
  std::size_t tactile_frames = 0;            // cycles that published a tactile frame
  std::size_t incomplete_cycles = 0;         // cycles a read pad missed a FULL frame in
  std::size_t decode_errors = 0;             // hand frames in a window that did not decode
  core::MotorCounts final_positions{};       // decoded, at the last tick
  std::vector<std::string> warnings;         // "SOURCE:LINE:COLUMN: warning: ..."
};

// True when the log carries the host's task marks (else only decode_can_log applies).
bool has_task_marks(const CandumpLog& log);

// Throws CandumpError "SOURCE:LINE:COLUMN: ..." for marks out of order (a tick before start,
// a window that never closes) or a mark that does not parse.
TaskLogReplay replay_task_log(const CandumpLog& log, std::string_view source, core::Policy& policy,
                              core::EventSink& events);

}  // namespace fingerbench::hw
