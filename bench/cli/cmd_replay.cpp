// fingerbench replay: feeds a recorded tactile log through a policy and prints every decision it
// takes and the outcome: the decisions a live run would have taken on the same pressures.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/io/files.hpp"
#include "fingerbench/io/replay.hpp"
#include "fingerbench/io/tactile_log.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/io/trajectory.hpp"

namespace fingerbench::cli {
namespace {

using core::Event;

std::string finger_label(int finger) { return finger == 0 ? "-" : "F" + std::to_string(finger); }

class TextEventPrinter final : public core::EventSink {
 public:
  TextEventPrinter() {
    std::printf("%9s %6s %5s %6s %-9s %-31s %7s %7s %7s %9s\n", "time_s", "seq", "wp", "finger",
                "action", "reason", "F1_kpa", "F2_kpa", "F3_kpa", "value");
  }
  void on_event(const Event& e) noexcept override {
    std::printf("%9.3f %6llu %5u %6s %-9s %-31s %7.2f %7.2f %7.2f %9.4g\n", e.time_s,
                static_cast<unsigned long long>(e.seq), e.waypoint, finger_label(e.finger).c_str(),
                core::to_string(e.action), core::to_string(e.reason), e.pressures_kpa[0],
                e.pressures_kpa[1], e.pressures_kpa[2], e.value);
  }
};

class JsonEventPrinter final : public core::EventSink {
 public:
  void on_event(const Event& e) noexcept override {
    const nlohmann::json j = {{"time_s", e.time_s},
                              {"seq", e.seq},
                              {"waypoint", e.waypoint},
                              {"finger", e.finger},
                              {"action", core::to_string(e.action)},
                              {"reason", core::to_string(e.reason)},
                              {"pressures_kpa", e.pressures_kpa},
                              {"value", e.value}};
    std::cout << nlohmann::json{{"event", j}}.dump() << '\n';
  }
};

std::string end_label(const io::ReplayResult& r) {
  return r.log_ended() ? "log_ended" : core::to_string(r.outcome.end);
}

void print_outcome_text(const io::ReplayResult& r, std::size_t waypoint_count,
                        std::size_t log_frames) {
  const core::TaskOutcome& o = r.outcome;
  std::printf("outcome: %s", end_label(r).c_str());
  if (o.finger != 0) std::printf(" (finger %s)", finger_label(o.finger).c_str());
  if (r.log_ended())
    std::printf(" (the log ran out while the task was still running)");
  else
    std::printf(" at %.3f s", o.time_s);
  std::printf("\n  ticks %llu, frames used %zu of %zu, waypoints %zu of %zu\n",
              static_cast<unsigned long long>(o.ticks), r.frames_used, log_frames, o.waypoints_done,
              waypoint_count);
  std::printf("  readjustments F1 %u, F2 %u, F3 %u\n", o.readjustments[0], o.readjustments[1],
              o.readjustments[2]);
  std::printf("  final pressures F1 %.2f, F2 %.2f, F3 %.2f kPa\n", o.pressures_kpa[0],
              o.pressures_kpa[1], o.pressures_kpa[2]);
}

void print_outcome_json(const io::ReplayResult& r, std::size_t waypoint_count,
                        std::size_t log_frames) {
  const core::TaskOutcome& o = r.outcome;
  const nlohmann::json j = {{"end", end_label(r)},
                            {"finger", o.finger},
                            {"time_s", o.time_s},
                            {"ticks", o.ticks},
                            {"frames_used", r.frames_used},
                            {"log_frames", log_frames},
                            {"waypoints_done", o.waypoints_done},
                            {"waypoint_count", waypoint_count},
                            {"readjustments", o.readjustments},
                            {"pressures_kpa", o.pressures_kpa}};
  std::cout << nlohmann::json{{"outcome", j}}.dump() << '\n';
}

}  // namespace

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
  std::unique_ptr<core::EventSink> printer;
  if (json)
    printer = std::make_unique<JsonEventPrinter>();
  else
    printer = std::make_unique<TextEventPrinter>();
  const io::ReplayResult result = io::replay_log(log, *policy, trajectory, *printer, options);
  std::fflush(stdout);
  if (json)
    print_outcome_json(result, trajectory.size(), log.frames.size());
  else
    print_outcome_text(result, trajectory.size(), log.frames.size());
  return 0;
}

}  // namespace fingerbench::cli
