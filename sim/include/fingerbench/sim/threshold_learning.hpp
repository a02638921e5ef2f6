#pragma once
// The paper's threshold learning (section 4, last paragraphs) in simulation:
//  1. safety starts at the minimum per-finger pressure that holds the object at the initial grasp,
//     readjustment a percentage above it;
//  2. a set of manipulation trials (translations, rotations, seeds) is repeated while safety (and
//     readjustment with it) is raised, until no trial of the set slips or breaks a contact;
//  3. the same set is repeated while the readjustment threshold is lowered progressively, until a
//     trial slips or breaks a contact; the last good value is kept.
//
// How step 1 is measured (the paper says "the minimum contact force which keeps the object in
// equilibrium"; we measure it rather than derive it from Coulomb's law, because the pads' pressure
// is not a simple function of the normal force): the grasp torque of the scenario is bisected
// between `min_grasp_torque_nm` and the scenario's own grasp torque for the lowest torque at which
// the object is still lifted (it rises with the wrist to within `lift_slip_tolerance_mm` and is not
// dropped while held). Each finger's maximum pressure at the end of the lift at that torque is its
// initial safety threshold. A probe that loses the object so badly that the planner cannot touch
// it any more (PlanError at step 0) counts as not held. Probes skip the task phase.
//
// Everything is deterministic: the same options give the same trials and the same thresholds.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fingerbench/core/thresholds.hpp"
#include "fingerbench/core/types.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::sim {

using Overrides = std::vector<std::pair<std::string, std::string>>;

// One manipulation of the learning set: the scenario overrides that describe its path.
struct Manipulation {
  std::string name;
  Overrides overrides;
};

// Short in-hand motions (a few planner steps each) in both directions: translations along the
// palm's y and rotations about z, so that the set costs a few seconds of wall time.
std::vector<Manipulation> default_manipulations();

// "thresholds.F1.readjust_kpa" ... overrides that put `t` in force in a trial (run, sweep, --set).
Overrides threshold_overrides(const core::Thresholds& t);

struct LearningOptions {
  std::string scenario = "default";
  std::string object;   // empty = the scenario's object
  Overrides overrides;  // applied after the object, before anything learning sets
  std::string policy = "paper";
  std::vector<Manipulation> manipulations = default_manipulations();
  std::vector<std::uint64_t> seeds{0, 1};
  // Trials per set: trial i runs manipulation i % M with seed seeds[(i / M) % S]. 0 = M * S.
  int trials_per_set = 0;
  double task_timeout_s = 20.0;  // bounds a trial that readjusts forever; 0 = the scenario's

  // A trial fails the set when it drops the object, slips more than this, or breaks a contact.
  double slip_tolerance_mm = 2.0;
  bool contact_break_fails = true;
  // The paper judges only slip and contact breaks, so a stop passes by default. Thresholds so
  // high that the readjustments cannot reach them make every trial stop early and "pass" (the
  // sets report completed and stopped trials); set this to require the manipulation to go on.
  bool stop_fails = false;

  double readjust_margin = 0.5;       // initial readjust = safety * (1 + margin)
  double safety_raise_factor = 1.25;  // safety (and readjust) *= factor after a failed set
  int max_raise_rounds = 6;
  // Each lowering step removes this fraction of the band (initial readjust - safety).
  double readjust_lower_fraction = 0.25;

  // Measuring the initial safety threshold (see the header comment).
  double min_grasp_torque_nm = 0.02;
  int torque_bisection_steps = 5;
  double lift_slip_tolerance_mm = 2.0;
  double threshold_resolution_kpa = 0.01;  // learned values are rounded to this

  // Called after every trial (progress on the CLI); may be empty.
  std::function<void(const std::string& stage, const TrialResult&)> on_trial;
};

// What one set of manipulation trials gave, with the thresholds it ran with.
struct SetRecord {
  std::string stage;  // "raise" or "lower"
  core::Thresholds thresholds;
  int trials = 0;    // run (a set ends at its first failing trial)
  int failures = 0;  // 0 or 1
  int completed = 0;
  int stops = 0;     // weak_contact_stop or pressure_change_stop
  int timeouts = 0;  // timeouts and hand faults: the task did not end by the policy
  double max_slip_mm = 0.0;
  std::string first_failure;  // "manipulation seed N: dropped", empty when none
};

struct LearningResult {
  std::string object;
  core::Thresholds initial;  // step 1: measured safety, readjust = safety * (1 + margin)
  core::Thresholds learned;
  double holding_torque_nm = 0.0;  // lowest grasp torque that still lifted the object
  core::FingerValues holding_pressure_kpa{};
  bool safety_converged = false;  // a raised set passed within max_raise_rounds
  std::vector<SetRecord> sets;
  int probe_trials = 0;  // step 1
  int set_trials = 0;    // steps 2 and 3
  int total_trials() const { return probe_trials + set_trials; }
};

// Judges one trial as the learning does: empty when it passes, else why it fails.
std::string learning_failure(const TrialResult& r, const LearningOptions& options);

// Runs the procedure. Throws (with the key) on an invalid scenario or options, and when the
// object is not lifted even at the scenario's own grasp torque.
LearningResult learn_thresholds(const LearningOptions& options);

}  // namespace fingerbench::sim
