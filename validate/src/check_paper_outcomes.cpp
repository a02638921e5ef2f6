// paper-outcomes: the paper's three experiments (section 5) as it tells them, each in >= 80 % of
// seeded perturbed runs (object placement +-1 mm on each palm axis, friction +-5 %), under this
// process's libm (glibc's FMA/AVX2 variant where the CPU has it) and again in a child process
// under glibc's SSE2 variant (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX). The paper ran each
// experiment once on the real hand; an outcome that holds only for one exact placement, friction
// or rounding of exp/sin is not the experiment reproduced.
//
// The criteria, from the paper's text (../shared/paper/finger-readjustment-algorithm.txt, line
// numbers there); "the task" is the planner's path with the readjustment algorithm (phase "task"):
//  * paper-cylinder, section 5.1 (lines 114, 126): F1 and F2 are readjusted between t = 18 and
//    26 s of the 18-46 s path (its first 29 %); from t = 34 s (57 %) F3 is readjusted after every
//    planner step, its pressure decays below its safety threshold and the task stops.
//      early-f1-f2:   F1 and F2 each readjusted in the first half of the task (the half lies
//                     between the paper's two phases, 29 % and 57 %);
//      then-f3:       F3 readjusted, first after F1's and F2's first readjustments, and F3 is the
//                     last finger readjusted before the task ends;
//      f3-weak-stop:  outcome weak_contact_stop with stop finger 3.
//  * paper-sphere, section 5.2 (line 132): F3's readjustments "keep the pressure of finger 3 near
//    the readjustment threshold of 30 KPa and above the safety threshold" (20 kPa) and the task
//    completes.
//      completed:     outcome completed;
//      f3-readjusted: F3 readjusted at least once;
//      f3-near-30:    from F3's first readjustment to the end of the task, F3's median pressure
//                     within 25-35 kPa (nearer the readjustment threshold than the safety one:
//                     30 +- half the 10 kPa gap) and its minimum >= 20 kPa.
//    The paper also has F1/F2 readjusted first (t = 28-50 s); the issue does not ask for it, so it
//    is reported in the details ("f1_f2_readjusted_before_f3"), not judged.
//  * paper-box, section 5.3 (lines 153, 162): F1 and F2 are readjusted from t = 0 to 27 s while
//    the ball stays put; then the ball rolls to the other side, F1/F2's pressures rise and F3's
//    falls (t = 27-28 s, Figure 10b), and the sudden change stops the task.
//      early-f1-f2:       F1 and F2 each readjusted before the ball moves;
//      change-stop:       outcome pressure_change_stop;
//      stop-at-roll:      the ball has moved >= 1 mm in the box (from its place at the task's
//                         start: more than contact jitter, a small part of its 30 mm crossing)
//                         and the stop comes within 1 s of that (the paper's 27-28 s window);
//      f1-f2-up-f3-down:  from the frame before the ball moves (or, when it did not move, the
//                         frame before the stop) to the stop's frame, F1 and F2 rise and F3 falls,
//                         each by more than one sensor quantum (0.7 kPa).
#include <algorithm>
#include <cmath>
#include <optional>

#include <unistd.h>

#include "checks.hpp"
#include "paper_runs.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

constexpr double kPassFraction = 0.8;          // the ">= 8 of 10"
constexpr double kQuantumKpa = 0.7;            // the sensor's quantisation step (sensor_model.hpp)
constexpr double kSphereF3ReadjustKpa = 30.0;  // paper line 132
constexpr double kSphereF3SafetyKpa = 20.0;    // paper line 132
constexpr double kBallMovedM = 1e-3;
constexpr double kRollToStopS = 1.0;  // paper line 162: the change between t = 27 and 28 s

struct Criterion {
  std::string name;
  bool met = false;
  std::string why;  // what was measured, short
};

struct RunVerdict {
  std::vector<Criterion> criteria;
  nlohmann::json numbers = nlohmann::json::object();
  bool all_met() const {
    return std::all_of(criteria.begin(), criteria.end(), [](const Criterion& c) { return c.met; });
  }
};

