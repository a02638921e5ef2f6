// The object path split into steps, each step rolled and checked (planner_step), and the error
// model on top; PathPlanner plans them one at a time, plan_path all of them.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "fingerbench/sim/planner.hpp"
#include "planner_rolling.hpp"
#include "planner_step.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

constexpr int kMaxSteps = 1'000'000;
// A step where a contact changes link, or a finger starts wrapping, is rolled in substeps no
// longer than these: both happen within a fraction of a millimetre of object motion (the tin's
// F3 at 0.2 mm), and the rolling solve decides them only at the end of a solve. A step where
// neither happens is rolled whole (ten times cheaper; the rolling of curved contacts differs
// from the substeps' only to second order).
constexpr double kSubstepM = 1e-4;
constexpr double kSubstepRad = 1.745e-3;  // 0.1 deg

int substeps_of(const ObjectPath& path, int steps) {
  const double length = path.translation_m.norm() / steps;
  const double angle =
      std::max(std::abs(path.rotation_rad), std::abs(path.spread_delta_rad)) / steps;
  return static_cast<int>(
      std::max({1.0, std::ceil(length / kSubstepM), std::ceil(angle / kSubstepRad)}));
}
constexpr auto kSpread = static_cast<std::size_t>(core::Motor::Spread);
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

// plan_path's loop state between steps: the previous waypoint, the solver's warm start, which
// fingers wrap the object and the error model's random walk.
struct PathPlanner::State {
  State(const objects::ObjectSpec& object, const Grasp& grasp_in, const ObjectPath& path_in,
        const PlannerOptions& options_in, const PlannerErrorModel& errors_in)
      : grasp(grasp_in),
        path(path_in),
        options(options_in),
        errors(errors_in),
        steps(checked_step_count(path_in, options_in, errors_in)),
        substeps(substeps_of(path_in, steps)),
        whole_motion(detail::step_motion(path_in, steps)),
        motion(detail::step_motion(path_in, steps * substeps)),
        scene(object, options_in.hand, 1.0 + errors_in.size_error),
        gauss(errors_in.seed) {
    // Step 0: where the believed object is touched from the grasp. A failure here always throws:
    // the grasp does not touch the object, so there is nothing to plan from.
    previous.counts = grasp.counts;
    previous.object_pose = grasp.object_pose;
    for (int f = 1; f <= core::kFingerCount; ++f) {
      previous.touch_counts[static_cast<std::size_t>(f - 1)] =
          solve_touch(scene, f, grasp.counts, grasp.object_pose, options, 0);
    }
    touch0 = previous.touch_counts;
    detail::find_contacts(scene, previous);

    plan.planned_steps = steps;
    plan.waypoints.reserve(static_cast<std::size_t>(steps) + 1);
    plan.waypoints.push_back(previous);

    // Warm start: each step's free components and count increments start from the previous
    // step's.
    increments.free = Eigen::VectorXd::Zero(motion.free_count());

    // The substeps are checked for joint limits and contacts leaving their links; the sliding
    // allowed per step is checked over the whole step.
    substep_options = options;
    substep_options.max_slide_per_step_m = std::numeric_limits<double>::infinity();

    wrapped_before = detail::wrapping(scene, previous, -options.squeeze_m);
    wrapped_after = wrapped_before;
    record_queries();
  }

  // The path's step count, after the checks plan_path makes before it (in its order).
  static int checked_step_count(const ObjectPath& path, const PlannerOptions& options,
                                const PlannerErrorModel& errors) {
    validate(errors);
    require_finite(options.squeeze_m, "squeeze_m");
    if (!(options.max_slide_per_step_m > 0.0) || !std::isfinite(options.max_slide_per_step_m)) {
      throw std::invalid_argument("planner: max_slide_per_step_m must be > 0 and finite");
    }
    return path.step_count();
  }

  bool finished() const { return plan.truncated || plan.planned_through == steps; }

