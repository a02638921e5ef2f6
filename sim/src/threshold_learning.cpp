#include "fingerbench/sim/threshold_learning.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "fingerbench/sim/planner.hpp"
#include "fingerbench/sim/scenario.hpp"

namespace fingerbench::sim {
namespace {

// Shortest text that reads back to the same double, so that overrides and the written thresholds
// file put exactly the learned values in force.
std::string exact_text(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (ec != std::errc()) throw std::runtime_error("threshold learning: cannot format a number");
  return std::string(buffer, end);
}

// Rounds to a multiple of `resolution`, dividing by the integer 1/resolution when there is one so
// that 0.01 steps give the doubles nearest to 23.24, not 23.240000000000002.
double round_to(double v, double resolution) {
  if (!(resolution > 0.0)) return v;
  const double per_unit = std::round(1.0 / resolution);
  if (per_unit >= 1.0 && std::abs(per_unit * resolution - 1.0) < 1e-12)
    return std::round(v * per_unit) / per_unit;
  return std::round(v / resolution) * resolution;
}

std::string two_decimals(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << v;
  return out.str();
}

void check_options(const LearningOptions& o) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("threshold learning: " + what);
  };
  if (o.manipulations.empty()) fail("manipulations must not be empty");
  if (o.seeds.empty()) fail("seeds must not be empty");
  if (o.trials_per_set < 0) fail("trials_per_set must be >= 0");
  if (!(o.slip_tolerance_mm > 0.0)) fail("slip_tolerance_mm must be > 0");
  if (!(o.readjust_margin >= 0.0)) fail("readjust_margin must be >= 0");
  if (!(o.safety_raise_factor > 1.0)) fail("safety_raise_factor must be > 1");
  if (o.max_raise_rounds < 0) fail("max_raise_rounds must be >= 0");
  if (!(o.readjust_lower_fraction > 0.0 && o.readjust_lower_fraction <= 1.0))
    fail("readjust_lower_fraction must be in (0, 1]");
  if (!(o.min_grasp_torque_nm > 0.0)) fail("min_grasp_torque_nm must be > 0");
  if (o.torque_bisection_steps < 0) fail("torque_bisection_steps must be >= 0");
  if (!(o.task_timeout_s >= 0.0)) fail("task_timeout_s must be >= 0");
}

// The overrides every trial of the procedure starts from.
Overrides base_overrides(const LearningOptions& o) {
  Overrides out;
  if (!o.object.empty()) out.emplace_back("object", o.object);
  out.insert(out.end(), o.overrides.begin(), o.overrides.end());
  if (o.task_timeout_s > 0.0) out.emplace_back("task.timeout_s", exact_text(o.task_timeout_s));
  return out;
}

std::vector<std::string> as_texts(const Overrides& overrides) {
  std::vector<std::string> out;
  for (const auto& [k, v] : overrides) out.push_back(k + "=" + v);
  return out;
}

// What a grasp-torque probe saw at the end of the lift.
struct Probe {
  bool held = false;
  core::FingerValues pressure_kpa{};
};

class Learner {
 public:
  explicit Learner(const LearningOptions& options)
      : options_(options),
        base_(base_overrides(options)),
        scenario_(load_scenario(options.scenario, as_texts(base_))) {}

  LearningResult run() {
    LearningResult result;
    result.object = scenario_.object.name;
    measure_holding_pressure(result);
    result.initial = with_safety(result.holding_pressure_kpa, 1.0);
    raise_safety(result);
    lower_readjust(result);
    return result;
  }

 private:
  // Step 1: bisection on the grasp torque for the lowest one that still lifts the object.
  void measure_holding_pressure(LearningResult& result) {
    double held_nm = scenario_.hand.grasp_torque_nm;
    Probe held = probe(held_nm, result);
    if (!held.held)
      throw std::runtime_error("threshold learning: the object '" + scenario_.object.name +
                               "' is not lifted even at the scenario's grasp torque " +
                               exact_text(held_nm) + " N*m");
    double lost_nm = std::min(options_.min_grasp_torque_nm, held_nm);
    if (const Probe low = probe(lost_nm, result); low.held) {
      held_nm = lost_nm;
      held = low;
    } else {
      for (int i = 0; i < options_.torque_bisection_steps; ++i) {
        const double mid = 0.5 * (held_nm + lost_nm);
        const Probe p = probe(mid, result);
        if (p.held) {
          held_nm = mid;
          held = p;
        } else {
          lost_nm = mid;
        }
      }
    }
    result.holding_torque_nm = held_nm;
    // A finger below the contact floor would be skipped by the policy; its safety sits just
    // above the floor so that the thresholds stay valid.
    const double floor = scenario_.thresholds.contact_floor_kpa;
    const double step = std::max(options_.threshold_resolution_kpa, 1e-6);
    for (std::size_t f = 0; f < core::kFingerCount; ++f)
      result.holding_pressure_kpa[f] =
          std::max(round_to(held.pressure_kpa[f], options_.threshold_resolution_kpa), floor + step);
  }

