#pragma once
// Decision events: every decision the policy takes, with its reason, goes to a caller-provided
// sink. Events are small PODs so emitting one never allocates.
#include <cstdint>

#include "fingerbench/core/types.hpp"

namespace fingerbench::core {

enum class Action : std::uint8_t {
  Advance,     // the next planner waypoint is commanded
  Accept,      // a finger's pressure is sufficient; go to the next finger
  Readjust,    // one torque increment for a finger this frame
  Skip,        // a finger is not in contact and is not checked
  Stop,        // the task stops (see reason)
  Complete,    // the last waypoint was executed and verified
  Regulate,    // a continuous regulator (non-paper policies) changed a torque
  Rebaseline,  // a policy re-established thresholds from a new equilibrium
};

enum class Reason : std::uint8_t {
  None,
  PlannerStep,           // Advance
  AboveReadjust,         // Accept: pressure >= readjustment threshold
  BelowReadjust,         // Readjust: pressure < readjustment threshold
  MaxReadjustmentsSafe,  // Accept: increments spent, pressure still >= safety threshold
  NotInContact,          // Skip: pressure below the contact floor
  WeakContact,           // Stop: increments spent and pressure < safety threshold
  PressureChange,        // Stop: |pressure - previous| > change threshold
  LastWaypoint,          // Complete
  PressureError,         // Regulate
  CentreOfMassShift,     // Rebaseline
};

const char* to_string(Action a);
const char* to_string(Reason r);

struct Event {
  double time_s = 0.0;
  std::uint64_t seq = 0;       // tactile frame sequence number
  std::uint32_t waypoint = 0;  // waypoints executed so far
  int finger = 0;              // 1..3, or 0 when not about one finger
  Action action = Action::Advance;
  Reason reason = Reason::None;
  FingerValues pressures_kpa{};  // every finger's maximum pressure in that frame
  double value = 0.0;            // action-specific: torque limit after a readjustment (N*m),
                                 // pressure change (kPa), increments spent, ...
};

class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void on_event(const Event& e) noexcept = 0;
};

// Discards events (benchmarks, counterfactual runs).
class NullEventSink final : public EventSink {
 public:
  void on_event(const Event&) noexcept override {}
};

}  // namespace fingerbench::core
