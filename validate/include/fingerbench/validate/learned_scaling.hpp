#pragma once
// learned-scaling, its measurement-free part: the verdict from the safety thresholds that
// `fingerbench learn` (sim::learn_thresholds) gave for each object at several masses and
// frictions (tests/validate/learning_determinism_test.cpp feeds it synthetic thresholds).
#include <array>
#include <span>
#include <string>

#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate::learned_scaling {

// The learned safety threshold of a finger, over the object's base configuration's, must be
// (m / mu) / (m0 / mu0) within this fraction.
inline constexpr double kTolerance = 0.2;

// One learning run: an object at one mass and friction.
struct LearnedCase {
  std::string object;
  std::string label;  // "base", "2m", "mu/2", "2m mu/2"
  // The load as the check set it (catalogue x the check's own factors; never what a test feeds
  // the simulator on top): the goal is computed from these.
  double mass_kg = kNaN;
  double friction = kNaN;
  bool base = false;  // the object's reference configuration (one per object)
  std::array<double, 3> initial_safety_kpa{kNaN, kNaN, kNaN};  // stage 1: holding pressure
  std::array<double, 3> learned_safety_kpa{kNaN, kNaN, kNaN};  // after stages 2 and 3
  bool converged = false;  // a raised set passed (else `learned` holds the highest tried)
  std::string error;       // non-empty: the learning threw this (e.g. never lifted)
  double holding_torque_nm = kNaN;
  double grasp_torque_nm = kNaN;  // the scenario's grasp torque the learning ran with
  int trials = 0;
  double wall_s = 0.0;
};

// Per object, every non-base case against the object's base case, per finger:
// ratio = safety / safety_base, expected = (m / mu) / (m_base / mu_base), error =
// |ratio / expected - 1|. measured = the worst error of the LEARNED thresholds (goal 0, tolerance
// kTolerance); the stage-1 errors are reported in the details and the figure but not judged. A
// case also fails when its learning threw or did not converge, or its object has no usable base.
CheckResult evaluate(std::span<const LearnedCase> cases);

}  // namespace fingerbench::validate::learned_scaling
