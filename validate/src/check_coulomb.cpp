// coulomb: the lightest squeeze that holds an object still must be what Coulomb's law asks of the
// contacts the grasp actually has. Per object and friction, a hold-only trial (torque-limited
// fingers) is run at grasp torques bisected (in log space) between a feather touch and the
// drive's ceiling for the lightest that holds 5 s. At that grasp, the contacts' Coulomb capacity
// is sum_i Fn_i (mu cos(beta_i) + sin(beta_i)) (grasp-physics.md section 4), from Bullet's
// manifolds (fingers and palm). A grasp at the verge of slipping has capacity = m g, so measured
// = capacity / (m g) = sum(N) / (m g / mu_eff): 1 when the simulator obeys Coulomb, < 1 when it
// holds with less than the law allows, > 1 when it needs more. Goal 1 within 10 %. Also
// reported, as engine grasp benchmarks do (MotrixSim): mu_crit = m g / sum(N) at a fixed squeeze
// (the drive's ceiling), with and without the direction correction.
//
// The drive is back-drivable in this check (hand.worm_holding_torque_nm = 0). The question is the
// contact law, friction cone against squeeze, so the squeeze must be the motors' alone. With the
// worm's lock, an object that wedges between the fingers pushes them open against the worm,
// which then carries the load at any motor torque (five catalogue objects were held at the
// feather touch) and the bisection finds no boundary. Bisecting on the load with the worm on
// would not isolate the law either: the wedged contacts' normal forces are then set by the load
// and the worm, not by a squeeze the check knows.
// For the same reason the torque limit is continuous here (hand.torque_units_per_nm = 0): the
// puck's MT comes in 6.25 mN*m units (160 per N*m), and the lightest holding grasps are 2-30
// units, so bisecting in units knew each ratio only to 3-50 % (held and not held one unit apart).
#include <algorithm>
#include <cmath>

#include "checks.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

constexpr double kGravity = 9.81;
constexpr double kHoldS = 5.0;
// "Holds 5 s": lifted with the hand (it may have slid during the lift's acceleration, where it
// carries 5 % more than its weight) and still in the hand over the 5 s hold: an object whose
// contacts carry less than its weight slides on and falls, one that carries it stays (Coulomb's
// static condition; zero drift is the acceptance test, grasp-physics.md section 4).
constexpr double kHeldSlipMm = 0.5;
constexpr double kTolerance = 0.10;
// The bisection's lower end: a touch far below any holding squeeze of the catalogue's objects. An
// object held even there is not held by its squeeze (the check says so).
constexpr double kFeatherTorqueNm = 0.005;
// A back-drivable drive with a continuous torque limit (see the top): the motors alone set the
// squeeze, at the bisection's resolution rather than the puck's.
constexpr double kWormHoldingTorqueNm = 0.0;
constexpr double kTorqueUnitsPerNm = 0.0;

struct CoulombCase {
  std::string object;
  double mu = 0.5;
};

struct CoulombMeasurement {
  CoulombCase c;
  bool ever_holds = false;        // at the ceiling or, failing that, at the default torque
  bool holds_at_feather = false;  // even at kFeatherTorqueNm: the boundary is not resolved
  double ceiling_nm = 0.0;
  double holding_torque_nm = kNaN;  // lightest grasp torque that held
  HoldProbe at_holding;             // the probe at that torque
  HoldProbe at_default;             // at the scenario's own grasp torque
  HoldProbe at_ceiling;             // at the drive's ceiling
  double default_torque_nm = 0.0;
  int probes = 0;
  nlohmann::json trace = nlohmann::json::array();  // every probe: torque, held, slip, sum N
  double ratio() const {
    if (!ever_holds) return kNaN;
    return at_holding.contacts.capacity_n(at_holding.mu) / (at_holding.total_mass_kg * kGravity);
  }
};

bool holds(const HoldProbe& p) { return p.lifted && p.hold_slip_mm <= kHeldSlipMm; }

std::string hold_verdict(const HoldProbe& p) {
  if (!p.lifted) return "not lifted";
  return "moves " + fmt(p.hold_slip_mm, 2) + " mm in 5 s";
}

Overrides case_overrides(const CoulombCase& c, double torque_nm) {
  Overrides o = default_presentation(c.object);
  o.emplace_back("object.friction", fmt(c.mu, 4));
  o.emplace_back("hand.grasp_torque_nm", fmt(torque_nm, 6));
  o.emplace_back("hand.worm_holding_torque_nm", fmt(kWormHoldingTorqueNm, 1));
  o.emplace_back("hand.torque_units_per_nm", fmt(kTorqueUnitsPerNm, 1));
  return o;
}

