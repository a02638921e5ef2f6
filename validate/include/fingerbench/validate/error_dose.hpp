#pragma once
// error-dose, its measurement-free parts: where a trial's pressures collapse, and the verdict
// from the trials' outcomes (tests/validate/rate_dose_test.cpp feeds these synthetic trials).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fingerbench/sim/trial.hpp"
#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate::error_dose {

// A trial fails when it drops the object or the object slips more than this in the hand.
inline constexpr double kSlipLimitMm = 2.0;
// A finger touches at the task start when its pressure is at least the default scenario's
// contact floor (scenarios/default.yaml, thresholds.contact_floor_kpa).
inline constexpr double kTouchKpa = 1.0;
// The pressure has collapsed once a touching finger's falls below this fraction of its
// task-start value.
inline constexpr double kCollapseFraction = 0.5;
// Pressures that decay "over several steps rather than at the first waypoint": no failing
// open-loop trial collapses within the first this many planned waypoints.
inline constexpr double kEarliestCollapseWaypoint = 3.0;

// The planned waypoint (fractional: elapsed task time / path duration x planned steps) at which
// the pressure of any finger that touched at the task start first falls below kCollapseFraction
// of its task-start value, from the trial's 30 Hz series. The task start is the first "task"
// sample; only "task" samples count. NaN when it never collapses during the task; 0 when no
// finger touched at the start or there was no task (the object was not lifted).
double collapse_waypoint(std::span<const sim::SeriesSample> series, double path_duration_s,
                         int planned_steps);

struct DoseTrial {
  int level = 0;
  std::string object;
  std::string policy;  // "open-loop" or "paper"
  std::uint64_t seed = 0;
  std::string outcome;  // sim::to_string(TrialOutcome)
  double slip_mm = 0.0;
  bool dropped = false;
  int planned_steps = 0;
  double collapse_waypoint = kNaN;  // open-loop trials only (NaN otherwise or never)
  bool failed() const { return dropped || slip_mm > kSlipLimitMm; }
};

// The verdict: (a) open loop's drop-or-slip rate never falls from one level to the next and is
// higher at the top level than at level 0; (b) no failing open-loop trial collapses within the
// first kEarliestCollapseWaypoint planned waypoints; (c) at every level above 0 paper's rate is
// at most open loop's, and below it wherever open loop fails at all. measured = the number of
// criteria that fail, goal 0. `levels` lists the levels in increasing order (each with trials of
// both policies); `level_labels` describe them for the figure and the details.
CheckResult evaluate(std::span<const DoseTrial> trials, std::span<const int> levels,
                     std::span<const std::string> level_labels);

}  // namespace fingerbench::validate::error_dose
