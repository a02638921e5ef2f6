// fingerbench plan: the geometric planner on its own. Closes the hand on a catalogue object to
// the nominal grasp, plans the object path and writes the finger trajectory CSV the core reads,
// and optionally the planned object poses and rolling contacts per waypoint.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/io/trajectory.hpp"
#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/sim/planner.hpp"

namespace fingerbench::cli {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// "x,y,z" -> a vector; anything else is a UsageError naming the option.
Eigen::Vector3d triple(const Args& args, std::string_view option) {
  const std::string text = args.get(option);
  std::istringstream in(text);
  Eigen::Vector3d v;
  char comma1 = 0;
  char comma2 = 0;
  if (!(in >> v.x() >> comma1 >> v.y() >> comma2 >> v.z()) || comma1 != ',' || comma2 != ',' ||
      !(in >> std::ws).eof() || !v.allFinite()) {
    throw UsageError(std::string(option) + ": expected three numbers X,Y,Z, got '" + text + "'");
  }
  return v;
}

std::vector<std::string> object_overrides(const Args& args) {
  std::vector<std::string> out;
  for (const std::string& s : args.all("--set")) {
    if (s.rfind("object.", 0) != 0) {
      throw UsageError("--set " + s + ": plan takes only object.KEY=VALUE overrides");
    }
    out.push_back(s);
  }
  return out;
}

sim::ObjectPath path_from(const Args& args, const sim::ObjectPath& default_path) {
  const bool translate = args.find("--translate").has_value();
  const bool rotate = args.find("--rotate-deg").has_value();
  if (args.find("--axis") && !rotate) throw UsageError("--axis needs --rotate-deg");
  sim::ObjectPath path = (translate || rotate) ? sim::ObjectPath{} : default_path;
  if (translate) path.translation_m = triple(args, "--translate");
  if (rotate) {
    path.rotation_rad = args.number("--rotate-deg") * kDegToRad;
    if (!args.find("--axis")) throw UsageError("--rotate-deg needs --axis X,Y,Z");
    path.rotation_axis = triple(args, "--axis");
  }
  path.max_step_m = args.number("--step-mm") / 1000.0;
  path.max_step_rad = args.number("--step-deg") * kDegToRad;
  path.steps = 0;
  if (args.find("--steps")) {
    const std::int64_t steps = args.integer("--steps");
    if (steps < 1 || steps > 1'000'000) throw UsageError("--steps must be 1..1000000");
    path.steps = static_cast<int>(steps);
  }
  return path;
}

// One row per waypoint: the solved object pose (position mm, orientation as a unit quaternion),
// then per finger the touching link, the contact's position along it, the contact point on the
// link (palm frame) and on the object (object frame), the signed distance and the planned slide
// from the previous waypoint.
std::string contacts_csv(const sim::Plan& plan) {
  std::ostringstream out;
  out << "step,object_x_mm,object_y_mm,object_z_mm,object_qw,object_qx,object_qy,object_qz";
  for (int f = 1; f <= 3; ++f) {
    const std::string F = "F" + std::to_string(f) + "_";
    out << ',' << F << "link," << F << "along_link_mm," << F << "palm_x_mm," << F << "palm_y_mm,"
        << F << "palm_z_mm," << F << "object_x_mm," << F << "object_y_mm," << F << "object_z_mm,"
        << F << "distance_mm," << F << "slide_mm";
  }
  out << '\n';
  char buf[64];
  auto cell = [&](double v, const char* format = ",%.6f") {
    std::snprintf(buf, sizeof buf, format, v);
    out << buf;
  };
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const sim::PlanWaypoint& w = plan.waypoints[i];
    out << i;
    const Eigen::Vector3d p = w.object_pose.translation() * 1e3;
    const Eigen::Quaterniond q(w.object_pose.linear());
    for (double v : {p.x(), p.y(), p.z()}) cell(v);
    for (double v : {q.w(), q.x(), q.y(), q.z()}) cell(v, ",%.9f");
    for (const sim::FingerContact& c : w.contacts) {
      out << ',' << (c.link == core::kinematics::Link::Distal ? "distal" : "proximal");
      cell(c.along_link_m * 1e3);
      for (double v : {c.on_link.x(), c.on_link.y(), c.on_link.z()}) cell(v * 1e3);
      for (double v : {c.on_object.x(), c.on_object.y(), c.on_object.z()}) cell(v * 1e3);
      cell(c.distance_m * 1e3);
      cell(c.slide_m * 1e3);
    }
    out << '\n';
  }
  return out.str();
}

void print_counts(const char* label, const core::MotorCounts& c) {
  std::printf("%s F1 %d, F2 %d, F3 %d, SPREAD %d counts\n", label, c[0], c[1], c[2], c[3]);
}

}  // namespace

