#include "fingerbench/sim/sim_clock.hpp"

#include <cmath>
#include <stdexcept>

namespace fingerbench::sim {

void SimClock::sleep_until(double t_s) {
  if (!std::isfinite(t_s)) throw std::invalid_argument("SimClock::sleep_until: time is not finite");
  scene_.step_until(t_s);
}

}  // namespace fingerbench::sim