std::string finger_list(const std::array<double, 3>& v, int digits = 1) {
  return fmt(v[0], digits) + "/" + fmt(v[1], digits) + "/" + fmt(v[2], digits);
}

// What the verdicts need from a run's task phase.
struct TaskView {
  std::vector<const TrialFrame*> frames;  // phase "task", in order
  std::array<std::optional<double>, 3> first_readjust_s;
  int last_readjusted_finger = 0;
  double last_readjust_s = kNaN;
  double start_s = kNaN, end_s = kNaN;
  const TrialFrame* stop = nullptr;  // the frame with the stop event
};

TaskView task_view(const TrialRecord& t) {
  TaskView v;
  v.start_s = t.task_start_s;
  v.end_s = t.task_end_s;
  for (const TrialFrame& f : t.frames) {
    if (f.phase != "task") continue;
    v.frames.push_back(&f);
    for (std::size_t i = 0; i < 3; ++i)
      if (f.readjustments[i] > 0) {
        if (!v.first_readjust_s[i]) v.first_readjust_s[i] = f.time_s;
        v.last_readjusted_finger = static_cast<int>(i) + 1;
        v.last_readjust_s = f.time_s;
      }
    if (f.stop && v.stop == nullptr) v.stop = &f;
  }
  return v;
}

std::string when(const std::optional<double>& t, double start_s) {
  return t ? "t+" + fmt(*t - start_s, 1) + " s" : "never";
}

std::string outcome_text(const TrialRecord& t) {
  return t.outcome + (t.stop_finger != 0 ? " F" + std::to_string(t.stop_finger) : "");
}

