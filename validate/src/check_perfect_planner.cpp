// perfect-planner: with a perfect plan the grasp holds (design.md; the paper's planner runs fine
// in simulation, PAPER:67). Two parts:
//  * physics: zero planner error and zero sensor noise, open loop (no readjustment) completes the
//    default path of every catalogue object at mu 0.5 and 0.8 with slip <= 2 mm;
//  * the plan alone (FCL, no physics): each finger's contact moves with the object, rolling
//    allowed. Rolling without slip means zero relative tangential velocity at the contact
//    (grasp-physics.md section 1.2), so per step the check moves the contact point p as a
//    material point of the link (L_b L_a^-1 p) and as one of the object (O_b O_a^-1 p): the
//    tangential part of the difference is the sliding the plan demands (pure rolling leaves only
//    second-order terms). Goal: <= 0.5 mm per step.
#include <algorithm>
#include <cmath>

#include "checks.hpp"
#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/sim/planner.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

namespace kin = core::kinematics;

constexpr double kMaxSlipMm = 2.0;
constexpr double kMaxSlideMm = 0.5;

struct PlanSliding {
  double max_slide_mm = 0.0;
  int worst_step = 0;
  int worst_finger = 0;
  int steps = 0;
  bool truncated = false;
  std::string truncation;
  std::string error;
};

// The contact point of finger f at a waypoint: on the touching link's pad face (+y), at the
// planner's contact position along the link, in the palm frame.
Eigen::Vector3d contact_in_palm(const kin::HandGeometry& g, const sim::PlanWaypoint& w, int f) {
  const sim::FingerContact& c = w.contacts[static_cast<std::size_t>(f - 1)];
  const double half_thickness =
      0.5 * (c.link == kin::Link::Proximal ? g.proximal_thickness_m : g.distal_thickness_m);
  return kin::link_pose(g, f, c.link, kin::joint_angles(w.counts)) *
         Eigen::Vector3d(c.along_link_m, half_thickness, 0.0);
}

