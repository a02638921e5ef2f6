#pragma once
// Finger joint trajectories as CSV: header `F1,F2,F3,SPREAD`, then one waypoint per row in motor
// encoder counts (integers, Motor order). Errors name FILE:LINE:COLUMN.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fingerbench/core/types.hpp"

namespace fingerbench::io {

using Trajectory = std::vector<core::MotorCounts>;

Trajectory parse_trajectory(std::string_view text, std::string name = "<string>");
Trajectory read_trajectory(const std::filesystem::path& path);
std::string format_trajectory(std::span<const core::MotorCounts> waypoints);
void write_trajectory(const std::filesystem::path& path,
                      std::span<const core::MotorCounts> waypoints);

}  // namespace fingerbench::io
