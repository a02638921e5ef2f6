#include "fingerbench/core/waypoints.hpp"

namespace fingerbench::core {

std::vector<MotorCounts> all_waypoints(Waypoints& source) {
  std::vector<MotorCounts> out;
  for (std::size_t i = 0; source.has(i); ++i) out.push_back(source.at(i));
  return out;
}

}  // namespace fingerbench::core
