// fingerbench run: one trial of a scenario in simulation, written to a folder (series.csv,
// summary.json, figure.png). Nothing is written unless the whole trial succeeded.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/io/files.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::cli {
namespace {

std::pair<std::string, std::string> split_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set " + text + ": expected KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string series_csv(const sim::TrialResult& r) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "time_s,phase,F1,F2,F3,SPREAD,p1_kpa,p2_kpa,p3_kpa,x_m,y_m,z_m,qw,qx,qy,qz,"
         "target1,target2,target3,prox1_n,prox2_n,prox3_n,dist1_n,dist2_n,dist3_n,tau1_nm,tau2_nm,"
         "tau3_nm,events\n";
  std::size_t e = 0;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    const sim::SeriesSample& s = r.series[i];
    const double until = i + 1 < r.series.size() ? r.series[i + 1].time_s : 1e300;
    out << s.time_s << ',' << s.phase;
    for (auto c : s.counts) out << ',' << c;
    for (double p : s.max_pressure_kpa) out << ',' << p;
    for (double v : s.object_pose) out << ',' << v;
    for (std::size_t f = 0; f < 3; ++f) out << ',' << s.target_counts[f];
    for (double v : s.proximal_force_n) out << ',' << v;
    for (double v : s.distal_force_n) out << ',' << v;
    for (double v : s.torque_limit_nm) out << ',' << v;
    out << ',';
    // Events in [t_i, t_{i+1}), "action:reason:finger" separated by ';' (no advance/accept noise).
    bool first = true;
    while (e < r.events.size() && r.events[e].time_s < until) {
      const core::Event& ev = r.events[e++];
      if (ev.action == core::Action::Advance || ev.action == core::Action::Accept ||
          ev.action == core::Action::Skip)
        continue;
      out << (first ? "" : ";") << core::to_string(ev.action) << ':' << core::to_string(ev.reason)
          << ':' << ev.finger;
      first = false;
    }
    out << '\n';
  }
  return out.str();
}

std::filesystem::path figure_script() {
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0')
    return std::filesystem::path(env) / "results/plots/figure6.py";
  return std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "results/plots/figure6.py";
}

}  // namespace

int run_run(int argc, char** argv) {
  ArgParser p("fingerbench run", "Run one trial of a scenario in simulation.");
  p.option("--scenario", "NAME", "scenario name (scenarios/NAME.yaml) or path");
  p.option("--object", "NAME", "catalogue object (uses the 'default' scenario)");
  p.option("--policy", "NAME", "policy (open-loop, paper, paper-no-change, ...)");
  p.repeated("--set", "KEY=VALUE", "override a scenario value, e.g. object.mass=0.35");
  p.option("--seed", "N", "seed of the sensor noise and planner errors", "0");
  p.option("--out", "DIR", "output folder", Required::Yes);
  p.flag("--no-figure", "do not plot figure.png");
  p.epilog("Writes DIR/series.csv, DIR/summary.json and DIR/figure.png.\n");
  const Args args = p.parse(argc, argv);
  const auto scenario = args.find("--scenario");
  const auto object = args.find("--object");
  if (scenario.has_value() == object.has_value())
    throw UsageError("fingerbench run: give exactly one of --scenario or --object");

  sim::TrialRequest request;
  request.scenario = scenario ? *scenario : "default";
  if (object) request.overrides.emplace_back("object", *object);
  if (const auto policy = args.find("--policy")) request.overrides.emplace_back("policy", *policy);
  for (const std::string& s : args.all("--set")) request.overrides.push_back(split_override(s));
  const std::int64_t seed = args.integer("--seed");
  if (seed < 0) throw UsageError("--seed must be >= 0");
  request.seed = static_cast<std::uint64_t>(seed);
  request.record_series = true;

  const sim::TrialResult result = sim::run_trial(request);
  const std::filesystem::path out = args.get("--out");
  std::filesystem::create_directories(out);
  io::write_text_file_atomically(out / "series.csv", series_csv(result));
  io::write_text_file_atomically(out / "summary.json", sim::summary_json(result).dump(2) + "\n");
  std::cout << result.scenario << ": " << sim::to_string(result.outcome);
  if (result.stop_finger != 0) std::cout << " (F" << result.stop_finger << ")";
  std::cout << "  sim " << result.sim_time_s << " s in " << result.wall_time_s << " s wall ("
            << result.sim_time_s / result.wall_time_s << "x real time)\n"
            << "  wall: Bullet stepping " << result.physics_wall_s << " s, tactile "
            << result.tactile_wall_s << " s, planner " << result.planner_wall_s << " s, rest "
            << result.wall_time_s - result.physics_wall_s - result.tactile_wall_s -
                   result.planner_wall_s
            << " s; framework/Bullet = "
            << (result.wall_time_s - result.physics_wall_s) / result.physics_wall_s << "\n";
  if (!args.flag("--no-figure")) {
    const std::string cmd =
        "/usr/bin/python3 '" + figure_script().string() + "' '" + out.string() + "' > /dev/null";
    if (std::system(cmd.c_str()) != 0)
      std::cerr << "fingerbench run: warning: figure.png not written (python3-matplotlib?)\n";
  }
  return 0;
}

}  // namespace fingerbench::cli