PlanSliding plan_sliding(const std::string& object_name) {
  PlanSliding out;
  try {
    const objects::ObjectSpec object = objects::load_object(object_name);
    const kin::HandGeometry hand{};
    const sim::PlanSetup setup = sim::default_setup(object, hand, 0.0);
    sim::PlannerOptions options;
    options.hand = hand;
    options.on_unreachable = sim::UnreachablePolicy::Truncate;
    sim::Grasp grasp;
    grasp.counts = sim::nominal_grasp(object, setup.object_pose, setup.spread_rad, options);
    grasp.object_pose = setup.object_pose;
    const sim::Plan plan = sim::plan_path(object, grasp, setup.path, options);
    out.steps = plan.planned_steps;
    out.truncated = plan.truncated;
    out.truncation = plan.truncation;
    for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
      const sim::PlanWaypoint& a = plan.waypoints[i - 1];
      const sim::PlanWaypoint& b = plan.waypoints[i];
      for (int f = 1; f <= 3; ++f) {
        const auto k = static_cast<std::size_t>(f - 1);
        if (a.contacts[k].link != b.contacts[k].link) continue;  // a primitive change
        const kin::Link link = a.contacts[k].link;
        const Eigen::Isometry3d la = kin::link_pose(hand, f, link, kin::joint_angles(a.counts));
        const Eigen::Isometry3d lb = kin::link_pose(hand, f, link, kin::joint_angles(b.counts));
        const Eigen::Vector3d p = contact_in_palm(hand, a, f);
        const Eigen::Vector3d as_link = lb * (la.inverse() * p);
        const Eigen::Vector3d as_object = b.object_pose * (a.object_pose.inverse() * p);
        const Eigen::Vector3d normal = la.linear().col(1);  // the pad face's normal
        Eigen::Vector3d relative = as_link - as_object;
        relative -= relative.dot(normal) * normal;
        const double slide_mm = 1e3 * relative.norm();
        if (slide_mm > out.max_slide_mm) {
          out.max_slide_mm = slide_mm;
          out.worst_step = static_cast<int>(i);
          out.worst_finger = f;
        }
      }
    }
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace

CheckResult check_perfect_planner(const CheckContext& ctx) {
  std::vector<std::string> objects = catalogue_objects();
  std::vector<double> mus = {0.5, 0.8};
  if (ctx.scope == Scope::Quick) objects = {"tin", "soda-can", "plastic-ball"};
  if (ctx.tiny()) {
    objects = {"tin"};
    mus = {0.5};
  }
  struct Case {
    std::size_t object;
    double mu;
  };
  std::vector<Case> cases;
  for (std::size_t o = 0; o < objects.size(); ++o)
    for (double mu : mus) cases.push_back({o, mu});
  const auto trials = parallel_map<sim::TrialResult>(ctx.jobs, cases.size(), [&](std::size_t i) {
    Overrides ov = default_presentation(objects[cases[i].object]);
    ov.insert(ov.end(), {{"object.friction", fmt(cases[i].mu, 2)},
                         {"policy", "open-loop"},
                         {"planner.bias_counts", "0"},
                         {"planner.noise_counts", "0"},
                         {"planner.size_error", "0"},
                         {"sensor.noise_std_kpa", "0"},
                         {"sensor.drift_kpa_per_sqrt_s", "0"}});
    if (ctx.tiny()) ov.emplace_back("path.steps", "60");
    sim::TrialResult t = sim::run_trial(make_request("default", ov, ctx));
    ctx.say(objects[cases[i].object] + " mu " + fmt(cases[i].mu, 1) + ": " +
            sim::to_string(t.outcome) + ", slip " + fmt(t.metrics.slip_mm, 1) + " mm");
    return t;
  });
  const auto sliding = parallel_map<PlanSliding>(
      ctx.jobs, objects.size(), [&](std::size_t i) { return plan_sliding(objects[i]); });

  CheckResult r;
  r.goal = 0.0;
  r.tolerance = 0.0;
  r.goal_text = "open loop completes, slip <= 2 mm; plan slides <= 0.5 mm/step";
  r.figure.kind = "bars";
  r.figure.title = "Perfect planner: open-loop slip (physics) and planned sliding";
  r.figure.xlabel = "object";
  r.figure.ylabel = "mm";
  r.figure.categories = objects;
  r.figure.log_y = true;
  r.figure.goal_band = {{0.0, kMaxSlideMm}};
  std::vector<FigureSeries> slip_series;
  for (double mu : mus)
    slip_series.push_back({"open-loop slip, mu " + fmt(mu, 1) + " (mm)", {}, {}, {}, {}});
  FigureSeries slide{"planned sliding, max per step (mm)", {}, {}, {}, {}};
  nlohmann::json trial_rows = nlohmann::json::array();
  int failing_trials = 0;
  r.table_header = {"case",
                    "outcome",
                    "planned steps executed",
                    "slip (mm)",
                    "min pressure F1/F2/F3 (kPa)",
                    "friction-cone use at the task's start F1/F2/F3",
                    "planned sliding (max mm/step)"};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const sim::TrialResult& t = trials[i];
    const std::string name = objects[cases[i].object] + " mu " + fmt(cases[i].mu, 1);
    const bool ok = t.outcome == sim::TrialOutcome::Completed && t.metrics.slip_mm <= kMaxSlipMm;
    if (!ok) {
      ++failing_trials;
      r.failures.push_back(name + ": " + sim::to_string(t.outcome) + " after " +
                           std::to_string(t.params["plan"]["waypoints_executed"].get<int>()) +
                           " of " + std::to_string(t.params["plan"]["planned_steps"].get<int>()) +
                           " planned steps, slip " + fmt(t.metrics.slip_mm, 1) + " mm");
    }
    const auto m =
        static_cast<std::size_t>(std::find(mus.begin(), mus.end(), cases[i].mu) - mus.begin());
    slip_series[m].x.push_back(static_cast<double>(cases[i].object));
    slip_series[m].y.push_back(std::max(t.metrics.slip_mm, 1e-3));
    trial_rows.push_back({{"object", objects[cases[i].object]},
                          {"mu", cases[i].mu},
                          {"outcome", sim::to_string(t.outcome)},
                          {"slip_mm", t.metrics.slip_mm},
                          {"goal_error_mm", t.metrics.goal_error_mm},
                          {"plan", t.params["plan"]},
                          {"min_pressure_kpa", t.metrics.min_pressure_kpa},
                          {"cone_use_at_start", t.metrics.cone_use_at_start}});
  }
  nlohmann::json plan_rows = nlohmann::json::array();
  double worst_slide = 0.0;
  int failing_plans = 0;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const PlanSliding& p = sliding[o];
    slide.x.push_back(static_cast<double>(o));
    slide.y.push_back(std::max(p.max_slide_mm, 1e-3));
    worst_slide = std::max(worst_slide, p.max_slide_mm);
    if (!p.error.empty()) {
      ++failing_plans;
      r.failures.push_back(objects[o] + " plan: " + p.error);
    } else if (p.max_slide_mm > kMaxSlideMm) {
      ++failing_plans;
      r.failures.push_back(objects[o] + " plan: F" + std::to_string(p.worst_finger) +
                           "'s contact slides " + fmt(p.max_slide_mm, 2) +
                           " mm over the object at step " + std::to_string(p.worst_step));
    }
    plan_rows.push_back({{"object", objects[o]},
                         {"max_slide_mm", p.max_slide_mm},
                         {"worst_step", p.worst_step},
                         {"worst_finger", p.worst_finger},
                         {"planned_steps", p.steps},
                         {"truncated", p.truncated},
                         {"truncation", p.truncation},
                         {"error", p.error}});
  }
  // One row per trial; the plan's sliding is its object's (the same plan at both frictions).
  const auto three = [](const core::FingerValues& v, int digits) {
    return fmt(v[0], digits) + " / " + fmt(v[1], digits) + " / " + fmt(v[2], digits);
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const sim::TrialResult& t = trials[i];
    const nlohmann::json& plan = t.params["plan"];
    const PlanSliding& p = sliding[cases[i].object];
    r.table_rows.push_back({objects[cases[i].object] + " mu " + fmt(cases[i].mu, 1),
                            sim::to_string(t.outcome),
                            std::to_string(plan["waypoints_executed"].get<int>()) + " of " +
                                std::to_string(plan["planned_steps"].get<int>()),
                            fmt(t.metrics.slip_mm, 1), three(t.metrics.min_pressure_kpa, 1),
                            three(t.metrics.cone_use_at_start, 2),
                            p.error.empty() ? fmt(p.max_slide_mm, 3) : "error: " + p.error});
  }
  for (FigureSeries& s : slip_series) r.figure.series.push_back(s);
  r.figure.series.push_back(slide);
  r.details = {{"trials", trial_rows},
               {"plans", plan_rows},
               {"max_slip_mm", kMaxSlipMm},
               {"max_slide_mm_per_step", kMaxSlideMm}};
  r.measured = failing_trials + failing_plans;
  r.measured_text = std::to_string(cases.size() - static_cast<std::size_t>(failing_trials)) + "/" +
                    std::to_string(cases.size()) + " trials hold; plan slides up to " +
                    fmt(worst_slide, 2) + " mm/step";
  r.passed = r.failures.empty();
  return r;
}

}  // namespace fingerbench::validate
