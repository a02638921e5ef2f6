// One step of a plan: roll the contacts (planner_rolling), put every finger at its first count
// on the solved pose, re-find the contacts there, and refuse the step where a finger hits a joint
// limit, a contact rolls off its link or the least-sliding motion still slides too much.
#include "planner_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace fingerbench::sim::detail {
namespace {

namespace kin = core::kinematics;

constexpr auto kSpread = static_cast<std::size_t>(core::Motor::Spread);

// A contact this close to the fingertip end of the distal link (or to the knuckle end of the
// proximal one) is on the link's end edge: rolling on would carry it off the link.
constexpr double kLinkEndMarginM = 1e-4;

// Both links of a finger within this of the target at a waypoint touch the object: a wrap.
// Above the planner's count resolution (~2 um at the fingertip) and FCL's distance noise.
constexpr double kWrapToleranceM = 2e-5;

bool at_link_end(const kin::HandGeometry& hand, const FingerContact& c) {
  return (c.link == kin::Link::Distal && c.along_link_m >= hand.a3_m - kLinkEndMarginM) ||
         (c.link == kin::Link::Proximal && c.along_link_m <= kLinkEndMarginM);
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

double require_rolling(const PlannerOptions& options, const PlanWaypoint& w, int i,
                       const std::array<bool, core::kFingerCount>& wraps) {
  int worst_finger = 0;
  double worst_slide = 0.0;
  for (int f = 1; f <= core::kFingerCount; ++f) {
    if (wraps[static_cast<std::size_t>(f - 1)]) continue;
    const double slide = w.contacts[static_cast<std::size_t>(f - 1)].slide_m;
    if (slide > worst_slide) {
      worst_slide = slide;
      worst_finger = f;
    }
  }
  if (worst_slide > options.max_slide_per_step_m) {
    throw PlanError(i, worst_finger,
                    at_finger(i, worst_finger) + ": no rolling solution (residual " +
                        mm(worst_slide) + " of sliding in the step, more than the " +
                        mm(options.max_slide_per_step_m) + " allowed)");
  }
  return worst_slide;
}

}  // namespace

std::array<bool, core::kFingerCount> wrapping(const ContactScene& scene, const PlanWaypoint& w,
                                              double target_m) {
  const kin::JointAngles q = kin::joint_angles(touch_counts_of(w));
  std::array<bool, core::kFingerCount> out{};
  for (int f = 1; f <= core::kFingerCount; ++f) {
    const double proximal = scene.link_distance(f, kin::Link::Proximal, q, w.object_pose);
    const double distal = scene.link_distance(f, kin::Link::Distal, q, w.object_pose);
    out[static_cast<std::size_t>(f - 1)] = std::abs(proximal - target_m) < kWrapToleranceM &&
                                           std::abs(distal - target_m) < kWrapToleranceM;
  }
  return out;
}

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f mm", m * 1000.0);
  return buf;
}

core::MotorCounts touch_counts_of(const PlanWaypoint& w) {
  core::MotorCounts at = w.counts;
  for (std::size_t k = 0; k < core::kFingerCount; ++k) at[k] = w.touch_counts[k];
  return at;
}

void find_contacts(const ContactScene& scene, PlanWaypoint& w) {
  const kin::JointAngles q = kin::joint_angles(touch_counts_of(w));
  for (int f = 1; f <= core::kFingerCount; ++f) {
    w.contacts[static_cast<std::size_t>(f - 1)] = scene.finger_contact(f, q, w.object_pose);
  }
}