  Probe probe(double grasp_torque_nm, LearningResult& result) {
    TrialRequest request;
    request.scenario = options_.scenario;
    request.overrides = base_;
    request.overrides.emplace_back("hand.grasp_torque_nm", exact_text(grasp_torque_nm));
    request.overrides.emplace_back("policy", "open-loop");
    request.seed = options_.seeds.front();
    request.record_series = true;
    request.task_driver = [](TaskPhase&) { return TaskPhaseResult{}; };  // the lift is enough
    ++result.probe_trials;
    TrialResult trial;
    try {
      trial = run_trial(request);
    } catch (const PlanError& e) {
      if (e.step() != 0) throw;
      return {};  // the grasp no longer touches the object: it was lost during the lift
    }
    if (options_.on_trial) options_.on_trial("probe", trial);
    return judge_lift(trial);
  }

  Probe judge_lift(const TrialResult& trial) const {
    Probe p;
    const SeriesSample* before = nullptr;
    const SeriesSample* lifted = nullptr;
    for (const SeriesSample& s : trial.series) {
      if (s.phase == "close") before = &s;
      if (s.phase == "lift") lifted = &s;
    }
    if (before == nullptr || lifted == nullptr || trial.outcome == TrialOutcome::Dropped) return p;
    const double rise_m = lifted->object_pose[2] - before->object_pose[2];
    p.held = rise_m >= scenario_.lift.height_m - 1e-3 * options_.lift_slip_tolerance_mm;
    p.pressure_kpa = lifted->max_pressure_kpa;
    return p;
  }

  // The scenario's thresholds with safety = holding pressure * scale, readjust above it.
  core::Thresholds with_safety(const core::FingerValues& holding_kpa, double scale) const {
    core::Thresholds t = scenario_.thresholds;
    for (std::size_t f = 0; f < core::kFingerCount; ++f) {
      const double safety = round_to(holding_kpa[f] * scale, options_.threshold_resolution_kpa);
      t.finger[f].safety_kpa = safety;
      t.finger[f].readjust_kpa =
          round_to(safety * (1.0 + options_.readjust_margin), options_.threshold_resolution_kpa);
    }
    core::validate(t);
    return t;
  }

  // Step 2: raise safety (and readjust with it) until a set passes.
  void raise_safety(LearningResult& result) {
    double scale = 1.0;
    for (int round = 0; round <= options_.max_raise_rounds; ++round) {
      const core::Thresholds t = with_safety(result.holding_pressure_kpa, scale);
      const SetRecord& set = run_set("raise", t, result);
      result.learned = t;
      if (set.failures == 0) {
        result.safety_converged = true;
        return;
      }
      scale *= options_.safety_raise_factor;
    }
  }

  // Step 3: lower readjust towards safety until a set fails; keep the last good value. Without a
  // passing raised set there is no good value to lower from.
  void lower_readjust(LearningResult& result) {
    if (!result.safety_converged) return;
    const core::Thresholds start = result.learned;
    const int rounds = static_cast<int>(std::ceil(1.0 / options_.readjust_lower_fraction - 1e-9));
    for (int k = 1; k <= rounds; ++k) {
      core::Thresholds t = start;
      const double kept = std::max(0.0, 1.0 - k * options_.readjust_lower_fraction);
      for (std::size_t f = 0; f < core::kFingerCount; ++f) {
        core::FingerThresholds& ft = t.finger[f];
        const double band = start.finger[f].readjust_kpa - ft.safety_kpa;
        ft.readjust_kpa = std::max(ft.safety_kpa, round_to(ft.safety_kpa + kept * band,
                                                           options_.threshold_resolution_kpa));
      }
      core::validate(t);
      if (run_set("lower", t, result).failures != 0) return;
      result.learned = t;
    }
  }