CoulombMeasurement measure(const CoulombCase& c, int bisection_steps, const CheckContext& ctx) {
  CoulombMeasurement m;
  m.c = c;
  {
    const sim::Scenario s = load_goal_scenario("default", default_presentation(c.object));
    m.ceiling_nm = s.hand.max_torque_nm;
    m.default_torque_nm = s.hand.grasp_torque_nm;
  }
  auto probe = [&](double torque) {
    ++m.probes;
    HoldProbe p = hold_probe("default", case_overrides(c, torque), ctx, kHoldS);
    m.trace.push_back(
        {{"torque_nm", torque},
         {"held", holds(p)},
         {"lifted", p.lifted},
         {"slip_mm", p.slip_mm},
         {"hold_slip_mm", p.hold_slip_mm},
         {"normal_sum_n", p.contacts.normal_sum_n},
         {"capacity_ratio", p.contacts.capacity_n(p.mu) / (p.total_mass_kg * kGravity)}});
    return p;
  };
  m.at_default = probe(m.default_torque_nm);
  HoldProbe high = probe(m.ceiling_nm);
  m.at_ceiling = high;
  double top = m.ceiling_nm;
  if (!holds(high) && holds(m.at_default)) {  // not monotone (grip-monotone reports it)
    high = m.at_default;
    top = m.default_torque_nm;
  }
  m.ever_holds = holds(high);
  if (!m.ever_holds) return m;
  if (const HoldProbe feather = probe(kFeatherTorqueNm); holds(feather)) {
    m.holds_at_feather = true;
    m.holding_torque_nm = kFeatherTorqueNm;
    m.at_holding = feather;
    return m;
  }
  double lo = std::log(kFeatherTorqueNm);
  double hi = std::log(top);
  for (int i = 0; i < bisection_steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    HoldProbe p = probe(std::exp(mid));
    if (holds(p)) {
      hi = mid;
      high = p;
    } else {
      lo = mid;
    }
  }
  m.holding_torque_nm = std::exp(hi);
  m.at_holding = high;
  return m;
}

nlohmann::json probe_json(const HoldProbe& p) {
  const GraspContacts& g = p.contacts;
  const double weight = p.total_mass_kg * kGravity;
  nlohmann::json j = {{"lifted", p.lifted},
                      {"slip_mm", p.slip_mm},
                      {"hold_slip_mm", p.hold_slip_mm},
                      {"normal_sum_n", g.normal_sum_n},
                      {"palm_n", g.palm_n},
                      {"contact_points", g.points},
                      {"finger_normal_n", p.finger_normal_n},
                      {"drive_torque_nm", p.drive_torque_nm}};
  // The directions: mean cos(beta) and sin(beta) weighted by the normal forces.
  if (g.normal_sum_n > 0.0) {
    j["mean_cos_beta"] = g.capacity_per_mu_n / g.normal_sum_n;
    j["mean_sin_beta"] = g.capacity_normal_n / g.normal_sum_n;
    j["mu_crit_plain"] = weight / g.normal_sum_n;
    j["mu_crit_corrected"] =
        g.capacity_per_mu_n > 0.0 ? (weight - g.capacity_normal_n) / g.capacity_per_mu_n : kNaN;
  }
  return j;
}

}  // namespace