int run_plan(int argc, char** argv) {
  ArgParser parser(
      "fingerbench plan",
      "Plan an in-hand motion of a grasped object with the geometric planner (FCL, nominal\n"
      "sizes, rigid bodies): close the hand on the object to the nominal grasp, move the\n"
      "object along the path in the palm frame, every contact rolling (the path's free pose\n"
      "components solved for it). Writes the finger trajectory CSV (F1,F2,F3,SPREAD; row 0 =\n"
      "the grasp).");
  parser.option("--object", "NAME", "catalogue object", Required::Yes);
  parser.repeated("--set", "object.KEY=VALUE", "override a field of the object");
  parser.option("--object-pose", "X,Y,Z",
                "object position in the palm frame, m [default: per object]");
  parser.option("--object-rpy-deg", "R,P,Y",
                "object orientation (roll, pitch, yaw about palm x, y, z) [default: per object]");
  parser.option("--spread-deg", "D", "spread angle [default: 60 for a sphere, else 0]");
  parser.option("--translate", "DX,DY,DZ", "object translation in the palm frame, m");
  parser.option("--rotate-deg", "A", "object rotation about --axis through its origin");
  parser.option("--axis", "X,Y,Z", "rotation axis in the palm frame");
  parser.option("--steps", "N", "number of steps [default: from --step-mm and --step-deg]");
  parser.option("--step-mm", "S", "largest translation step", std::string("1"));
  parser.option("--step-deg", "S", "largest rotation step", std::string("1"));
  parser.option("--squeeze-mm", "D", "keep the fingers this deep in the nominal surface",
                std::string("0"));
  parser.option("--max-slide-mm", "D",
                "a step that cannot roll with less sliding than this at every contact is "
                "infeasible",
                std::to_string(sim::PlannerOptions{}.max_slide_per_step_m * 1e3));
  parser.option("--bias-counts", "B", "error model: bias added to every step's increment",
                std::string("0"));
  parser.option("--noise-counts", "S", "error model: Gaussian std of every step's increment",
                std::string("0"));
  parser.option("--size-error", "F", "error model: planner believes the object is 1+F its size",
                std::string("0"));
  parser.option("--seed", "N", "seed of the error model's noise", std::string("0"));
  parser.flag("--truncate",
              "stop the trajectory before an infeasible step (joint limit, contact off its link, "
              "no rolling solution) instead of failing");
  parser.option("--out", "FILE", "trajectory CSV to write", Required::Yes);
  parser.option("--contacts", "FILE",
                "also write the solved object pose and each finger's rolling contact per "
                "waypoint (CSV)");
  parser.epilog(
      "Without --translate/--rotate-deg the object moves across the hand towards F1/F2 (-y)\n"
      "by 3/4 of what the fingers can follow. Bias and noise accumulate over the steps.\n\n"
      "example:\n  fingerbench plan --object tin --translate 0,-0.015,0 --steps 30 \\\n"
      "      --bias-counts -20 --out tin.csv");
  const Args args = parser.parse(argc, argv);

  const objects::ObjectSpec object =
      objects::load_object(args.get("--object"), object_overrides(args));
  sim::PlanSetup setup = sim::default_setup(object);
  if (args.find("--object-pose")) setup.object_pose.translation() = triple(args, "--object-pose");
  if (args.find("--object-rpy-deg")) {
    const Eigen::Vector3d rpy = triple(args, "--object-rpy-deg") * kDegToRad;
    setup.object_pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                     .matrix();
  }
  if (args.find("--spread-deg")) setup.spread_rad = args.number("--spread-deg") * kDegToRad;
  const sim::ObjectPath path = path_from(args, setup.path);

  sim::PlannerOptions options;
  options.squeeze_m = args.number("--squeeze-mm") / 1000.0;
  options.max_slide_per_step_m = args.number("--max-slide-mm") / 1000.0;
  options.on_unreachable =
      args.flag("--truncate") ? sim::UnreachablePolicy::Truncate : sim::UnreachablePolicy::Throw;
  sim::PlannerErrorModel errors;
  errors.bias_counts = args.number("--bias-counts");
  errors.noise_counts = args.number("--noise-counts");
  errors.size_error = args.number("--size-error");
  const std::int64_t seed = args.integer("--seed");
  if (seed < 0) throw UsageError("--seed must be >= 0");
  errors.seed = static_cast<std::uint64_t>(seed);

  const sim::Grasp grasp{sim::nominal_grasp(object, setup.object_pose, setup.spread_rad, options),
                         setup.object_pose};
  const sim::Plan plan = sim::plan_path(object, grasp, path, options, errors);
  io::write_trajectory(args.get("--out"), plan.trajectory());
  if (args.find("--contacts")) {
    const std::string file = args.get("--contacts");
    std::ofstream out(file);
    out << contacts_csv(plan);
    if (!out) throw std::runtime_error("plan: cannot write " + file);
  }

  const Eigen::Vector3d p = setup.object_pose.translation();
  std::printf("plan %s: object at %.4f, %.4f, %.4f m (palm), spread %.1f deg\n",
              object.name.c_str(), p.x(), p.y(), p.z(), setup.spread_rad / kDegToRad);
  print_counts("  grasp:", grasp.counts);
  print_counts("  final:", plan.waypoints.back().counts);
  const double waypoints = static_cast<double>(plan.waypoints.size());
  std::printf("  %zu waypoints (%d steps planned)%s\n", plan.waypoints.size(), plan.planned_steps,
              plan.truncated ? ", TRUNCATED" : "");
  if (plan.truncated) std::printf("  %s\n", plan.truncation.c_str());
  std::printf("  planned sliding: at most %.4f mm per step\n", plan.max_slide_m * 1e3);
  std::printf("  distance queries: %llu (%.1f per waypoint), %.3f ms (%.1f us per waypoint)\n",
              static_cast<unsigned long long>(plan.fcl_queries),
              static_cast<double>(plan.fcl_queries) / waypoints, plan.fcl_wall_s * 1e3,
              plan.fcl_wall_s / waypoints * 1e6);
  std::printf("  wrote %s\n", args.get("--out").c_str());
  if (args.find("--contacts")) std::printf("  wrote %s\n", args.get("--contacts").c_str());
  return 0;
}

}  // namespace fingerbench::cli