  const SetRecord& run_set(const char* stage, const core::Thresholds& t, LearningResult& result) {
    SetRecord set;
    set.stage = stage;
    set.thresholds = t;
    const std::size_t m_count = options_.manipulations.size();
    const std::size_t per_set = options_.trials_per_set > 0
                                    ? static_cast<std::size_t>(options_.trials_per_set)
                                    : m_count * options_.seeds.size();
    const Overrides thresholds = threshold_overrides(t);
    for (std::size_t i = 0; i < per_set; ++i) {
      const Manipulation& m = options_.manipulations[i % m_count];
      TrialRequest request;
      request.scenario = options_.scenario;
      request.overrides = base_;
      request.overrides.insert(request.overrides.end(), m.overrides.begin(), m.overrides.end());
      request.overrides.insert(request.overrides.end(), thresholds.begin(), thresholds.end());
      request.overrides.emplace_back("policy", options_.policy);
      request.seed = options_.seeds[(i / m_count) % options_.seeds.size()];
      const TrialResult trial = run_trial(request);
      ++set.trials;
      ++result.set_trials;
      if (options_.on_trial) options_.on_trial(stage, trial);
      set.max_slip_mm = std::max(set.max_slip_mm, trial.metrics.slip_mm);
      switch (trial.outcome) {
        case TrialOutcome::Completed:
          ++set.completed;
          break;
        case TrialOutcome::WeakContactStop:
        case TrialOutcome::PressureChangeStop:
          ++set.stops;
          break;
        case TrialOutcome::Timeout:
        case TrialOutcome::Fault:
          ++set.timeouts;
          break;
        case TrialOutcome::Dropped:
          break;
      }
      const std::string why = learning_failure(trial, options_);
      if (!why.empty()) {
        set.failures = 1;
        set.first_failure = m.name + " seed " + std::to_string(request.seed) + ": " + why;
        break;  // the set has failed; its remaining trials cannot change that
      }
    }
    result.sets.push_back(std::move(set));
    return result.sets.back();
  }

  const LearningOptions& options_;
  Overrides base_;
  Scenario scenario_;
};

}  // namespace

std::vector<Manipulation> default_manipulations() {
  const auto translate = [](const char* name, const char* vector) {
    return Manipulation{
        name, {{"path.translate_m", vector}, {"path.rotate_deg", "0"}, {"path.steps", "20"}}};
  };
  const auto rotate = [](const char* name, const char* degrees) {
    return Manipulation{name,
                        {{"path.translate_m", "[0, 0, 0]"},
                         {"path.rotate_deg", degrees},
                         {"path.axis", "[0, 0, 1]"},
                         {"path.steps", "20"}}};
  };
  return {translate("translate -y 5 mm", "[0, -0.005, 0]"),
          translate("translate +y 5 mm", "[0, 0.005, 0]"), rotate("rotate +3 deg", "3"),
          rotate("rotate -3 deg", "-3")};
}

Overrides threshold_overrides(const core::Thresholds& t) {
  static constexpr const char* kFingers[core::kFingerCount] = {"F1", "F2", "F3"};
  Overrides out;
  for (std::size_t f = 0; f < core::kFingerCount; ++f) {
    const std::string prefix = std::string("thresholds.") + kFingers[f] + ".";
    out.emplace_back(prefix + "readjust_kpa", exact_text(t.finger[f].readjust_kpa));
    out.emplace_back(prefix + "safety_kpa", exact_text(t.finger[f].safety_kpa));
    out.emplace_back(prefix + "change_kpa", exact_text(t.finger[f].change_kpa));
  }
  out.emplace_back("thresholds.max_readjustments", std::to_string(t.max_readjustments));
  out.emplace_back("thresholds.torque_increment_nm", exact_text(t.torque_increment_nm));
  out.emplace_back("thresholds.contact_floor_kpa", exact_text(t.contact_floor_kpa));
  return out;
}

std::string learning_failure(const TrialResult& r, const LearningOptions& o) {
  if (r.outcome == TrialOutcome::Dropped) return "dropped";
  const double slip_tolerance_mm = o.slip_tolerance_mm;
  if (r.metrics.slip_mm > slip_tolerance_mm)
    return "slip " + two_decimals(r.metrics.slip_mm) + " mm > " + two_decimals(slip_tolerance_mm) +
           " mm";
  if (o.contact_break_fails) {
    for (std::size_t f = 0; f < core::kFingerCount; ++f)
      if (r.metrics.contact_breaks[f] > 0) return "contact break on F" + std::to_string(f + 1);
  }
  if (o.stop_fails &&
      (r.outcome == TrialOutcome::WeakContactStop || r.outcome == TrialOutcome::PressureChangeStop))
    return std::string("stopped (") + to_string(r.outcome) + ")";
  return {};
}

LearningResult learn_thresholds(const LearningOptions& options) {
  check_options(options);
  return Learner(options).run();
}

}  // namespace fingerbench::sim
