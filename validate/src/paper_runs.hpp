#pragma once
// What the paper checks (paper-outcomes, paper-magnitudes) share: a trial read back as its trial
// folder holds it (summary.json + series.csv), whether it ran in this process or in a child
// process under glibc's SSE2 libm variant, so both are judged from the same data; and the seeded
// perturbations of a paper scenario (object placement +-1 mm, friction +-5 %).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerbench/sim/trial.hpp"
#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate {

// One 30 Hz row of series.csv.
struct TrialFrame {
  double time_s = 0.0;
  std::string phase;                                     // "close", "lift", "task", "hold"
  std::array<double, 3> pressure_kpa{};                  // each finger's maximum pad pressure
  std::array<double, 3> inner_mass_m{kNaN, kNaN, kNaN};  // the lead ball in the object frame
  std::array<int, 3> readjustments{};  // readjust events of each finger in this row
  int stop_finger = 0;                 // the finger of a stop event in this row, 1..3
  bool stop = false;                   // a stop event falls in this row
};

struct TrialRecord {
  std::string outcome;  // summary.json "outcome": "completed", "weak_contact_stop", ...
  int stop_finger = 0;  // 0 = none
  std::array<int, 3> readjustments{};
  double task_start_s = kNaN;
  double task_end_s = kNaN;
  std::vector<TrialFrame> frames;
};

// Reads a trial from its summary.json document and series.csv text (bench::write_trial_folder).
TrialRecord read_trial(const nlohmann::json& summary, std::string_view series_csv);

// Runs the request here (with its series) and reads it back through the trial folder's format.
TrialRecord run_trial_here(sim::TrialRequest request);

// The environment that makes glibc pick its SSE2 libm variant instead of the FMA/AVX2 one.
inline constexpr const char* kSse2LibmTunables = "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX";

// Runs the request as `exe run --scenario ... --set ... --seed N --out dir --no-figure` in a
// child process with GLIBC_TUNABLES=kSse2LibmTunables, and reads dir/summary.json and
// dir/series.csv. Throws std::runtime_error when the child cannot be started or fails.
TrialRecord run_trial_with_sse2_libm(const std::filesystem::path& exe,
                                     const sim::TrialRequest& request,
                                     const std::filesystem::path& dir);

// Perturbation `index` of a scenario: the object placed up to +-1 mm (uniform, each palm axis)
// from the scenario's pose in the palm (its grasp.object_in_palm_m, else the planner's default),
// its friction scaled by a factor in [0.95, 1.05]. Seeded by (scenario, index) only.
struct Perturbation {
  int index = 0;
  std::array<double, 3> object_in_palm_m{};
  std::array<double, 3> offset_mm{};
  double friction = 0.0;
  double friction_factor = 1.0;
  Overrides overrides;  // grasp.object_in_palm_m and object.friction
  nlohmann::json to_json() const;
};
Perturbation perturb_scenario(const std::string& scenario, int index);

}  // namespace fingerbench::validate
