// learned-scaling: the paper's threshold learning (section 4) starts each finger's safety
// threshold at "the minimum contact force which keeps the object in equilibrium", i.e. at the
// pressure of the lightest grasp that holds the object against its weight by friction: it scales
// with m / mu. Per object, `fingerbench learn` (sim::learn_thresholds) is run at mass m0 and 2 m0
// and friction mu0 and mu0 / 2 (the catalogue's m0, mu0), and each finger's learned safety
// threshold over the base configuration's must be (m / mu) / (m0 / mu0) within 20 % (goal ratio 2
// for 2 m or mu / 2, 4 for both).
//
// The hand's torques (grasp torque, post-lift hold, readjustment increment, the lightest probe
// torque) are scaled with the same load factor: a grasp that holds m0 with margin cannot lift
// 4 m0 / mu0 (the learning throws), and with the torques scaled the configurations are similar
// experiments (every force in proportion to the load), so the goal follows from Coulomb's law for
// both the initial (stage 1) and the learned (stages 2-3) thresholds. The torque bisection of
// stage 1 gets 7 steps instead of 5: its bracket then resolves the holding torque to < 1 % of the
// bracket rather than 3 %, so that the instrument's own resolution stays well inside the
// tolerance.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>

#include "checks.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/threshold_learning.hpp"
#include "fingerbench/validate/learned_scaling.hpp"
#include "trials.hpp"

