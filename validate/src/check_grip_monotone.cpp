// grip-monotone: the grasp torque is the squeeze (a puck in position mode is a PID whose output
// is clamped at MT: design.md, grasp-physics.md section 2). Per object (default presentation,
// mu 0.5), hold-only trials at grasp torques from the scenario's default to the drive's ceiling:
//  * raising the torque never holds worse: an object held at one torque is held at every higher
//    one, and its slip does not grow by more than 0.5 mm;
//  * once a finger is blocked on the object, the torque its drive applies at the proximal joint
//    equals the limit within 5 %. Above the TorqueSwitch's breakaway torque the proximal gear
//    slips on its worm shaft and the proximal is pressed with the breakaway torque while the
//    distal closes on (barrett-hand.md section 1.2): a finger that broke away is held to the
//    breakaway torque instead, and breaking away with a limit below it is a failure.
// measured: the worst |drive torque / expected - 1| over blocked fingers (goal 0, tolerance
// 0.05).
#include <algorithm>
#include <cmath>

#include "checks.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

constexpr double kMu = 0.5;
constexpr double kHoldS = 3.0;
constexpr double kTorqueTolerance = 0.05;
constexpr double kSlipSlackMm = 0.5;
constexpr double kHeldSlipMm = 2.0;

std::vector<double> torque_levels(double from, double to, int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i)
    t.push_back(from * std::pow(to / from, static_cast<double>(i) / std::max(1, n - 1)));
  return t;
}

}  // namespace

CheckResult check_grip_monotone(const CheckContext& ctx) {
  std::vector<std::string> objects = catalogue_objects();
  int levels = 6;
  if (ctx.scope == Scope::Quick) {
    objects = {"tin", "soda-can", "wooden-block"};
    levels = 4;
  } else if (ctx.tiny()) {
    objects = {"tin"};
    levels = 2;
  }
  const sim::Scenario base = load_goal_scenario("default", default_presentation("tin"));
  const double breakaway_nm = base.hand.breakaway_torque_nm;
  const std::vector<double> torques =
      torque_levels(base.hand.grasp_torque_nm, base.hand.max_torque_nm, levels);

  struct Case {
    std::size_t object, level;
  };
  std::vector<Case> cases;
  for (std::size_t o = 0; o < objects.size(); ++o)
    for (std::size_t l = 0; l < torques.size(); ++l) cases.push_back({o, l});
  const auto probes = parallel_map<HoldProbe>(ctx.jobs, cases.size(), [&](std::size_t i) {
    Overrides ov = default_presentation(objects[cases[i].object]);
    ov.emplace_back("object.friction", fmt(kMu, 2));
    ov.emplace_back("hand.grasp_torque_nm", fmt(torques[cases[i].level], 6));
    return hold_probe("default", ov, ctx, kHoldS);
  });

  CheckResult r;
  r.goal = 0.0;
  r.tolerance = kTorqueTolerance;
  r.goal_text =
      "drive torque = limit (breakaway torque once slipped) +- 5 % when blocked; "
      "never holds worse";
  r.figure.kind = "lines";
  r.figure.title = "Blocked fingers' drive torque over the torque limit";
  r.figure.xlabel = "grasp torque limit (N*m)";
  r.figure.ylabel = "mean drive torque / expected";
  r.figure.goal_band = {{1.0 - kTorqueTolerance, 1.0 + kTorqueTolerance}};
  r.table_header = {"case", "held", "slip (mm)", "sum N (N)",
                    "drive / limit F1, F2, F3 (b: broken away)"};
  double worst = 0.0;
  std::string worst_case;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t o = 0; o < objects.size(); ++o) {
    FigureSeries s{objects[o], {}, {}, {}, {}};
    bool held_before = false;
    double slip_before = 0.0;
    bool ever_blocked = false;
    for (std::size_t l = 0; l < torques.size(); ++l) {
      const HoldProbe& p = probes[o * torques.size() + l];
      const double limit = torques[l];
      const std::string name = objects[o] + " at " + fmt(limit, 2) + " N*m";
      double ratio_sum = 0.0;
      int blocked = 0;
      for (std::size_t f = 0; f < 3; ++f) {
        if (!p.touching[f] || p.finger_normal_n[f] <= 0.0) continue;
        const double applied = p.torque_limit_nm[f];
        if (p.broken_away[f] && applied < breakaway_nm)
          r.failures.push_back(name + ": F" + std::to_string(f + 1) +
                               " broke away with a limit of " + fmt(applied, 3) +
                               " N*m, below the breakaway torque " + fmt(breakaway_nm, 3));
        const double expected = p.broken_away[f] ? std::min(applied, breakaway_nm) : applied;
        const double ratio = p.drive_torque_nm[f] / expected;
        ratio_sum += ratio;
        ++blocked;
        const double off = std::abs(ratio - 1.0);
        if (off > worst) {
          worst = off;
          worst_case = name + " F" + std::to_string(f + 1);
        }
        if (off > kTorqueTolerance)
          r.failures.push_back(name + ": F" + std::to_string(f + 1) + " drive " +
                               fmt(p.drive_torque_nm[f], 3) + " N*m against " +
                               (p.broken_away[f] ? "its breakaway torque " : "a limit of ") +
                               fmt(expected, 3) + " (" + fmt(100.0 * (ratio - 1.0), 0) + " %)");
      }
      const bool held = p.lifted && p.slip_mm <= kHeldSlipMm;
      if (l > 0 && held_before && !held)
        r.failures.push_back(name + ": not held, though held at the lower torque");
      if (l > 0 && held_before && held && p.slip_mm > slip_before + kSlipSlackMm)
        r.failures.push_back(name + ": slips " + fmt(p.slip_mm, 2) + " mm, more than " +
                             fmt(slip_before, 2) + " mm at the lower torque");
      held_before = held;
      slip_before = p.slip_mm;
      std::string ratios;
      for (std::size_t f = 0; f < 3; ++f)
        ratios +=
            (f ? ", " : "") + (p.touching[f] ? fmt(p.drive_torque_nm[f] / p.torque_limit_nm[f], 2) +
                                                   (p.broken_away[f] ? " b" : "")
                                             : std::string("-"));
      r.table_rows.push_back(
          {name, held ? "yes" : "no", fmt(p.slip_mm, 2), fmt(p.contacts.normal_sum_n, 2), ratios});
      if (blocked > 0) {
        ever_blocked = true;
        s.x.push_back(limit);
        s.y.push_back(ratio_sum / blocked);
      }
      rows.push_back({{"object", objects[o]},
                      {"torque_limit_nm", limit},
                      {"held", held},
                      {"slip_mm", p.slip_mm},
                      {"normal_sum_n", p.contacts.normal_sum_n},
                      {"drive_torque_nm", p.drive_torque_nm},
                      {"applied_limit_nm", p.torque_limit_nm},
                      {"broken_away", p.broken_away},
                      {"touching", p.touching}});
    }
    if (!ever_blocked)
      r.failures.push_back(objects[o] + ": no finger is blocked on it at any torque (not grasped)");
    r.figure.series.push_back(s);
  }
  r.details = {{"cases", rows},
               {"mu", kMu},
               {"hold_s", kHoldS},
               {"torques_nm", torques},
               {"breakaway_torque_nm", breakaway_nm}};
  r.measured = worst;
  r.measured_text = "drive torque off its goal by up to " + fmt(100.0 * worst, 0) + " %" +
                    (worst_case.empty() ? "" : " (" + worst_case + ")") + ", " +
                    std::to_string(r.failures.size()) + " failing";
  r.passed = r.failures.empty();
  return r;
}

}  // namespace fingerbench::validate
