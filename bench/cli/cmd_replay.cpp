// fingerbench replay: feeds a recorded tactile log through a policy and prints every decision it
// takes and the outcome: the decisions a live run would have taken on the same pressures.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/io/files.hpp"
#include "fingerbench/io/replay.hpp"
#include "fingerbench/io/tactile_log.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/io/trajectory.hpp"
#include "replay_output.hpp"

namespace fingerbench::cli {

int run_replay(int argc, char** argv) {
  ArgParser parser(
      "fingerbench replay",
      "Feed a recorded tactile log through a policy and print every decision it takes\n"
      "and the outcome. The first frame is the initial grasp; each further frame is one\n"
      "tick of the 30 Hz task loop. There is no hand: position targets and torque\n"
      "limits are only recorded.");
  parser.positional("LOG", "tactile log (CSV: time_s[,seq],PAD[i]...)");
  parser.option("--thresholds", "FILE", "thresholds file (YAML)", Required::Yes);
  parser.option("--policy", "NAME", "policy to run (fingerbench list policies)",
                std::string("paper"));
  parser.repeated("--set", "KEY=VALUE", "override a value of the thresholds file");
  parser.option("--waypoints", "N", "trajectory length [default: frames - 1]");
  parser.option("--trajectory", "FILE", "trajectory CSV (F1,F2,F3,SPREAD) instead of --waypoints");
  parser.option("--initial-torque", "NM", "torque limit of every finger at the start",
                std::string("0"));
  parser.flag("--json", "print one JSON object per line instead of a table");
  std::string epilog = "policies:\n";
  for (const core::PolicyInfo& p : core::policy_catalogue())
    epilog.append("  ").append(p.name).append(": ").append(p.summary).append("\n");
  epilog +=
      "\nexample:\n  fingerbench replay examples/cylinder-weak-contact.csv \\\n"
      "      --thresholds examples/thresholds-cylinder.yaml";
  parser.epilog(epilog);
  const Args args = parser.parse(argc, argv);

  const core::Thresholds thresholds =
      io::read_thresholds_file(args.get("--thresholds"), args.all("--set"));
  const std::unique_ptr<core::Policy> policy = core::make_policy(args.get("--policy"), thresholds);
  const io::TactileLog log = io::read_tactile_log(args.get("LOG"));
  if (log.frames.empty()) throw io::FileError(args.get("LOG") + ": the log has no frames");

  io::Trajectory trajectory;
  if (const auto file = args.find("--trajectory")) {
    if (args.find("--waypoints"))
      throw UsageError("fingerbench replay: give --waypoints or --trajectory, not both");
    trajectory = io::read_trajectory(*file);
  } else {
    std::size_t n = log.frames.size() - 1;
    if (args.find("--waypoints")) {
      const std::int64_t given = args.integer("--waypoints");
      if (given < 0) throw UsageError("fingerbench replay: --waypoints must be >= 0");
      n = static_cast<std::size_t>(given);
    }
    trajectory.assign(n, core::MotorCounts{});  // the log has no positions: targets are nominal
  }

  io::ReplayOptions options;
  options.initial_torque_nm.fill(args.number("--initial-torque"));
  const bool json = args.flag("--json");
  if (!json)
    std::printf("replay %s: %zu frames (%s layout), policy %s, %zu waypoints\n",
                args.get("LOG").c_str(), log.frames.size(), log.layout_name.c_str(),
                std::string(policy->name()).c_str(), trajectory.size());
  const std::unique_ptr<core::EventSink> printer = make_event_printer(json);
  const io::ReplayResult result = io::replay_log(log, *policy, trajectory, *printer, options);
  std::fflush(stdout);
  print_replay_outcome(result, trajectory.size(), log.frames.size(), json);
  return 0;
}

}  // namespace fingerbench::cli
