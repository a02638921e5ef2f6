// paper-magnitudes: paper-cylinder's pressures after closing against the paper's. The paper
// (section 5.1, ../shared/paper/finger-readjustment-algorithm.txt line 105): "After this closing
// process of the fingers (Figure 5b), they apply different pressure values to the object: 12KPa
// in the case of finger 1, 6KPa in the case of finger 2 and 39KPa in the case of finger 3 (as
// shown at t=10s in Figure 6b)"; the fingers close from t = 0 to 10 s and the lift follows from
// t = 10 to 18 s. So the instant is the end of closing, before the lift: the last 30 Hz frame of
// the trial's "close" phase (its settle included), each finger's maximum pad pressure, as the
// paper's Figure 6b plots it. The first frame of the task (after the lift and the retargeting)
// is reported beside it, not judged: the paper gives no numbers there. Goal: each finger within
// +-30 % of the paper's value (relative).
#include <cmath>
#include <limits>
#include <stdexcept>

#include "checks.hpp"
#include "paper_runs.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

constexpr std::array<double, 3> kPaperKpa{12.0, 6.0, 39.0};  // paper line 105
constexpr double kTolerance = 0.30;

const TrialFrame* last_frame_of(const TrialRecord& t, const std::string& phase) {
  const TrialFrame* last = nullptr;
  for (const TrialFrame& f : t.frames)
    if (f.phase == phase) last = &f;
  return last;
}

const TrialFrame* first_frame_of(const TrialRecord& t, const std::string& phase) {
  for (const TrialFrame& f : t.frames)
    if (f.phase == phase) return &f;
  return nullptr;
}

nlohmann::json pressures(const TrialFrame* f) {
  if (f == nullptr) return nullptr;
  return {{"time_s", f->time_s}, {"kpa", f->pressure_kpa}};
}

}  // namespace

CheckResult check_paper_magnitudes(const CheckContext& ctx) {
  // One run in every scope: the scenario is deterministic (no sensor noise) and the paper's
  // numbers are one run's.
  const std::string scenario = "paper-cylinder";
  const TrialRecord trial = run_trial_here(make_request(scenario, {}, ctx, 0, true));
  const TrialFrame* end_of_close = last_frame_of(trial, "close");
  const TrialFrame* task_start = first_frame_of(trial, "task");
  if (end_of_close == nullptr) throw std::runtime_error(scenario + ": no close-phase frame");

  CheckResult r;
  r.goal = 1.0;
  r.tolerance = kTolerance;
  r.goal_text = "each finger 0.70-1.30 x the paper's 12 / 6 / 39 kPa (F1/F2/F3) after closing";
  r.figure.kind = "bars";
  r.figure.title = "paper-cylinder after closing: simulated / paper pressure";
  r.figure.xlabel = "finger";
  r.figure.ylabel = "max pad pressure / paper's (12 / 6 / 39 kPa)";
  r.figure.categories = {"F1", "F2", "F3"};
  r.figure.goal_band = {{1.0 - kTolerance, 1.0 + kTolerance}};
  FigureSeries bars{"end of closing (t = " + fmt(end_of_close->time_s, 2) + " s)", {}, {}, {}, {}};
  nlohmann::json fingers = nlohmann::json::array();
  double worst_error = -1.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string name = "F" + std::to_string(i + 1);
    const double kpa = end_of_close->pressure_kpa[i];
    const double ratio = kpa / kPaperKpa[i];
    const bool ok = std::abs(ratio - 1.0) <= kTolerance + 1e-12;
    if (!ok)
      r.failures.push_back(name + ": " + fmt(kpa, 1) + " kPa at the end of closing, " +
                           fmt(ratio, 2) + " x the paper's " + fmt(kPaperKpa[i], 0) +
                           " kPa (allowed " + fmt(kPaperKpa[i] * (1.0 - kTolerance), 1) + "-" +
                           fmt(kPaperKpa[i] * (1.0 + kTolerance), 1) + ")");
    if (std::abs(ratio - 1.0) > worst_error || std::isnan(ratio)) {
      worst_error =
          std::isnan(ratio) ? std::numeric_limits<double>::infinity() : std::abs(ratio - 1.0);
      r.measured = ratio;
      r.measured_text = name + " " + fmt(kpa, 1) + " kPa = " + fmt(ratio, 2) + " x paper's " +
                        fmt(kPaperKpa[i], 0);
    }
    bars.x.push_back(static_cast<double>(i));
    bars.y.push_back(ratio);
    fingers.push_back({{"finger", i + 1},
                       {"measured_kpa", kpa},
                       {"paper_kpa", kPaperKpa[i]},
                       {"ratio", ratio},
                       {"passed", ok}});
  }
  r.figure.series.push_back(bars);
  const auto& p = end_of_close->pressure_kpa;
  r.details = {
      {"scenario", scenario},
      {"measured_at",
       "the last 30 Hz frame of the close phase (after its settle, before the lift): the paper's "
       "t = 10 s, line 105"},
      {"fingers", fingers},
      {"end_of_close", pressures(end_of_close)},
      {"first_task_frame_not_judged", pressures(task_start)},
      {"f3_over_f1_plus_f2", p[0] + p[1] > 0.0 ? nlohmann::json(p[2] / (p[0] + p[1])) : nullptr},
      {"paper_f3_over_f1_plus_f2", kPaperKpa[2] / (kPaperKpa[0] + kPaperKpa[1])},
      {"outcome", trial.outcome}};
  r.passed = r.failures.empty();
  return r;
}

}  // namespace fingerbench::validate