namespace fingerbench::validate {

namespace learned_scaling {
namespace {

std::string finger_name(std::size_t f) { return "F" + std::to_string(f + 1); }

double load_of(const LearnedCase& c) { return c.mass_kg / c.friction; }

// value / base per finger; NaN where a threshold is missing or not positive.
std::array<double, 3> ratios(const std::array<double, 3>& value,
                             const std::array<double, 3>& base) {
  std::array<double, 3> out{kNaN, kNaN, kNaN};
  for (std::size_t f = 0; f < 3; ++f)
    if (value[f] > 0.0 && base[f] > 0.0) out[f] = value[f] / base[f];
  return out;
}

}  // namespace

CheckResult evaluate(std::span<const LearnedCase> cases) {
  CheckResult r;
  r.goal = 0.0;
  r.tolerance = kTolerance;
  r.goal_text = "learned safety / base = (m/mu) / (m0/mu0) +- 20 % per finger";
  r.figure.kind = "points";
  r.figure.title = "Safety threshold ratios to the base, over (m/mu)/(m0/mu0)";
  r.figure.xlabel = "expected ratio (m/mu) / (m0/mu0)";
  r.figure.ylabel = "measured ratio / expected";
  r.figure.goal_band = {{1.0 - kTolerance, 1.0 + kTolerance}};

  r.table_header = {"case",          "expected",       "stage-1 safety F1/F2/F3 (kPa)",
                    "stage-1 ratio", "learned safety", "learned ratio",
                    "converged"};
  const auto triple = [](const std::array<double, 3>& v, int digits) {
    return fmt(v[0], digits) + " / " + fmt(v[1], digits) + " / " + fmt(v[2], digits);
  };

  std::vector<std::string> objects;
  for (const LearnedCase& c : cases)
    if (std::find(objects.begin(), objects.end(), c.object) == objects.end())
      objects.push_back(c.object);

  double worst = kNaN, worst_initial = kNaN;
  std::string worst_case;
  bool any_ratio = false;
  nlohmann::json rows = nlohmann::json::array();
  for (const std::string& object : objects) {
    const LearnedCase* base = nullptr;
    for (const LearnedCase& c : cases)
      if (c.object == object && c.base) base = &c;
    std::array<FigureSeries, 3> learned_series;
    for (std::size_t f = 0; f < 3; ++f) learned_series[f].label = object + " " + finger_name(f);
    FigureSeries initial_series{object + " stage 1 (F1-F3)", {}, {}, {}, {}};
    for (const LearnedCase& c : cases) {
      if (c.object != object) continue;
      const std::string name = object + " " + c.label;
      nlohmann::json row = {{"object", object},
                            {"config", c.label},
                            {"base", c.base},
                            {"mass_kg", c.mass_kg},
                            {"friction", c.friction},
                            {"initial_safety_kpa", c.initial_safety_kpa},
                            {"learned_safety_kpa", c.learned_safety_kpa},
                            {"converged", c.converged},
                            {"holding_torque_nm", c.holding_torque_nm},
                            {"grasp_torque_nm", c.grasp_torque_nm},
                            {"trials", c.trials},
                            {"wall_s", c.wall_s}};
      if (!c.error.empty()) {
        row["error"] = c.error;
        r.failures.push_back(name + ": learning failed: " + c.error);
      } else if (!c.converged) {
        r.failures.push_back(name + ": safety did not converge (no raised set passed; F1-F3 " +
                             fmt(c.learned_safety_kpa[0], 2) + "/" +
                             fmt(c.learned_safety_kpa[1], 2) + "/" +
                             fmt(c.learned_safety_kpa[2], 2) + " kPa are the highest tried)");
      }
      const std::string converged = !c.error.empty() ? "failed" : c.converged ? "yes" : "no";
      if (c.base) {
        r.table_rows.push_back({name, "1 (base)", triple(c.initial_safety_kpa, 2), "",
                                triple(c.learned_safety_kpa, 2), "", converged});
        rows.push_back(row);
        continue;
      }
      if (base == nullptr) {
        r.failures.push_back(name + ": no base configuration of " + object + " to compare with");
        rows.push_back(row);
        continue;
      }
      if (!base->error.empty()) {
        r.failures.push_back(name + ": no usable base (its learning failed)");
        rows.push_back(row);
        continue;
      }
      const double expected = load_of(c) / load_of(*base);
      const std::array<double, 3> learned = ratios(c.learned_safety_kpa, base->learned_safety_kpa);
      const std::array<double, 3> initial = ratios(c.initial_safety_kpa, base->initial_safety_kpa);
      std::array<double, 3> learned_error{kNaN, kNaN, kNaN}, initial_error{kNaN, kNaN, kNaN};
      double case_worst = kNaN;
      std::size_t case_worst_finger = 0;
      for (std::size_t f = 0; f < 3; ++f) {
        learned_error[f] = std::abs(learned[f] / expected - 1.0);
        initial_error[f] = std::abs(initial[f] / expected - 1.0);
        if (std::isfinite(learned_error[f])) {
          any_ratio = true;
          learned_series[f].x.push_back(expected);
          learned_series[f].y.push_back(learned[f] / expected);
          if (!(learned_error[f] <= case_worst)) {
            case_worst = learned_error[f];
            case_worst_finger = f;
          }
          if (!(learned_error[f] <= worst)) {
            worst = learned_error[f];
            worst_case =
                name + " " + finger_name(f) + ": " + fmt(learned[f], 2) + " vs " + fmt(expected, 2);
          }
        }
        if (std::isfinite(initial_error[f])) {
          initial_series.x.push_back(expected);
          initial_series.y.push_back(initial[f] / expected);
          if (!(initial_error[f] <= worst_initial)) worst_initial = initial_error[f];
        }
      }
      if (!std::isfinite(case_worst)) {
        if (c.error.empty())  // a failed learning has its line already
          r.failures.push_back(name + ": no learned safety ratio (missing thresholds)");
      } else if (case_worst > kTolerance) {
        r.failures.push_back(name + ": learned safety ratio F1/F2/F3 " + fmt(learned[0], 2) + "/" +
                             fmt(learned[1], 2) + "/" + fmt(learned[2], 2) + " vs expected " +
                             fmt(expected, 2) + " (error " + fmt(case_worst, 2) + " on " +
                             finger_name(case_worst_finger) + "; stage 1 " + fmt(initial[0], 2) +
                             "/" + fmt(initial[1], 2) + "/" + fmt(initial[2], 2) + ")");
      }
      r.table_rows.push_back({name, fmt(expected, 2), triple(c.initial_safety_kpa, 2),
                              triple(initial, 2), triple(c.learned_safety_kpa, 2),
                              triple(learned, 2), converged});
      row["expected_ratio"] = expected;
      row["learned_ratio"] = learned;
      row["initial_ratio"] = initial;
      row["learned_error"] = learned_error;
      row["initial_error"] = initial_error;
      rows.push_back(row);
    }
    for (FigureSeries& s : learned_series) r.figure.series.push_back(std::move(s));
    r.figure.series.push_back(std::move(initial_series));
  }
  if (!any_ratio && r.failures.empty())
    r.failures.push_back("no configuration to compare with a base (need >= 2 per object)");
  r.details["cases"] = rows;
  r.details["worst_initial_error"] =
      std::isfinite(worst_initial) ? nlohmann::json(worst_initial) : nlohmann::json(nullptr);
  r.measured = worst;
  r.measured_text = "worst learned ratio error " + fmt(worst, 2) +
                    (worst_case.empty() ? "" : " (" + worst_case + ")") + "; stage 1 worst " +
                    fmt(worst_initial, 2);
  r.passed = r.failures.empty();
  return r;
}

}  // namespace learned_scaling

namespace {

struct LoadConfig {
  const char* label;
  double mass_factor;
  double friction_factor;
};

constexpr LoadConfig kBase{"base", 1.0, 1.0};
constexpr LoadConfig kDoubleMass{"2m", 2.0, 1.0};
constexpr LoadConfig kHalfFriction{"mu/2", 1.0, 0.5};
constexpr LoadConfig kBoth{"2m mu/2", 2.0, 0.5};

constexpr const char* kScenario = "default";
constexpr int kBisectionSteps = 7;

learned_scaling::LearnedCase learn_case(const std::string& object, const LoadConfig& load,
                                        const CheckContext& ctx) {
  learned_scaling::LearnedCase c;
  c.object = object;
  c.label = load.label;
  c.base = load.mass_factor == 1.0 && load.friction_factor == 1.0;
  const auto start = std::chrono::steady_clock::now();
  try {
    // The goal side: the catalogue's object with the check's own factors, without ctx.extra.
    const sim::Scenario catalogue = load_goal_scenario(kScenario, {{"object", object}});
    Overrides own{{"object.mass", fmt(catalogue.object.mass_kg * load.mass_factor, 6)},
                  {"object.friction", fmt(catalogue.object.friction * load.friction_factor, 6)}};
    Overrides with_object = own;
    with_object.insert(with_object.begin(), {"object", object});
    const sim::Scenario loaded = load_goal_scenario(kScenario, with_object);
    c.mass_kg = loaded.object.total_mass_kg();
    c.friction = loaded.object.friction;
    const double load_factor =
        (c.mass_kg / c.friction) / (catalogue.object.total_mass_kg() / catalogue.object.friction);

    // Similar experiments: every hand torque in proportion to the load (see the file comment).
    const double max_nm = catalogue.hand.max_torque_nm;
    const double grasp_nm = std::min(catalogue.hand.grasp_torque_nm * load_factor, max_nm);
    own.emplace_back("hand.grasp_torque_nm", fmt(grasp_nm, 6));
    own.emplace_back("thresholds.torque_increment_nm",
                     fmt(catalogue.thresholds.torque_increment_nm * load_factor, 6));

    sim::LearningOptions options;
    options.scenario = kScenario;
    options.object = object;
    options.overrides = own;
    options.overrides.insert(options.overrides.end(), ctx.extra.begin(), ctx.extra.end());
    options.min_grasp_torque_nm = sim::LearningOptions{}.min_grasp_torque_nm * load_factor;
    options.torque_bisection_steps = kBisectionSteps;
    // Tiny (unit tests): one seed, so each set is the four manipulations once.
    if (ctx.tiny()) options.seeds = {0};
    c.grasp_torque_nm = grasp_nm;

    const sim::LearningResult learned = sim::learn_thresholds(options);
    for (std::size_t f = 0; f < 3; ++f) {
      c.initial_safety_kpa[f] = learned.initial.finger[f].safety_kpa;
      c.learned_safety_kpa[f] = learned.learned.finger[f].safety_kpa;
    }
    c.converged = learned.safety_converged;
    c.holding_torque_nm = learned.holding_torque_nm;
    c.trials = learned.total_trials();
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
}

}  // namespace

CheckResult check_learned_scaling(const CheckContext& ctx) {
  std::vector<std::string> objects{"tin", "soda-can"};
  std::vector<LoadConfig> loads{kBase, kDoubleMass, kHalfFriction, kBoth};
  if (ctx.scope == Scope::Quick) {
    objects = {"tin"};
  } else if (ctx.tiny()) {
    objects = {"tin"};
    loads = {kBase, kDoubleMass};
  }
  struct Job {
    std::size_t object, load;
  };
  std::vector<Job> jobs;
  for (std::size_t o = 0; o < objects.size(); ++o)
    for (std::size_t l = 0; l < loads.size(); ++l) jobs.push_back({o, l});
  // learn_thresholds runs its trials one after another: the configurations run in parallel.
  const auto cases =
      parallel_map<learned_scaling::LearnedCase>(ctx.jobs, jobs.size(), [&](std::size_t i) {
        const std::string& object = objects[jobs[i].object];
        const LoadConfig& load = loads[jobs[i].load];
        learned_scaling::LearnedCase c = learn_case(object, load, ctx);
        ctx.say(object + " " + load.label + ": " +
                (c.error.empty()
                     ? "learned safety F1/F2/F3 " + fmt(c.learned_safety_kpa[0], 2) + "/" +
                           fmt(c.learned_safety_kpa[1], 2) + "/" + fmt(c.learned_safety_kpa[2], 2) +
                           " kPa" + (c.converged ? "" : " (not converged)")
                     : "failed: " + c.error) +
                " (" + std::to_string(c.trials) + " trials, " + fmt(c.wall_s, 0) + " s)");
        return c;
      });
  CheckResult r = learned_scaling::evaluate(cases);
  r.details["scenario"] = kScenario;
  r.details["torque_bisection_steps"] = kBisectionSteps;
  r.details["hand_torques"] = "grasp, hold and increment torques scaled with (m/mu)/(m0/mu0)";
  return r;
}

}  // namespace fingerbench::validate
