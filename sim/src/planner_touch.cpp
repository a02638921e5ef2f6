// One finger's unknown: the motor count at which its links just reach -squeeze on the object.
// The signed distance falls as the finger closes, so bracket from the start count (steps doubling
// up to a maximum, so a thin wall is never stepped over) and narrow the bracket to one count.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fingerbench/sim/planner.hpp"
#include "planner_step.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

std::string step_name(int step) {
  return step == 0 ? std::string("the grasp (step 0)") : "step " + std::to_string(step);
}

}  // namespace

PlanError::PlanError(int step, int finger, const std::string& what)
    : std::runtime_error(what), step_(step), finger_(finger) {}

std::int32_t solve_touch(const ContactScene& scene, int finger, const core::MotorCounts& counts,
                         const Eigen::Isometry3d& object_pose, const PlannerOptions& options,
                         int step) {
  if (finger < 1 || finger > core::kFingerCount) {
    throw std::out_of_range("planner: finger " + std::to_string(finger) + " is not 1..3");
  }
  if (options.bracket_first_step_counts < 1 ||
      options.bracket_max_step_counts < options.bracket_first_step_counts) {
    throw std::invalid_argument(
        "planner: bracket steps must satisfy 1 <= bracket_first_step_counts <= "
        "bracket_max_step_counts");
  }
  const std::int32_t max_counts = kin::proximal_counts(kin::kProximalMaxRad);
  const double target_m = -options.squeeze_m;
  const auto k = static_cast<std::size_t>(finger - 1);
  core::MotorCounts c = counts;
  // f > 0: the finger is short of the target and must close.
  auto f = [&](std::int32_t finger_counts) {
    c[k] = finger_counts;
    return scene.finger_distance(finger, kin::joint_angles(c), object_pose) - target_m;
  };

  // Bracket: walk from the start count towards the target in doubling steps.
  const std::int32_t start = std::clamp(counts[k], std::int32_t{0}, max_counts);
  std::int32_t open_side = start;    // f > 0 here
  std::int32_t closed_side = start;  // f <= 0 here
  double f_open = 0.0;
  double f_closed = 0.0;
  std::int32_t step_counts = options.bracket_first_step_counts;
  double f_at = f(start);
  const bool closing = f_at > 0.0;
  std::int32_t at = start;
  while ((f_at > 0.0) == closing) {
    if (closing) {
      open_side = at;
      f_open = f_at;
    } else {
      closed_side = at;
      f_closed = f_at;
    }
    if (closing && at == max_counts) {
      throw PlanError(step, finger,
                      "planner: at " + step_name(step) + ", finger F" + std::to_string(finger) +
                          " cannot reach the object's surface within its joint range (joint "
                          "limit): fully "
                          "closed (" +
                          std::to_string(max_counts) + " counts) it is still " + detail::mm(f_at) +
                          " short of the target");
    }
    if (!closing && at == 0) {
      throw PlanError(step, finger,
                      "planner: at " + step_name(step) + ", finger F" + std::to_string(finger) +
                          " cannot clear the object's surface within its joint range (joint "
                          "limit): fully "
                          "open (0 counts) it still penetrates " +
                          detail::mm(-f_at - target_m) + " into the object");
    }
    at = closing ? std::min(max_counts, at + step_counts)
                 : std::max(std::int32_t{0}, at - step_counts);
    step_counts = std::min(options.bracket_max_step_counts, 2 * step_counts);
    f_at = f(at);
  }
  if (closing) {
    closed_side = at;
    f_closed = f_at;
  } else {
    open_side = at;
    f_open = f_at;
  }
  // Invariant: f(open_side) > 0 >= f(closed_side), open_side < closed_side. The distance is
  // smooth in the counts except where the touching link or feature changes, so a secant guess
  // and its neighbour usually close the bracket at once; a bisection follows any secant step that
  // did not at least halve the bracket, which bounds the work like plain bisection.
  bool secant = true;
  while (closed_side - open_side > 1) {
    const std::int32_t width = closed_side - open_side;
    std::int32_t guess = open_side + width / 2;
    if (secant) {
      const double t = f_open / (f_open - f_closed);  // in (0, 1]
      guess = std::clamp(open_side + static_cast<std::int32_t>(std::floor(t * width)),
                         open_side + 1, closed_side - 1);
    }
    const double f_guess = f(guess);
    if (f_guess > 0.0) {
      open_side = guess;
      f_open = f_guess;
    } else {
      closed_side = guess;
      f_closed = f_guess;
    }
    if (secant && closed_side - open_side > 1) {
      // The neighbour on the far side of the guess: closes the bracket if the guess was right.
      const std::int32_t next = f_guess > 0.0 ? guess + 1 : guess - 1;
      const double f_next = f(next);
      if (f_next > 0.0) {
        open_side = next;
        f_open = f_next;
      } else {
        closed_side = next;
        f_closed = f_next;
      }
    }
    secant = !secant || 2 * (closed_side - open_side) <= width;
  }
  return closed_side;  // the first count that reaches the target
}

core::MotorCounts nominal_grasp(const objects::ObjectSpec& object,
                                const Eigen::Isometry3d& object_pose, double spread_rad,
                                const PlannerOptions& options) {
  if (!std::isfinite(spread_rad) || spread_rad < 0.0 || spread_rad > kin::kSpreadMaxRad) {
    throw std::invalid_argument("planner: spread " + std::to_string(spread_rad) +
                                " rad is outside 0..pi");
  }
  const ContactScene scene(object, options.hand);
  core::MotorCounts counts{};
  counts[static_cast<std::size_t>(core::Motor::Spread)] = kin::spread_counts(spread_rad);
  // Close each finger from fully open; the fingers do not interact, so their order is irrelevant.
  for (int finger = 1; finger <= core::kFingerCount; ++finger) {
    core::MotorCounts open = counts;
    open[static_cast<std::size_t>(finger - 1)] = 0;
    counts[static_cast<std::size_t>(finger - 1)] =
        solve_touch(scene, finger, open, object_pose, options, 0);
  }
  return counts;
}

}  // namespace fingerbench::sim
