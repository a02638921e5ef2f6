// The object path split into steps, each step solved for rolling (planner_rolling), the step's
// feasibility (joint limits, contacts on their links, rolling) and the error model on top.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "fingerbench/sim/planner.hpp"
#include "planner_rolling.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

constexpr int kMaxSteps = 1'000'000;
constexpr auto kSpread = static_cast<std::size_t>(core::Motor::Spread);
// A contact this close to the fingertip end of the distal link (or to the knuckle end of the
// proximal one) is on the link's end edge: rolling on would carry it off the link.
constexpr double kLinkEndMarginM = 1e-4;

bool at_link_end(const kin::HandGeometry& hand, const FingerContact& c) {
  return (c.link == kin::Link::Distal && c.along_link_m >= hand.a3_m - kLinkEndMarginM) ||
         (c.link == kin::Link::Proximal && c.along_link_m <= kLinkEndMarginM);
}

void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string("planner: ") + field + " is not finite");
  }
}

// Standard normal deviates from mt19937_64 by Box-Muller (hand-written: std::normal_distribution
// differs between standard libraries, and a seed must give the same trajectory everywhere).
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    constexpr double kTwoPow53 = 9007199254740992.0;
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) / kTwoPow53;  // (0, 1]
    const double u2 = static_cast<double>(engine_() >> 11) / kTwoPow53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

void validate(const PlannerErrorModel& e) {
  require_finite(e.bias_counts, "error model bias_counts");
  for (double b : e.finger_bias_counts) require_finite(b, "error model finger_bias_counts");
  require_finite(e.noise_counts, "error model noise_counts");
  require_finite(e.size_error, "error model size_error");
  if (e.noise_counts < 0.0) {
    throw std::invalid_argument("planner: error model noise_counts must be >= 0");
  }
  if (e.size_error <= -1.0) {
    throw std::invalid_argument("planner: error model size_error must be > -1 (a positive size)");
  }
}

std::int32_t spread_at(std::int32_t start_counts, const ObjectPath& path, double fraction,
                       int step) {
  const std::int32_t counts = start_counts + kin::spread_counts(fraction * path.spread_delta_rad);
  if (counts < 0 || counts > kin::spread_counts(kin::kSpreadMaxRad)) {
    throw PlanError(step, 0,
                    "planner: at step " + std::to_string(step) + ", the spread (" +
                        std::to_string(counts) + " counts) leaves its range 0..pi");
  }
  return counts;
}

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f mm", m * 1000.0);
  return buf;
}

std::string at_finger(int step, int finger) {
  return "planner: at step " + std::to_string(step) + ", finger F" + std::to_string(finger);
}

// The rolling solution needs a count beyond the finger's range.
void require_in_joint_range(const std::array<double, core::kFingerCount>& counts, int step) {
  const double max_counts = kin::proximal_counts(kin::kProximalMaxRad);
  for (int f = 1; f <= core::kFingerCount; ++f) {
    const double c = counts[static_cast<std::size_t>(f - 1)];
    if (c < 0.0 || c > max_counts) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    " reaches a joint limit: rolling the object needs %.0f counts, beyond %s "
                    "(%.0f counts)",
                    c, c < 0.0 ? "fully open" : "fully closed", c < 0.0 ? 0.0 : max_counts);
      throw PlanError(step, f, at_finger(step, f) + buf);
    }
  }
}

// A contact that rolled onto the end edge of the finger (past the fingertip or the knuckle) is
// leaving it. One that was there already (a grasp on the fingertip's edge) may pivot about it.
void require_on_link(const kin::HandGeometry& hand, const FingerContact& before,
                     const FingerContact& c, int step, int f) {
  if (!at_link_end(hand, c) || at_link_end(hand, before)) return;
  if (c.link == kin::Link::Distal) {
    throw PlanError(step, f,
                    at_finger(step, f) + ": the contact leaves the link past the fingertip (" +
                        mm(c.along_link_m) + " along the distal link of " + mm(hand.a3_m) + ")");
  }
  throw PlanError(step, f,
                  at_finger(step, f) +
                      ": the contact leaves the link at the knuckle end of the proximal link (" +
                      mm(c.along_link_m) + " along it)");
}

}  // namespace