CheckResult check_coulomb(const CheckContext& ctx) {
  std::vector<std::string> objects;
  std::vector<double> mus = {0.3, 0.5, 0.8};
  int steps = 9;  // log range 0.005..3.75 N*m: 1.3 % resolution (7 steps: 5 %)
  if (ctx.full()) {
    objects = catalogue_objects();
  } else if (ctx.scope == Scope::Quick) {
    objects = {"tin", "soda-can", "wooden-block"};
    mus = {0.3, 0.8};
    steps = 7;
  } else {
    objects = {"tin"};
    mus = {0.5};
    steps = 4;
  }
  std::vector<CoulombCase> cases;
  for (const std::string& o : objects)
    for (double mu : mus) cases.push_back({o, mu});
  const auto measured =
      parallel_map<CoulombMeasurement>(ctx.jobs, cases.size(), [&](std::size_t i) {
        CoulombMeasurement m = measure(cases[i], steps, ctx);
        ctx.say(cases[i].object + " mu " + fmt(cases[i].mu, 2) + ": " + fmt(m.ratio(), 3) + " x (" +
                std::to_string(m.probes) + " probes)");
        return m;
      });

  CheckResult r;
  r.goal = 1.0;
  r.tolerance = kTolerance;
  r.goal_text =
      "1.00 +- 0.10 x (sum N at the lightest holding squeeze / m g / mu_eff), back-drivable drive, "
      "continuous torque";
  r.figure.kind = "points";
  r.figure.title = "Lightest holding squeeze vs Coulomb (direction-corrected)";
  r.figure.xlabel = "object";
  r.figure.ylabel = "sum N / (m g / mu_eff)";
  r.figure.categories = objects;
  r.figure.goal_band = {{1.0 - kTolerance, 1.0 + kTolerance}};
  for (double mu : mus) r.figure.series.push_back({"mu " + fmt(mu, 1), {}, {}, {}, {}});
  r.table_header = {"case",
                    "holding torque (N*m)",
                    "sum N (N)",
                    "m g / mu_eff (N)",
                    "ratio",
                    "mean cos beta",
                    "mu_crit at default torque (plain / corrected)"};
  double worst = 0.0;
  double worst_ratio = 1.0;
  std::string worst_case;
  bool any_never = false;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const CoulombMeasurement& m = measured[i];
    const std::string name = m.c.object + " mu " + fmt(m.c.mu, 2);
    const double ratio = m.ratio();
    nlohmann::json row = {{"object", m.c.object},
                          {"mu", m.c.mu},
                          {"ceiling_nm", m.ceiling_nm},
                          {"ever_holds", m.ever_holds},
                          {"probes", m.probes},
                          {"ratio", std::isfinite(ratio) ? nlohmann::json(ratio) : nullptr},
                          {"default_torque_nm", m.default_torque_nm},
                          {"at_default_torque", probe_json(m.at_default)},
                          {"at_ceiling", probe_json(m.at_ceiling)},
                          {"probes_trace", m.trace}};
    {
      const nlohmann::json d = probe_json(m.at_ceiling);
      const auto num = [](const nlohmann::json& j, const char* k) {
        return j.contains(k) && j[k].is_number() ? j[k].get<double>() : kNaN;
      };
      const GraspContacts& g = m.at_holding.contacts;
      const double needed = g.normal_sum_n * m.at_holding.total_mass_kg * kGravity /
                            std::max(1e-12, g.capacity_n(m.at_holding.mu));
      r.table_rows.push_back(
          {name, m.ever_holds ? fmt(m.holding_torque_nm, 3) : "never holds",
           m.ever_holds ? fmt(g.normal_sum_n, 2) : "-", m.ever_holds ? fmt(needed, 2) : "-",
           fmt(ratio, 2),
           m.ever_holds && g.normal_sum_n > 0 ? fmt(g.capacity_per_mu_n / g.normal_sum_n, 3) : "-",
           fmt(num(d, "mu_crit_plain"), 3) + " / " + fmt(num(d, "mu_crit_corrected"), 3)});
    }
    if (m.ever_holds) {
      row["holding_torque_nm"] = m.holding_torque_nm;
      row["at_holding_torque"] = probe_json(m.at_holding);
    }
    rows.push_back(row);
    const auto obj_index = std::find(objects.begin(), objects.end(), m.c.object) - objects.begin();
    const auto mu_index = std::find(mus.begin(), mus.end(), m.c.mu) - mus.begin();
    FigureSeries& s = r.figure.series[static_cast<std::size_t>(mu_index)];
    s.x.push_back(static_cast<double>(obj_index) + 0.1 * (static_cast<double>(mu_index) - 1.0));
    s.y.push_back(ratio);
    if (!m.ever_holds) {
      any_never = true;
      r.failures.push_back(name + ": never holds 5 s: at " + fmt(m.default_torque_nm, 2) + " N*m " +
                           hold_verdict(m.at_default) + ", at the drive's ceiling " +
                           fmt(m.ceiling_nm, 2) + " N*m " + hold_verdict(m.at_ceiling));
      continue;
    }
    const double error = std::abs(ratio - 1.0);
    if (m.holds_at_feather)
      r.failures.push_back(name + ": held even at the feather touch " + fmt(kFeatherTorqueNm, 3) +
                           " N*m (" + fmt(ratio, 2) + " x Coulomb there): not held by its squeeze");
    else if (error > kTolerance)
      r.failures.push_back(name + ": " + fmt(ratio, 2) + " x Coulomb (holds at " +
                           fmt(m.holding_torque_nm, 3) + " N*m with sum N " +
                           fmt(m.at_holding.contacts.normal_sum_n, 2) + " N, palm " +
                           fmt(m.at_holding.contacts.palm_n, 2) + " N)");
    if (error > worst) {
      worst = error;
      worst_ratio = ratio;
      worst_case = name;
    }
  }
  r.details = {{"cases", rows},
               {"hold_s", kHoldS},
               {"held_slip_mm", kHeldSlipMm},
               {"bisection_steps", steps},
               {"feather_torque_nm", kFeatherTorqueNm},
               {"worm_holding_torque_nm", kWormHoldingTorqueNm},
               {"torque_units_per_nm", kTorqueUnitsPerNm}};
  r.passed = r.failures.empty();
  const std::size_t failing = r.failures.size();
  const auto never = static_cast<std::size_t>(std::count_if(
      measured.begin(), measured.end(), [](const CoulombMeasurement& m) { return !m.ever_holds; }));
  // The headline is the worst case that holds; cases that never hold have no ratio (NaN).
  r.measured = any_never && worst_case.empty() ? kNaN : worst_ratio;
  r.measured_text = std::to_string(failing) + "/" + std::to_string(measured.size()) + " off";
  if (never > 0) r.measured_text += ", " + std::to_string(never) + " never hold";
  if (!worst_case.empty())
    r.measured_text += "; worst " + fmt(worst_ratio, 2) + " x (" + worst_case + ")";
  return r;
}

}  // namespace fingerbench::validate