RunVerdict evaluate_cylinder(const TrialRecord& t) {
  const TaskView v = task_view(t);
  const double half_s = v.start_s + 0.5 * (v.end_s - v.start_s);
  RunVerdict r;
  const auto& first = v.first_readjust_s;
  const auto early = [&](std::size_t i) { return first[i] && *first[i] < half_s; };
  r.criteria.push_back({"early-f1-f2", early(0) && early(1),
                        "first F1/F2 readjustments " + when(first[0], v.start_s) + " / " +
                            when(first[1], v.start_s) + " of a " + fmt(v.end_s - v.start_s, 1) +
                            " s task"});
  const bool f3_after =
      first[2] && (!first[0] || *first[2] > *first[0]) && (!first[1] || *first[2] > *first[1]);
  r.criteria.push_back({"then-f3", f3_after && v.last_readjusted_finger == 3,
                        "F3 first readjusted " + when(first[2], v.start_s) +
                            ", last readjusted finger F" +
                            std::to_string(v.last_readjusted_finger)});
  r.criteria.push_back({"f3-weak-stop", t.outcome == "weak_contact_stop" && t.stop_finger == 3,
                        "outcome " + outcome_text(t)});
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

RunVerdict evaluate_sphere(const TrialRecord& t) {
  const TaskView v = task_view(t);
  RunVerdict r;
  r.criteria.push_back({"completed", t.outcome == "completed", "outcome " + outcome_text(t)});
  const auto& first = v.first_readjust_s;
  r.criteria.push_back({"f3-readjusted", first[2].has_value(),
                        std::to_string(t.readjustments[2]) + " F3 readjustments"});
  std::vector<double> f3;
  if (first[2])
    for (const TrialFrame* f : v.frames)
      if (f->time_s >= *first[2]) f3.push_back(f->pressure_kpa[2]);
  const double med = median(f3);
  const double low = f3.empty() ? kNaN : *std::min_element(f3.begin(), f3.end());
  const double half_gap = 0.5 * (kSphereF3ReadjustKpa - kSphereF3SafetyKpa);
  const bool near =
      !f3.empty() && std::abs(med - kSphereF3ReadjustKpa) <= half_gap && low >= kSphereF3SafetyKpa;
  r.criteria.push_back({"f3-near-30", near,
                        f3.empty() ? "no F3 readjustment"
                                   : "F3 after its first readjustment: median " + fmt(med, 1) +
                                         " kPa, min " + fmt(low, 1) + " kPa"});
  // Not judged (see the header): the paper's earlier F1/F2 readjustments.
  const bool f1_f2_first =
      first[0] && first[1] && (!first[2] || (*first[0] < *first[2] && *first[1] < *first[2]));
  r.numbers = {{"f3_median_kpa", std::isfinite(med) ? nlohmann::json(med) : nullptr},
               {"f3_min_kpa", std::isfinite(low) ? nlohmann::json(low) : nullptr},
               {"f1_f2_readjusted_before_f3", f1_f2_first}};
  return r;
}

RunVerdict evaluate_box(const TrialRecord& t) {
  const TaskView v = task_view(t);
  RunVerdict r;
  // The ball's first frame >= 1 mm from where it was when the task started.
  std::optional<std::size_t> roll;
  if (!v.frames.empty() && std::isfinite(v.frames.front()->inner_mass_m[0])) {
    const auto& start = v.frames.front()->inner_mass_m;
    for (std::size_t k = 0; k < v.frames.size() && !roll; ++k) {
      const auto& p = v.frames[k]->inner_mass_m;
      const double moved = std::hypot(p[0] - start[0], p[1] - start[1], p[2] - start[2]);
      if (moved >= kBallMovedM) roll = k;
    }
  }
  const double roll_s = roll ? v.frames[*roll]->time_s : kNaN;
  const auto& first = v.first_readjust_s;
  const double before_s = roll ? roll_s : v.end_s + 1.0;
  const auto early = [&](std::size_t i) { return first[i] && *first[i] < before_s; };
  r.criteria.push_back({"early-f1-f2", early(0) && early(1),
                        "first F1/F2 readjustments " + when(first[0], v.start_s) + " / " +
                            when(first[1], v.start_s) + ", ball moves " +
                            (roll ? "t+" + fmt(roll_s - v.start_s, 1) + " s" : "never")});
  r.criteria.push_back(
      {"change-stop", t.outcome == "pressure_change_stop", "outcome " + outcome_text(t)});
  const double stop_s = v.stop != nullptr ? v.stop->time_s : kNaN;
  const bool at_roll = roll && v.stop != nullptr && stop_s >= roll_s - 1e-9 &&
                       stop_s <= roll_s + kRollToStopS + 1e-9;
  r.criteria.push_back(
      {"stop-at-roll", at_roll,
       v.stop == nullptr ? "no stop"
       : roll            ? "stop " + fmt(stop_s - roll_s, 2) + " s after the ball moves"
                         : "stop at t+" + fmt(stop_s - v.start_s, 1) + " s, the ball never moved"});
  // The jump: from the frame before the ball moves (or before the stop) to the stop's frame.
  std::array<double, 3> change{kNaN, kNaN, kNaN};
  bool up_down = false;
  std::string why = "no pressure-change stop (" + outcome_text(t) + ")";
  if (t.outcome == "pressure_change_stop" && v.stop != nullptr) {
    const auto stop_at = static_cast<std::size_t>(
        std::find(v.frames.begin(), v.frames.end(), v.stop) - v.frames.begin());
    std::size_t before = stop_at > 0 ? stop_at - 1 : 0;
    if (roll && *roll <= stop_at) before = *roll > 0 ? *roll - 1 : 0;
    for (std::size_t i = 0; i < 3; ++i)
      change[i] = v.stop->pressure_kpa[i] - v.frames[before]->pressure_kpa[i];
    up_down = change[0] > kQuantumKpa && change[1] > kQuantumKpa && change[2] < -kQuantumKpa;
    why = "F1/F2/F3 " + finger_list(v.frames[before]->pressure_kpa) + " -> " +
          finger_list(v.stop->pressure_kpa) + " kPa";
  }
  r.criteria.push_back({"f1-f2-up-f3-down", up_down, why});
  const auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; };
  r.numbers = {{"ball_moves_at_task_s", roll ? number(roll_s - v.start_s) : nullptr},
               {"stop_at_task_s", number(stop_s - v.start_s)},
               {"pressure_change_kpa", {number(change[0]), number(change[1]), number(change[2])}}};
  return r;
}

