#include "fingerbench/core/policy.hpp"

namespace fingerbench::core {

Event make_event(const Observation& obs, int finger, Action action, Reason reason, double value) {
  Event e;
  e.time_s = obs.time_s;
  e.seq = obs.seq;
  e.waypoint = static_cast<std::uint32_t>(obs.waypoints_done);
  e.finger = finger;
  e.action = action;
  e.reason = reason;
  e.pressures_kpa = obs.finger_max_kpa;
  e.value = value;
  return e;
}

}  // namespace fingerbench::core
