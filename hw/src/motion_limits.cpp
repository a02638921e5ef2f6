#include "fingerbench/hw/motion_limits.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace fingerbench::hw {
namespace {

constexpr const char* kMotorNames[] = {"F1", "F2", "F3", "spread"};

}  // namespace

StepLimits step_limits(int close_counts_per_ms, int open_counts_per_ms, double rate_hz) {
  if (close_counts_per_ms <= 0 || open_counts_per_ms <= 0)
    throw std::invalid_argument("step limits: the close and open velocities must be > 0");
  if (!(rate_hz > 0.0)) throw std::invalid_argument("step limits: the rate must be > 0");
  const auto per_cycle = [rate_hz](int v) {
    return static_cast<std::int32_t>(std::max(1.0, std::floor(v * 1000.0 / rate_hz)));
  };
  StepLimits l;
  l.close.fill(per_cycle(close_counts_per_ms));
  l.open.fill(per_cycle(open_counts_per_ms));
  return l;
}

void check_trajectory_steps(std::span<const core::MotorCounts> trajectory, const StepLimits& limits,
                            std::string_view source) {
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    for (std::size_t m = 0; m < trajectory[i].size(); ++m) {
      const std::int64_t step = std::int64_t{trajectory[i][m]} - std::int64_t{trajectory[i - 1][m]};
      const bool closing = step > 0;
      const std::int64_t limit = closing ? limits.close[m] : limits.open[m];
      if (std::llabs(step) <= limit) continue;
      throw TrajectoryRefused(
          std::string(source) + ": waypoint " + std::to_string(i + 1) + " (line " +
          std::to_string(i + 2) + "): " + kMotorNames[m] + " steps " + (closing ? "+" : "") +
          std::to_string(step) + " counts in one cycle, more than the " + std::to_string(limit) +
          " its " + (closing ? "close" : "open") + " velocity allows (nothing was moved)");
    }
  }
}

core::MotorCounts limit_step(const core::MotorCounts& from, const core::MotorCounts& to,
                             const StepLimits& limits) {
  core::MotorCounts out{};
  for (std::size_t m = 0; m < out.size(); ++m) {
    const std::int64_t lo = std::int64_t{from[m]} - limits.open[m];
    const std::int64_t hi = std::int64_t{from[m]} + limits.close[m];
    out[m] = static_cast<std::int32_t>(std::clamp<std::int64_t>(to[m], lo, hi));
  }
  return out;
}

}  // namespace fingerbench::hw