int ObjectPath::step_count() const {
  require_finite(translation_m.x(), "path translation x");
  require_finite(translation_m.y(), "path translation y");
  require_finite(translation_m.z(), "path translation z");
  require_finite(rotation_rad, "path rotation");
  require_finite(spread_delta_rad, "path spread delta");
  if (rotation_rad != 0.0 && !(rotation_axis.norm() > 1e-12)) {
    throw std::invalid_argument("planner: path rotation axis is zero");
  }
  if (steps < 0 || steps > kMaxSteps) {
    throw std::invalid_argument("planner: path steps must be 0 (from step sizes) .. " +
                                std::to_string(kMaxSteps));
  }
  if (steps > 0) return steps;
  double n = 1.0;
  const double length = translation_m.norm();
  const double angle = std::max(std::abs(rotation_rad), std::abs(spread_delta_rad));
  if (length > 0.0) {
    if (!(max_step_m > 0.0)) throw std::invalid_argument("planner: max_step_m must be > 0");
    n = std::max(n, std::ceil(length / max_step_m));
  }
  if (angle > 0.0) {
    if (!(max_step_rad > 0.0)) throw std::invalid_argument("planner: max_step_rad must be > 0");
    n = std::max(n, std::ceil(angle / max_step_rad));
  }
  if (!(n <= kMaxSteps)) {
    throw std::invalid_argument("planner: the path needs more than " + std::to_string(kMaxSteps) +
                                " steps; use larger step sizes");
  }
  return static_cast<int>(n);
}

std::vector<core::MotorCounts> Plan::trajectory() const {
  std::vector<core::MotorCounts> out;
  out.reserve(waypoints.size());
  for (const PlanWaypoint& w : waypoints) out.push_back(w.counts);
  return out;
}

