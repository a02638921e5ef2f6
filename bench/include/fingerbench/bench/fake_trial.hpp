#pragma once
// A stand-in for sim::run_trial with no physics: outcome and metrics are a deterministic function
// of the request (its overrides and seed), with plausible dependencies (success rises with
// object.friction, falls with object.mass and sensor noise; "open-loop" slips more). For tests,
// benchmarks of the sweep machinery, and `fingerbench sweep --fake-trials` (pipeline dry runs).
#include <cstdint>

#include "fingerbench/sim/stop_quality.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

struct FakeTrialOptions {
  // Iterations of a dependent integer hash loop per trial, to cost a fixed amount of CPU
  // (about 1 ns each on a 2020s x86 core); 0 = as fast as possible.
  std::uint64_t burn_iterations = 0;
  bool series = true;  // fill series and events when the request asks for them
};

sim::TrialResult fake_trial(const sim::TrialRequest& request, const FakeTrialOptions& options = {});

// A stand-in for sim::evaluate_stop on fake trials: the same rules (only stops of a policy with a
// stop-free variant are evaluated; justified = dropped or slip above the tolerance, or a new
// contact break when that counts), with a counterfactual outcome and slip drawn deterministically
// from the request.
sim::StopQuality fake_stop_quality(const sim::TrialRequest& request, const sim::TrialResult& result,
                                   const sim::StopQualityOptions& options = {});

}  // namespace fingerbench::bench
