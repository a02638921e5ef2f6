#pragma once
// The host's marks in its own candump log: what `hw replay` needs to give the live run's decisions
// (which read cycle is a tick, which reading the initial grasp, which targets are waypoints).
// LoggingBus writes each as a comment line `# fingerbench TEXT`, which canplayer skips:
//   task rate_hz=R timeout_s=T max_torque_nm=M torque_ceiling_nm=C initial_torque_nm=A,B,C
//        pads=1,1,1,0 min_counts=A,B,C,D max_counts=A,B,C,D     before the loop
//   waypoint F1,F2,F3,SPREAD     the trajectory, one mark per waypoint, in order
//   read t=T                     a read cycle's window opens (after the late frames were drained)
//   window-end bus_off=0|1       it closed; the replies in between are the cycle's
//   fault CODE MOTOR NAME        the watchdog latched this fault at the read
//   start t=T                    the policy was reset on the last published reading
//   tick t=T                     one policy tick on it
// Numbers are printed exactly (%.17g), so the replay works on the live run's very doubles.
#include <array>
#include <string>
#include <string_view>

#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/hw/candump.hpp"

namespace fingerbench::hw {

// The settings of the host's hand and task loop that decide what the policy sees.
struct TaskMark {
  core::TaskConfig task{};
  double torque_ceiling_nm = 0.0;
  core::FingerValues initial_torque_nm{};
  std::array<bool, core::kMotorCount> pads{};  // pads the loop reads (motor order)
  core::MotorCounts min_counts{};              // plausible measured counts
  core::MotorCounts max_counts{};
};

enum class MarkKind : std::uint8_t { Task, Waypoint, Read, WindowEnd, Fault, Start, Tick, Other };

struct ParsedMark {
  MarkKind kind = MarkKind::Other;
  double t = 0.0;              // Read, Start, Tick
  bool bus_off = false;        // WindowEnd
  core::FaultStatus fault{};   // Fault
  core::MotorCounts counts{};  // Waypoint
  TaskMark task{};             // Task
};

std::string format_task_mark(const TaskMark& m);
std::string format_waypoint_mark(const core::MotorCounts& w);
std::string format_time_mark(MarkKind kind, double t);  // Read, Start, Tick
std::string format_window_end_mark(bool bus_off);
std::string format_fault_mark(const core::FaultStatus& f);

// Kinds this version does not know are Other (skipped); a known mark that does not parse throws
// CandumpError "SOURCE:LINE:COLUMN: ...".
ParsedMark parse_mark(const HostMark& mark, std::string_view source);

}  // namespace fingerbench::hw
