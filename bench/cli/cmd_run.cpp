// fingerbench run: one trial of a scenario in simulation, written to a folder (series.csv,
// summary.json, figure.png). Nothing is written unless the whole trial succeeded.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "data_dir.hpp"
#include "fingerbench/bench/replay_page.hpp"
#include "fingerbench/bench/subprocess.hpp"
#include "fingerbench/bench/trial_folder.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::cli {
namespace {

std::pair<std::string, std::string> split_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set " + text + ": expected KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace

int run_run(int argc, char** argv) {
  ArgParser p("fingerbench run",
              "Run one trial of a scenario in simulation. Exactly one of --scenario and --object\n"
              "is required.");
  p.option("--scenario", "NAME", "scenario name (fingerbench list scenarios) or a .yaml path");
  p.option("--object", "NAME", "catalogue object, run in the 'default' scenario");
  p.option("--policy", "NAME", "policy, one of those below [default: the scenario's]");
  p.repeated("--set", "KEY=VALUE",
             "override a scenario value, e.g. object.mass=0.35 (fingerbench list keys)");
  p.option("--seed", "N", "seed of the sensor noise and planner errors", "0");
  p.option("--out", "DIR", "output folder", Required::Yes);
  p.flag("--no-figure", "do not plot figure.png");
  p.flag("--no-replay", "do not record replay.bin (the 3-D replay)");
  p.flag("--view", "also write DIR/replay.html, the 3-D replay page (fingerbench view)");
  std::string policies = "policies:\n";
  std::size_t width = 0;
  for (const core::PolicyInfo& info : core::policy_catalogue())
    width = std::max(width, info.name.size());
  for (const core::PolicyInfo& info : core::policy_catalogue())
    policies += "  " + std::string(info.name) + std::string(width + 2 - info.name.size(), ' ') +
                std::string(info.summary) + "\n";
  p.epilog(policies +
           "\nWrites DIR/series.csv, DIR/summary.json (with the git revision fingerbench was\n"
           "built from), DIR/replay.bin and DIR/figure.png (and DIR/replay.html with --view).\n\n" +
           data_dir_help());
  const Args args = p.parse(argc, argv);
  const auto scenario = args.find("--scenario");
  const auto object = args.find("--object");
  if (scenario.has_value() == object.has_value())
    throw UsageError("fingerbench run: exactly one of --scenario and --object is required");

  sim::TrialRequest request;
  request.scenario = scenario ? *scenario : "default";
  if (object) request.overrides.emplace_back("object", *object);
  if (const auto policy = args.find("--policy")) request.overrides.emplace_back("policy", *policy);
  for (const std::string& s : args.all("--set")) request.overrides.push_back(split_override(s));
  const std::int64_t seed = args.integer("--seed");
  if (seed < 0) throw UsageError("--seed must be >= 0");
  request.seed = static_cast<std::uint64_t>(seed);
  request.record_series = true;
  request.record_replay = !args.flag("--no-replay");
  if (args.flag("--view") && !request.record_replay)
    throw UsageError("fingerbench run: --view needs the replay (drop --no-replay)");

  const sim::TrialResult result = sim::run_trial(request);
  const std::filesystem::path out = args.get("--out");
  bench::write_trial_folder(out, result);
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
    if (bench::run_program(
            {"/usr/bin/python3", bench::default_figure6_script().string(), out.string()}) != 0)
      std::cerr << "fingerbench run: warning: figure.png not written (python3-matplotlib?)\n";
  }
  if (args.flag("--view"))
    std::cout << "  replay page: " << bench::write_replay_page(out).string() << "\n";
  return 0;
}

}  // namespace fingerbench::cli
