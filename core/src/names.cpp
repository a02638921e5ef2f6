// String names of the core enumerations (stable: they appear in logs, JSON and databases).
#include "fingerbench/core/events.hpp"
#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/task_loop.hpp"

namespace fingerbench::core {

const char* to_string(Action a) {
  switch (a) {
    case Action::Advance:
      return "advance";
    case Action::Accept:
      return "accept";
    case Action::Readjust:
      return "readjust";
    case Action::Skip:
      return "skip";
    case Action::Stop:
      return "stop";
    case Action::Complete:
      return "complete";
    case Action::Regulate:
      return "regulate";
    case Action::Rebaseline:
      return "rebaseline";
  }
  return "?";
}

const char* to_string(Reason r) {
  switch (r) {
    case Reason::None:
      return "none";
    case Reason::PlannerStep:
      return "planner_step";
    case Reason::AboveReadjust:
      return "above_readjust";
    case Reason::BelowReadjust:
      return "below_readjust";
    case Reason::MaxReadjustmentsSafe:
      return "max_readjustments_above_safety";
    case Reason::NotInContact:
      return "not_in_contact";
    case Reason::WeakContact:
      return "weak_contact";
    case Reason::PressureChange:
      return "pressure_change";
    case Reason::LastWaypoint:
      return "last_waypoint";
    case Reason::PressureError:
      return "pressure_error";
    case Reason::CentreOfMassShift:
      return "centre_of_mass_shift";
  }
  return "?";
}

const char* to_string(HandFault f) {
  switch (f) {
    case HandFault::None:
      return "none";
    case HandFault::StaleTactile:
      return "stale_tactile";
    case HandFault::StalePosition:
      return "stale_position";
    case HandFault::PuckSilent:
      return "puck_silent";
    case HandFault::BusOff:
      return "bus_off";
    case HandFault::ValueOutOfRange:
      return "value_out_of_range";
    case HandFault::TorqueOverLimit:
      return "torque_over_limit";
    case HandFault::Other:
      return "other";
  }
  return "?";
}

const char* to_string(TaskEnd e) {
  switch (e) {
    case TaskEnd::Running:
      return "running";
    case TaskEnd::Completed:
      return "completed";
    case TaskEnd::WeakContactStop:
      return "weak_contact_stop";
    case TaskEnd::PressureChangeStop:
      return "pressure_change_stop";
    case TaskEnd::Fault:
      return "fault";
    case TaskEnd::Timeout:
      return "timeout";
  }
  return "?";
}

}  // namespace fingerbench::core