  // Step i = planned_through + 1: appends its waypoint, or records the truncation.
  void plan_next_step() {
    const int i = plan.planned_through + 1;
    plan.planned_through = i;
    PlanWaypoint w;
    try {
      w = roll(i);
    } catch (const PlanError& e) {
      record_queries();
      if (options.on_unreachable == UnreachablePolicy::Throw) throw;
      plan.truncated = true;
      plan.truncation = e.what();
      return;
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
    wrapped_before = wrapped_after;
    record_queries();
  }

  // Step i rolled from `previous` (whole when nothing changes over it, else in substeps) and
  // checked; throws PlanError where it is infeasible.
  PlanWaypoint roll(int i) {
    PlanWaypoint w;
    std::array<bool, core::kFingerCount> wrapped = wrapped_before;
    bool whole = false;
    if (substeps > 1) {
      // The warm start scales with the step: the substeps' increments, times their number.
      detail::RollingGuess whole_guess = increments;
      for (double& c : whole_guess.counts) c *= substeps;
      whole_guess.free *= substeps;
      try {
        const std::int32_t spread =
            spread_at(grasp.counts[kSpread], path, static_cast<double>(i) / steps, i);
        w = detail::roll_step(scene, previous, wrapped_before, spread, whole_motion, whole_guess,
                              options, i);
        detail::check_step(substep_options, previous, w, i, {});
        wrapped_after = detail::wrapping(scene, w, -options.squeeze_m);
        whole = wrapped_after == wrapped_before;
        for (std::size_t k = 0; whole && k < core::kFingerCount; ++k)
          whole = w.contacts[k].link == previous.contacts[k].link;
      } catch (const PlanError&) {
        whole = false;  // decided in substeps, which also name where it fails
      }
      if (whole) {
        increments = whole_guess;
        for (double& c : increments.counts) c /= substeps;
        increments.free /= substeps;
      }
    }
    if (!whole) {
      w = previous;
      wrapped_after = wrapped_before;
      for (int j = 1; j <= substeps; ++j) {
        const double sub_fraction = (i - 1 + static_cast<double>(j) / substeps) / steps;
        const std::int32_t spread = spread_at(grasp.counts[kSpread], path, sub_fraction, i);
        const PlanWaypoint before = w;
        w = detail::roll_step(scene, before, wrapped_after, spread, motion, increments, options, i);
        detail::check_step(substep_options, before, w, i, {});
        wrapped_after = detail::wrapping(scene, w, -options.squeeze_m);
        for (std::size_t k = 0; k < core::kFingerCount; ++k)
          wrapped[k] = wrapped[k] || wrapped_after[k];
      }
    }
    // The sliding over the whole step, as the perfect-planner check measures it.
    plan.max_slide_m =
        std::max(plan.max_slide_m, detail::check_step(options, previous, w, i, wrapped));
    return w;
  }

  void record_queries() {
    plan.fcl_queries = scene.queries();
    plan.fcl_wall_s = scene.query_wall_s();
  }

  const Grasp grasp;
  const ObjectPath path;
  const PlannerOptions options;
  const PlannerErrorModel errors;
  const int steps;
  const int substeps;
  const detail::StepMotion whole_motion;
  const detail::StepMotion motion;
  const ContactScene scene;
  const std::int32_t max_counts = kin::proximal_counts(kin::kProximalMaxRad);
  PlannerOptions substep_options;
  PlanWaypoint previous;
  std::array<std::int32_t, core::kFingerCount> touch0{};
  Plan plan;
  detail::RollingGuess increments;
  // Which fingers wrap the object at `previous` and at the step's end (each waypoint's once).
  std::array<bool, core::kFingerCount> wrapped_before{};
  std::array<bool, core::kFingerCount> wrapped_after{};
  GaussianSource gauss;
  std::array<double, core::kFingerCount> accumulated_error{};
  double steps_wall_s = 0.0;
};

PathPlanner::PathPlanner(const objects::ObjectSpec& object, const Grasp& grasp,
                         const ObjectPath& path, const PlannerOptions& options,
                         const PlannerErrorModel& errors)
    : state_(std::make_unique<State>(object, grasp, path, options, errors)) {}
PathPlanner::~PathPlanner() = default;
PathPlanner::PathPlanner(PathPlanner&&) noexcept = default;
PathPlanner& PathPlanner::operator=(PathPlanner&&) noexcept = default;

bool PathPlanner::reach(std::size_t step) {
  State& s = *state_;
  if (s.plan.waypoints.size() <= step && !s.finished()) {
    const auto start = std::chrono::steady_clock::now();
    while (s.plan.waypoints.size() <= step && !s.finished()) s.plan_next_step();
    s.steps_wall_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return step < s.plan.waypoints.size();
}

bool PathPlanner::finished() const { return state_->finished(); }
const Plan& PathPlanner::plan() const { return state_->plan; }
Plan PathPlanner::release() && { return std::move(state_->plan); }
double PathPlanner::steps_wall_s() const { return state_->steps_wall_s; }

Plan plan_path(const objects::ObjectSpec& object, const Grasp& grasp, const ObjectPath& path,
               const PlannerOptions& options, const PlannerErrorModel& errors) {
  PathPlanner planner(object, grasp, path, options, errors);
  planner.reach(static_cast<std::size_t>(planner.plan().planned_steps));
  return std::move(planner).release();
}

}  // namespace fingerbench::sim