Plan plan_path(const objects::ObjectSpec& object, const Grasp& grasp, const ObjectPath& path,
               const PlannerOptions& options, const PlannerErrorModel& errors) {
  validate(errors);
  require_finite(options.squeeze_m, "squeeze_m");
  if (!(options.max_slide_per_step_m > 0.0) || !std::isfinite(options.max_slide_per_step_m)) {
    throw std::invalid_argument("planner: max_slide_per_step_m must be > 0 and finite");
  }
  const int steps = path.step_count();
  const detail::StepMotion motion = detail::step_motion(path, steps);
  const ContactScene scene(object, options.hand, 1.0 + errors.size_error);
  const std::int32_t max_counts = kin::proximal_counts(kin::kProximalMaxRad);

  auto touch_at = [](const PlanWaypoint& w) {
    core::MotorCounts at = w.counts;
    for (std::size_t k = 0; k < core::kFingerCount; ++k) at[k] = w.touch_counts[k];
    return at;
  };
  auto contacts_at = [&](PlanWaypoint& w) {
    const kin::JointAngles q = kin::joint_angles(touch_at(w));
    for (int f = 1; f <= core::kFingerCount; ++f) {
      w.contacts[static_cast<std::size_t>(f - 1)] = scene.finger_contact(f, q, w.object_pose);
    }
  };

  // Step 0: where the believed object is touched from the grasp. A failure here always throws:
  // the grasp does not touch the object, so there is nothing to plan from.
  PlanWaypoint previous;
  previous.counts = grasp.counts;
  previous.object_pose = grasp.object_pose;
  for (int f = 1; f <= core::kFingerCount; ++f) {
    previous.touch_counts[static_cast<std::size_t>(f - 1)] =
        solve_touch(scene, f, grasp.counts, grasp.object_pose, options, 0);
  }
  const auto touch0 = previous.touch_counts;
  contacts_at(previous);

  Plan plan;
  plan.planned_steps = steps;
  plan.waypoints.reserve(static_cast<std::size_t>(steps) + 1);
  plan.waypoints.push_back(previous);

  // Warm start: each step's free components and count increments start from the previous step's.
  detail::RollingGuess increments;
  increments.free = Eigen::VectorXd::Zero(motion.free_count());
  const bool object_moves = motion.translation.norm() > 0.0 || motion.rotation.norm() > 0.0;

  GaussianSource gauss(errors.seed);
  std::array<double, core::kFingerCount> accumulated_error{};
  for (int i = 1; i <= steps; ++i) {
    const double fraction = static_cast<double>(i) / steps;
    PlanWaypoint w;
    try {
      const std::int32_t spread = spread_at(grasp.counts[kSpread], path, fraction, i);
      w.counts[kSpread] = spread;
      if (!object_moves && spread == previous.counts[kSpread]) {
        // Nothing moves: the contacts stay where they are.
        w.object_pose = previous.object_pose;
        w.touch_counts = previous.touch_counts;
      } else {
        detail::RollingGuess guess = increments;
        for (std::size_t k = 0; k < core::kFingerCount; ++k) {
          guess.counts[k] = previous.touch_counts[k] + increments.counts[k];
        }
        auto solve = [&](const detail::RollingGuess& from, const std::array<bool, 3>& rolls) {
          return detail::solve_rolling_step(scene, previous.object_pose, touch_at(previous),
                                            previous.contacts, spread, motion, from,
                                            -options.squeeze_m, rolls);
        };
        detail::RollingSolution solution = solve(guess, {true, true, true});
        // A contact that moved to the finger's other link starts there afresh (a primitive
        // change): solve again without holding its old point to rolling.
        std::array<bool, 3> rolls{true, true, true};
        const kin::JointAngles q_solved = detail::angles(solution.solved.counts, spread);
        for (int f = 1; f <= core::kFingerCount; ++f) {
          const auto k = static_cast<std::size_t>(f - 1);
          rolls[k] = scene.finger_contact(f, q_solved, solution.object_pose).link ==
                     previous.contacts[k].link;
        }
        if (rolls != std::array<bool, 3>{true, true, true})
          solution = solve(solution.solved, rolls);
        require_in_joint_range(solution.solved.counts, i);
        w.object_pose = solution.object_pose;
        // The counts: each finger's first count at -squeeze on the solved pose, so the normal
        // constraint holds to one count whatever the solver's residual.
        core::MotorCounts search = w.counts;
        for (std::size_t k = 0; k < core::kFingerCount; ++k) {
          search[k] = static_cast<std::int32_t>(std::lround(solution.solved.counts[k]));
        }
        for (int f = 1; f <= core::kFingerCount; ++f) {
          w.touch_counts[static_cast<std::size_t>(f - 1)] =
              solve_touch(scene, f, search, w.object_pose, options, i);
        }
        increments.free = solution.solved.free;
        for (std::size_t k = 0; k < core::kFingerCount; ++k) {
          increments.counts[k] = solution.solved.counts[k] - previous.touch_counts[k];
        }
      }
      contacts_at(w);
      const kin::JointAngles q_a = kin::joint_angles(touch_at(previous));
      const kin::JointAngles q_b = kin::joint_angles(touch_at(w));
      int worst_finger = 0;
      double worst_slide = 0.0;
      for (int f = 1; f <= core::kFingerCount; ++f) {
        const auto k = static_cast<std::size_t>(f - 1);
        require_on_link(options.hand, previous.contacts[k], w.contacts[k], i, f);
        // A change of the touching link is a primitive change: the old point says nothing.
        if (w.contacts[k].link != previous.contacts[k].link) continue;
        w.contacts[k].slide_m = detail::contact_slide(options.hand, f, previous.contacts[k], q_a,
                                                      previous.object_pose, q_b, w.object_pose)
                                    .norm();
        if (w.contacts[k].slide_m > worst_slide) {
          worst_slide = w.contacts[k].slide_m;
          worst_finger = f;
        }
      }
      if (worst_slide > options.max_slide_per_step_m) {
        throw PlanError(i, worst_finger,
                        at_finger(i, worst_finger) + ": no rolling solution (residual " +
                            mm(worst_slide) + " of sliding in the step, more than the " +
                            mm(options.max_slide_per_step_m) + " allowed)");
      }
      plan.max_slide_m = std::max(plan.max_slide_m, worst_slide);
    } catch (const PlanError& e) {
      if (options.on_unreachable == UnreachablePolicy::Throw) throw;
      plan.truncated = true;
      plan.truncation = e.what();
      break;
    }
    for (std::size_t k = 0; k < core::kFingerCount; ++k) {
      accumulated_error[k] +=
          errors.bias_counts + errors.finger_bias_counts[k] + errors.noise_counts * gauss.next();
      const double counts = static_cast<double>(grasp.counts[k]) + w.touch_counts[k] - touch0[k] +
                            std::round(accumulated_error[k]);
      // A command beyond the joint range is clipped, as the puck would.
      w.counts[k] =
          static_cast<std::int32_t>(std::clamp(counts, 0.0, static_cast<double>(max_counts)));
    }
    plan.waypoints.push_back(w);
    previous = w;
  }
  plan.fcl_queries = scene.queries();
  plan.fcl_wall_s = scene.query_wall_s();
  return plan;
}

}  // namespace fingerbench::sim
