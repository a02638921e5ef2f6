#pragma once
// The policy interface the task loop calls once per tactile frame. A policy is a pure decision
// maker: it sees an observation and answers with a command; the loop applies the command to the
// hand. The same policy object therefore runs in simulation, on the real hand and on a replayed
// log. tick() must not allocate or block.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/tactile.hpp"
#include "fingerbench/core/types.hpp"

namespace fingerbench::core {

struct Observation {
  double time_s = 0.0;
  std::uint64_t seq = 0;                // tactile frame sequence number
  FingerValues finger_max_kpa{};        // per-finger maximum pressure of this frame
  const TactileFrame* frame = nullptr;  // the full frame (centroid-based policies)
  const TactileLayout* layout = nullptr;
  MotorCounts positions{};
  FingerValues torque_limit_nm{};  // current torque limit per finger
  std::size_t waypoints_done = 0;  // waypoints already commanded
  // The waypoints known to exist (Waypoints::known_count): the whole trajectory's, or a lazy
  // source's so far; waypoints_done < waypoint_count exactly when a next waypoint exists.
  std::size_t waypoint_count = 0;
};

enum class Verdict : std::uint8_t { Continue, Completed, WeakContact, PressureChange };

struct Command {
  bool advance = false;            // command the next planner waypoint
  FingerValues torque_delta_nm{};  // change of each finger's torque limit this frame
  Verdict verdict = Verdict::Continue;
  int stop_finger = 0;  // 1..3 for WeakContact / PressureChange
};

// The event a policy emits about finger (1..3, or 0) in the frame of `obs`.
Event make_event(const Observation& obs, int finger, Action action, Reason reason, double value);

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string_view name() const noexcept = 0;
  // Called once before the first tick with the frame of the initial grasp.
  virtual void reset(const Observation& initial) = 0;
  virtual Command tick(const Observation& obs, EventSink& events) = 0;
};

}  // namespace fingerbench::core