struct Experiment {
  std::string scenario;
  std::string label;
  std::vector<std::string> criteria;  // names, in the evaluator's order
  RunVerdict (*evaluate)(const TrialRecord&);
};

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> all = {
      {"paper-cylinder", "cylinder", {"early-f1-f2", "then-f3", "f3-weak-stop"}, evaluate_cylinder},
      {"paper-sphere", "sphere", {"completed", "f3-readjusted", "f3-near-30"}, evaluate_sphere},
      {"paper-box",
       "box",
       {"early-f1-f2", "change-stop", "stop-at-roll", "f1-f2-up-f3-down"},
       evaluate_box},
  };
  return all;
}

enum class Libm { Here, Sse2 };
constexpr std::array<Libm, 2> kVariants{Libm::Here, Libm::Sse2};
const char* variant_name(Libm l) { return l == Libm::Here ? "default libm" : "SSE2 libm"; }
const char* variant_key(Libm l) { return l == Libm::Here ? "default" : "sse2"; }

struct Job {
  std::size_t experiment;
  int run;
  Libm libm;
};

struct RunResult {
  TrialRecord trial;
  RunVerdict verdict;
};

}  // namespace

CheckResult check_paper_outcomes(const CheckContext& ctx) {
  std::vector<std::size_t> chosen{0, 1, 2};
  int runs = 10;
  if (ctx.scope == Scope::Quick) runs = 4;
  if (ctx.tiny()) {
    chosen = {2};  // the box: the shortest trial, and every kind of criterion
    runs = 1;      // one perturbed run, under each libm variant
  }
  const int needed = static_cast<int>(std::ceil(kPassFraction * runs - 1e-9));

  std::vector<Perturbation> perturbations;  // [experiment slot][run]
  std::vector<Job> jobs;
  for (std::size_t e = 0; e < chosen.size(); ++e)
    for (int i = 0; i < runs; ++i) {
      perturbations.push_back(perturb_scenario(experiments()[chosen[e]].scenario, i));
      for (const Libm l : kVariants) jobs.push_back({e, i, l});
    }
  const std::filesystem::path scratch =
      ctx.scratch_dir.empty()
          ? std::filesystem::temp_directory_path() /
                ("fb-paper-outcomes-" + std::to_string(static_cast<long>(::getpid())))
          : ctx.scratch_dir;
  const auto results = parallel_map<RunResult>(ctx.jobs, jobs.size(), [&](std::size_t j) {
    const Job& job = jobs[j];
    const Experiment& x = experiments()[chosen[job.experiment]];
    const Perturbation& p = perturbations[job.experiment * static_cast<std::size_t>(runs) +
                                          static_cast<std::size_t>(job.run)];
    const sim::TrialRequest request =
        make_request(x.scenario, p.overrides, ctx, static_cast<std::uint64_t>(job.run), true);
    RunResult r;
    r.trial = job.libm == Libm::Here
                  ? run_trial_here(request)
                  : run_trial_with_sse2_libm(
                        ctx.self_exe, request,
                        scratch / (x.scenario + "-" + std::to_string(job.run) + "-sse2"));
    r.verdict = x.evaluate(r.trial);
    int met = 0;
    for (const Criterion& c : r.verdict.criteria) met += c.met ? 1 : 0;
    ctx.say(x.scenario + " run " + std::to_string(job.run) + " (" + variant_name(job.libm) +
            "): " + outcome_text(r.trial) + ", " + std::to_string(met) + "/" +
            std::to_string(r.verdict.criteria.size()) + " criteria");
    return r;
  });

  CheckResult r;
  r.goal = kPassFraction;
  r.tolerance = 0.0;
  r.goal_text = ">= " + std::to_string(needed) + " of " + std::to_string(runs) +
                " perturbed runs as the paper tells each experiment, under both libm variants";
  r.figure.kind = "bars";
  r.figure.title = "Runs as the paper tells it (placement +-1 mm, friction +-5 %)";
  r.figure.xlabel = "experiment";
  r.figure.ylabel = "fraction of perturbed runs";
  r.figure.goal_band = {{kPassFraction, 1.0}};
  std::array<FigureSeries, 2> bars{FigureSeries{variant_name(Libm::Here), {}, {}, {}, {}},
                                   FigureSeries{variant_name(Libm::Sse2), {}, {}, {}, {}}};
  double worst = 1.0;
  std::string worst_text;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t e = 0; e < chosen.size(); ++e) {
    const Experiment& x = experiments()[chosen[e]];
    r.figure.categories.push_back(x.label);
    nlohmann::json variants = nlohmann::json::object();
    for (std::size_t v = 0; v < kVariants.size(); ++v) {
      const Libm libm = kVariants[v];
      int as_paper = 0;
      std::vector<int> met(x.criteria.size(), 0);
      std::vector<std::string> example(x.criteria.size());  // the first failing run's numbers
      nlohmann::json run_rows = nlohmann::json::array();
      for (std::size_t j = 0; j < jobs.size(); ++j) {
        if (jobs[j].experiment != e || jobs[j].libm != libm) continue;
        const RunResult& res = results[j];
        if (res.verdict.all_met()) ++as_paper;
        nlohmann::json criteria = nlohmann::json::object();
        for (std::size_t c = 0; c < res.verdict.criteria.size(); ++c) {
          const Criterion& k = res.verdict.criteria[c];
          if (k.met)
            ++met[c];
          else if (example[c].empty())
            example[c] = "run " + std::to_string(jobs[j].run) + ": " + k.why;
          criteria[k.name] = {{"met", k.met}, {"measured", k.why}};
        }
        run_rows.push_back({{"run", jobs[j].run},
                            {"perturbation", perturbations[e * static_cast<std::size_t>(runs) +
                                                           static_cast<std::size_t>(jobs[j].run)]
                                                 .to_json()},
                            {"outcome", res.trial.outcome},
                            {"stop_finger", res.trial.stop_finger},
                            {"readjustments", res.trial.readjustments},
                            {"task_s", res.trial.task_end_s - res.trial.task_start_s},
                            {"as_paper", res.verdict.all_met()},
                            {"criteria", criteria},
                            {"numbers", res.verdict.numbers}});
      }
      const double fraction = static_cast<double>(as_paper) / runs;
      bars[v].x.push_back(static_cast<double>(e));
      bars[v].y.push_back(fraction);
      const std::string tally = std::to_string(as_paper) + "/" + std::to_string(runs);
      if (worst_text.empty() || fraction < worst) {
        worst = fraction;
        worst_text = tally + " " + x.scenario + ", " + variant_name(libm);
      }
      if (as_paper < needed) {
        std::string line = x.scenario + ", " + variant_name(libm) + ": " + tally +
                           " runs as the paper tells it (need " + std::to_string(needed) + "):";
        for (std::size_t c = 0; c < x.criteria.size(); ++c) {
          line += " " + x.criteria[c] + " " + std::to_string(met[c]) + "/" + std::to_string(runs);
          if (!example[c].empty()) line += " (" + example[c] + ")";
          line += c + 1 < x.criteria.size() ? ";" : "";
        }
        r.failures.push_back(line);
      }
      nlohmann::json per_criterion = nlohmann::json::object();
      for (std::size_t c = 0; c < x.criteria.size(); ++c) per_criterion[x.criteria[c]] = met[c];
      variants[variant_key(libm)] = {{"as_paper", as_paper},
                                     {"runs", runs},
                                     {"criteria_met", per_criterion},
                                     {"passed", as_paper >= needed},
                                     {"runs_detail", run_rows}};
    }
    rows.push_back({{"scenario", x.scenario}, {"criteria", x.criteria}, {"variants", variants}});
  }
  for (FigureSeries& s : bars) r.figure.series.push_back(std::move(s));
  r.details = {{"experiments", rows},
               {"runs_per_variant", runs},
               {"needed", needed},
               {"sse2_tunables", kSse2LibmTunables},
               {"cpu_has_fma", static_cast<bool>(__builtin_cpu_supports("fma"))},
               {"cpu_has_avx2", static_cast<bool>(__builtin_cpu_supports("avx2"))},
               {"placement_mm", 1.0},
               {"friction_factor", {0.95, 1.05}}};
  r.measured = worst;
  r.measured_text = worst_text;
  r.passed = r.failures.empty();
  return r;
}

}  // namespace fingerbench::validate
