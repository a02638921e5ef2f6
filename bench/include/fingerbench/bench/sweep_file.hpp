#pragma once
// Sweep files (YAML, read strictly through io/config.hpp; format in results/README.md):
//
//   name: friction-vs-policy        # required
//   scenario: paper-cylinder        # required: scenarios/NAME.yaml or a path
//   seed: 7                         # the sweep seed (random axes, derived trial seeds); 0
//   seeds: 5                        # N seeds derived from `seed`, or a list [1, 2, 3]; 1
//   record_series: false            # store the 30 Hz series and events of every trial
//   stop_quality: true              # evaluate every stop by its counterfactual (default), or
//                                   # false, or {slip_tolerance_mm: 2.0,
//                                   #            contact_break_justifies: false}
//   base: {object.mass: 0.3}        # --set overrides of every trial
//   axes:
//     - grid: {policy: [paper, pi], object.friction: [0.3, 0.6, 0.9]}
//     - zip: {object: [soda-can, tin], object.mass: [0.35, 0.5]}
//     - random:
//         samples: 8
//         params:
//           sensor.noise_std_kpa: {log_uniform: [0.1, 2.0]}
//           planner.bias_counts: {uniform_int: [-200, 200]}
//           object.friction: {uniform: [0.3, 1.0]}
//           policy: {choice: [paper, squeeze]}
//
// Loading validates everything before anything is written: the structure (unknown keys, types,
// empty axes), then every axis point through a RequestValidator (unknown policies, objects,
// override keys and values), each error naming the sweep file, line, column and key.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "fingerbench/bench/sweep_plan.hpp"
#include "fingerbench/bench/sweep_spec.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

// Checks a trial request without running it; throws (any std::exception) saying what is wrong.
using RequestValidator = std::function<void(const sim::TrialRequest&)>;

struct LoadedSweep {
  std::string source_name;  // the file path as given, or the name of a string
  std::string text;         // the file's full text
  SweepSpec spec;
  SweepPlan plan;
};

// Parses a sweep document; `extra_sets` ("KEY=VALUE", e.g. from the command line) are appended to
// the base overrides. Throws io::ConfigError "FILE:LINE:COL: key 'k': ..." on any problem.
SweepSpec parse_sweep(std::string_view text, const std::string& source_name,
                      std::span<const std::string> extra_sets = {});

// Runs `validate` on the scenario, each base assignment, the base, then every combination of axis
// points (seeds aside), made one at a time (no cap, nothing materialised; an oversized plan is
// refused first, by check_plan_size). A failure is located at the first assignment of the
// combination that fails on its own, else at the combination. Rethrows as io::ConfigError "WHERE:
// key 'K': ...".
void validate_sweep(const SweepSpec& spec, const RequestValidator& validate);

// parse_sweep + check_plan_size + expand + validate_sweep. A missing file throws io::ConfigError
// "FILE: cannot read".
LoadedSweep load_sweep(const std::filesystem::path& path, std::span<const std::string> extra_sets,
                       const RequestValidator& validate);
LoadedSweep load_sweep_string(std::string_view text, const std::string& source_name,
                              std::span<const std::string> extra_sets,
                              const RequestValidator& validate);

}  // namespace fingerbench::bench
