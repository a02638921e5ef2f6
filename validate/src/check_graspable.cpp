// graspable: every catalogue object, in its default presentation at mu 0.5, is lifted and held
// 20 s with no in-hand motion, touched by every finger the plan uses. The grasp is the scenario's
// own (closing with its grasp torque, then retargeted to its stall): what every trial starts from.
// Goal: all objects pass. No in-hand motion: the object moves less than 1 mm and turns less than
// 1 deg relative to the palm over the 20 s (a grasp that holds does not creep: grasp-physics.md
// section 4, "zero drift is the right acceptance test"), and followed the lift within 2 mm.
#include "checks.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

constexpr double kHoldS = 20.0;
constexpr double kMu = 0.5;
constexpr double kMaxHoldMotionMm = 1.0;
constexpr double kMaxHoldRotationDeg = 1.0;
constexpr double kMaxLiftSlipMm = 2.0;

// Why an object is not graspable, "" when it is.
std::string verdict(const HoldProbe& p) {
  if (!p.lifted) return "not lifted (left behind or dropped)";
  std::string why;
  auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (p.slip_mm > kMaxLiftSlipMm) add("lags the palm by " + fmt(p.slip_mm, 1) + " mm");
  if (p.hold_slip_mm > kMaxHoldMotionMm) add("moves " + fmt(p.hold_slip_mm, 2) + " mm in hand");
  if (p.hold_rotation_deg > kMaxHoldRotationDeg)
    add("turns " + fmt(p.hold_rotation_deg, 2) + " deg in hand");
  for (std::size_t f = 0; f < 3; ++f)
    if (!p.touching[f]) add("F" + std::to_string(f + 1) + " does not touch it");
  return why;
}

}  // namespace

CheckResult check_graspable(const CheckContext& ctx) {
  std::vector<std::string> objects = catalogue_objects();
  double hold_s = kHoldS;
  if (ctx.scope == Scope::Quick) hold_s = 10.0;
  if (ctx.tiny()) {
    objects = {"tin"};
    hold_s = 2.0;
  }
  const auto probes = parallel_map<HoldProbe>(ctx.jobs, objects.size(), [&](std::size_t i) {
    Overrides o = default_presentation(objects[i]);
    o.emplace_back("object.friction", fmt(kMu, 2));
    HoldProbe p = hold_probe("default", o, ctx, hold_s);
    ctx.say(objects[i] + ": " + (verdict(p).empty() ? "held" : verdict(p)));
    return p;
  });
  CheckResult r;
  r.goal = static_cast<double>(objects.size());
  r.tolerance = 0.0;
  r.goal_text = "all " + std::to_string(objects.size()) + " held " + fmt(hold_s, 0) +
                " s, < 1 mm / 1 deg in hand, 3 fingers";
  r.figure.kind = "bars";
  r.figure.title = "In-hand motion over the hold (mu 0.5, default presentation)";
  r.figure.xlabel = "object";
  r.figure.ylabel = "motion relative to the palm (mm)";
  r.figure.categories = objects;
  r.figure.goal_band = {{0.0, kMaxHoldMotionMm}};
  r.figure.log_y = true;
  FigureSeries motion{"in-hand motion (mm, 10 = not lifted)", {}, {}, {}, {}};
  nlohmann::json rows = nlohmann::json::array();
  int held = 0;
  r.table_header = {"object",
                    "lifted",
                    "lags the lift (mm)",
                    "in-hand motion (mm)",
                    "in-hand rotation (deg)",
                    "fingers touching",
                    "verdict"};
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const HoldProbe& p = probes[i];
    const std::string why = verdict(p);
    std::string touching;
    for (std::size_t f = 0; f < 3; ++f)
      if (p.touching[f]) touching += (touching.empty() ? "F" : " F") + std::to_string(f + 1);
    r.table_rows.push_back({objects[i], p.lifted ? "yes" : "no", fmt(p.slip_mm, 2),
                            fmt(p.hold_slip_mm, 3), fmt(p.hold_rotation_deg, 3),
                            touching.empty() ? "none" : touching, why.empty() ? "held" : why});
    if (why.empty())
      ++held;
    else
      r.failures.push_back(objects[i] + ": " + why);
    motion.x.push_back(static_cast<double>(i));
    motion.y.push_back(p.lifted ? std::max(p.hold_slip_mm, 1e-3) : 10.0);
    rows.push_back({{"object", objects[i]},
                    {"lifted", p.lifted},
                    {"lift_slip_mm", p.slip_mm},
                    {"hold_motion_mm", p.hold_slip_mm},
                    {"hold_rotation_deg", p.hold_rotation_deg},
                    {"touching", p.touching},
                    {"finger_normal_n", p.finger_normal_n},
                    {"passed", why.empty()}});
  }
  r.figure.series.push_back(motion);
  r.details = {{"objects", rows}, {"hold_s", hold_s}, {"mu", kMu}};
  r.measured = held;
  r.measured_text = std::to_string(held) + " of " + std::to_string(objects.size()) + " held";
  r.passed = r.failures.empty();
  return r;
}

}  // namespace fingerbench::validate
