#pragma once
// The joint trajectory a task runs (waypoints in motor counts), read waypoint by waypoint, so
// that a source may produce each waypoint only when the task gets to it: a simulated trial plans
// the part of the path its task reaches instead of the whole path up front.
#include <cstddef>
#include <span>
#include <vector>

#include "fingerbench/core/types.hpp"

namespace fingerbench::core {

class Waypoints {
 public:
  virtual ~Waypoints() = default;
  // Whether waypoint i exists. A lazy source produces the waypoints up to i to answer.
  virtual bool has(std::size_t i) = 0;
  // Waypoint i, once has(i) said it exists; valid as long as the source.
  virtual const MotorCounts& at(std::size_t i) const = 0;
  // The waypoints known to exist: all of them for an eager source, those produced so far for a
  // lazy one. Either way known_count() > i exactly when has(i) returned true.
  virtual std::size_t known_count() const = 0;
};

// An eager trajectory already in memory.
class SpanWaypoints final : public Waypoints {
 public:
  explicit SpanWaypoints(std::span<const MotorCounts> waypoints = {}) : waypoints_(waypoints) {}
  bool has(std::size_t i) override { return i < waypoints_.size(); }
  const MotorCounts& at(std::size_t i) const override { return waypoints_[i]; }
  std::size_t known_count() const override { return waypoints_.size(); }

 private:
  std::span<const MotorCounts> waypoints_;
};

// Every waypoint of `source`, produced to its end (for a consumer that needs the whole
// trajectory, e.g. a file for a host).
std::vector<MotorCounts> all_waypoints(Waypoints& source);

}  // namespace fingerbench::core