PlanWaypoint roll_step(const ContactScene& scene, const PlanWaypoint& previous,
                       const std::array<bool, core::kFingerCount>& wrapped_before,
                       std::int32_t spread, const StepMotion& motion, RollingGuess& increments,
                       const PlannerOptions& options, int i) {
  PlanWaypoint w;
  w.counts[kSpread] = spread;
  if (motion.translation.norm() == 0.0 && motion.rotation.norm() == 0.0 &&
      spread == previous.counts[kSpread]) {
    // Nothing moves: the contacts stay where they are.
    w.object_pose = previous.object_pose;
    w.touch_counts = previous.touch_counts;
  } else {
    RollingGuess guess = increments;
    for (std::size_t k = 0; k < core::kFingerCount; ++k) {
      guess.counts[k] = previous.touch_counts[k] + increments.counts[k];
    }
    auto solve = [&](const RollingGuess& from, const std::array<FingerContact, 3>& contacts,
                     const std::array<bool, 3>& wraps) {
      return solve_rolling_step(scene, previous.object_pose, touch_counts_of(previous), contacts,
                                spread, motion, from, -options.squeeze_m, wraps);
    };
    RollingSolution solution = solve(guess, previous.contacts, {});
    // A contact that moved to the finger's other link (a primitive change) is solved again from
    // the first solution, rolling on the new link (below). A finger that closes as it touches
    // with both links (or reaches its other link in the step) wraps the object: squeezing at
    // its torque limit, it presses the object into the crook between its links
    // rather than letting one of them leave (grasp-physics.md 1.4: with only one contact per
    // finger the normals of a squeezed grasp do not balance, and the physical object moves to
    // where they do).
    std::array<bool, 3> keeps_link{true, true, true};
    std::array<bool, 3> wraps{};
    const kin::JointAngles q_solved = angles(solution.solved.counts, spread);
    for (int f = 1; f <= core::kFingerCount; ++f) {
      const auto k = static_cast<std::size_t>(f - 1);
      keeps_link[k] =
          scene.finger_contact(f, q_solved, solution.object_pose).link == previous.contacts[k].link;
      const bool closes = solution.solved.counts[k] > previous.touch_counts[k];
      wraps[k] = closes && (wrapped_before[k] || !keeps_link[k]);
    }
    if (keeps_link != std::array<bool, 3>{true, true, true} || wraps != std::array<bool, 3>{}) {
      // Such a finger rolls on its new link from the step's start: the link's nearest point then
      // (a fraction of a millimetre off) is the one that touches through the step, and the point
      // it leaves separates, constraining nothing. Keeping the old point in the slide residual
      // tilted the tin about the palm normal at the change (0.36 deg, F1 and F2 750 counts
      // apart) with a sign set by micrometres of the grasp's pose; dropping the contact's
      // residual altogether left the tin free to spin about its axis.
      std::array<FingerContact, 3> rolling = previous.contacts;
      const kin::JointAngles q_a = kin::joint_angles(touch_counts_of(previous));
      for (int f = 1; f <= core::kFingerCount; ++f) {
        const auto k = static_cast<std::size_t>(f - 1);
        if (keeps_link[k] || wraps[k]) continue;
        const kin::Link other = previous.contacts[k].link == kin::Link::Proximal
                                    ? kin::Link::Distal
                                    : kin::Link::Proximal;
        rolling[k] = scene.link_contact(f, other, q_a, previous.object_pose);
      }
      solution = solve(solution.solved, rolling, wraps);
    }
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
  find_contacts(scene, w);
  return w;
}

double check_step(const PlannerOptions& options, const PlanWaypoint& previous, PlanWaypoint& w,
                  int i, const std::array<bool, core::kFingerCount>& wraps) {
  const kin::JointAngles q_a = kin::joint_angles(touch_counts_of(previous));
  const kin::JointAngles q_b = kin::joint_angles(touch_counts_of(w));
  for (int f = 1; f <= core::kFingerCount; ++f) {
    const auto k = static_cast<std::size_t>(f - 1);
    require_on_link(options.hand, previous.contacts[k], w.contacts[k], i, f);
    // A change of the touching link is a primitive change: the old point says nothing.
    if (w.contacts[k].link != previous.contacts[k].link) continue;
    w.contacts[k].slide_m = contact_slide(options.hand, f, previous.contacts[k], q_a,
                                          previous.object_pose, q_b, w.object_pose)
                                .norm();
  }
  return require_rolling(options, w, i, wraps);
}

}  // namespace fingerbench::sim::detail
