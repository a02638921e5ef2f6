// fingerbench hw: the real BH8-280 over SocketCAN (or the in-process puck emulator with
// --emulate): `hw run` runs a task through a policy on the hand, `hw replay` decodes a candump
// log and replays its tactile frames through a policy offline, `hw loop-timing` measures the
// 30 Hz loop and the bus load.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/hw/can_log_replay.hpp"
#include "fingerbench/hw/candump.hpp"
#include "fingerbench/hw/hw_task.hpp"
#include "fingerbench/hw/loopback_bus.hpp"
#include "fingerbench/hw/motion_limits.hpp"
#include "fingerbench/hw/puck_emulator.hpp"
#include "fingerbench/hw/puck_protocol.hpp"
#include "fingerbench/hw/socketcan_bus.hpp"
#include "fingerbench/hw/task_log_replay.hpp"
#include "fingerbench/io/files.hpp"
#include "fingerbench/io/replay.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/io/trajectory.hpp"
#include "replay_output.hpp"

namespace fingerbench::cli {
namespace {

// The bus a command talks to: a SocketCAN interface, or an in-memory bus with the emulated pucks
// of a static hand (fixed pressures of `emulate_kpa` on every cell).
class BusSetup {
 public:
  BusSetup(const Args& args, double emulate_kpa) {
    if (args.flag("--emulate")) {
      if (args.find("--can")) throw UsageError("give --can IFACE or --emulate, not both");
      for (auto& pad : model_.kpa) pad.fill(emulate_kpa);
      emulator_ = std::make_unique<hw::PuckEmulator>(model_);
      loop_ = std::make_unique<hw::LoopbackBus>();
      loop_->attach(*emulator_);
      port_ = loop_->open_port("emu0");
    } else if (const auto iface = args.find("--can")) {
      port_ = std::make_unique<hw::SocketCanBus>(*iface);
    } else {
      throw UsageError("give --can IFACE (e.g. can0, vcan0) or --emulate");
    }
    bus_ = port_.get();
    if (const auto log = args.find("--log")) {
      log_path_ = *log;
      log_tmp_ = log_path_ + ".tmp";
      log_file_.open(log_tmp_, std::ios::trunc);
      if (!log_file_) throw io::FileError(log_tmp_ + ": cannot open for writing");
      logging_ = std::make_unique<hw::LoggingBus>(*port_, log_file_);
      bus_ = logging_.get();
    }
  }
  ~BusSetup() {
    if (emulator_) loop_->detach(*emulator_);
    if (!log_path_.empty() && log_file_.is_open()) {
      // A run that ended by exception leaves its partial log as .tmp for inspection.
      log_file_.close();
    }
  }
  BusSetup(const BusSetup&) = delete;
  BusSetup& operator=(const BusSetup&) = delete;

  hw::CanBus& bus() { return *bus_; }
  // Renames the finished candump log into place (no half-written logs under the final name).
  void commit_log() {
    if (log_path_.empty()) return;
    log_file_.close();
    if (!log_file_) throw io::FileError(log_tmp_ + ": write failed");
    if (std::rename(log_tmp_.c_str(), log_path_.c_str()) != 0)
      throw io::FileError(log_path_ + ": cannot rename the log into place");
    std::printf("candump log: %s\n", log_path_.c_str());
  }

 private:
  hw::StaticHandModel model_;
  std::unique_ptr<hw::PuckEmulator> emulator_;
  std::unique_ptr<hw::LoopbackBus> loop_;
  std::unique_ptr<hw::CanBus> port_;
  std::unique_ptr<hw::LoggingBus> logging_;
  hw::CanBus* bus_ = nullptr;
  std::string log_path_, log_tmp_;
  std::ofstream log_file_;
};

// The default read window, in ms as the option takes it (BarrettHandConfig::read_timeout).
std::string default_read_window_ms() {
  const auto us = hw::BarrettHandConfig{}.read_timeout.count();
  char text[32];
  std::snprintf(text, sizeof text, "%g", static_cast<double>(us) / 1000.0);
  return text;
}

void add_bus_options(ArgParser& p) {
  p.option("--can", "IFACE", "SocketCAN interface of the hand (can0, vcan0)");
  p.flag("--emulate", "use the in-process puck emulator (static hand) instead of --can");
  p.option("--log", "FILE", "write every frame sent and received as a candump log");
  p.flag("--no-home",
         "skip HI: the hand must have been homed since power-up; refused when a position read\n"
         "back is outside the homed range, and on a real bus without --confirm-homed");
  p.flag("--confirm-homed", "with --no-home on --can: the hand was homed since it powered up");
  p.flag("--no-rt", "do not ask for SCHED_FIFO and locked memory");
  p.option("--max-mt", "N",
           "cap on every SET MT (puck units, all four pucks); default the pucks' rated value",
           std::to_string(hw::BarrettHandConfig{}.max_mt));
  p.option("--read-window", "MS",
           "longest wait per cycle for the positions and pads (ms, below the period); the\n"
           "default suits a real hand, a slow emulator (qemu guest) needs more",
           default_read_window_ms());
}

// Finite and > 0, else a UsageError naming the option.
double positive(const Args& args, const char* option) {
  const double v = args.number(option);
  if (!(v > 0.0) || !std::isfinite(v))
    throw UsageError(std::string(option) + " must be a positive number");
  return v;
}

hw::BarrettHandConfig hand_config(const Args& args, double rate_hz) {
  hw::BarrettHandConfig c;
  const std::int64_t max_mt = args.integer("--max-mt");
  if (max_mt < 1 || max_mt > hw::kPackedTorqueMax)
    throw UsageError("--max-mt must be 1.." + std::to_string(hw::kPackedTorqueMax) +
                     " puck units, not " + args.get("--max-mt"));
  c.max_mt = static_cast<std::int32_t>(max_mt);
  c.initialise = !args.flag("--no-home");
  if (!c.initialise && !args.flag("--emulate") && !args.flag("--confirm-homed"))
    throw UsageError(
        "--no-home skips homing: a hand that was not homed since power-up reads wrong positions "
        "and the first move can drive it against its stops; confirm with --confirm-homed");
  const double window_ms = positive(args, "--read-window");
  if (window_ms >= 1000.0 / rate_hz)
    throw UsageError("--read-window " + args.get("--read-window") + " ms must be shorter than " +
                     "the loop period (" + std::to_string(1000.0 / rate_hz) + " ms)");
  c.read_timeout = std::chrono::microseconds(std::llround(window_ms * 1000.0));
  if (args.flag("--emulate")) c.wake_settle = std::chrono::milliseconds(0);
  if (const auto safe = args.find("--safe")) {
    if (*safe == "idle")
      c.safe_action = hw::SafeAction::Idle;
    else if (*safe != "hold")
      throw UsageError("--safe must be hold or idle, not '" + *safe + "'");
  }
  return c;
}

// Starts the hand; false when Ctrl-C interrupted the start-up (the position loop was not entered
// yet, so nothing the task would command needs undoing).
bool start_hand(hw::BarrettHand& hand, const hw::StopSignalGuard& guard) {
  hand.set_stop_flag(&guard.flag());
  try {
    hand.start();
  } catch (const hw::StartupInterrupted& e) {
    std::printf("interrupted: %s\n", e.what());
    return false;
  }
  hand.set_stop_flag(nullptr);
  return true;
}

// The exit status of a command stopped by Ctrl-C (128 + SIGINT, as a shell reports it).
constexpr int kInterruptedStatus = 130;

void print_realtime(const hw::RtSetup& rt) {
  std::printf("realtime: %s; %s\n", rt.fifo_note.c_str(), rt.lock_note.c_str());
}

void print_outcome(const core::TaskOutcome& o, bool interrupted) {
  std::printf("outcome: %s", interrupted ? "interrupted (Ctrl-C)" : core::to_string(o.end));
  if (o.end == core::TaskEnd::Fault)
    std::printf(" (%s, motor %d)", core::to_string(o.fault.fault), o.fault.motor);
  if (o.finger != 0) std::printf(" (finger F%d)", o.finger);
  if (!interrupted) std::printf(" at %.3f s", o.time_s);
  std::printf("; ticks %llu, waypoints %zu, readjustments %u/%u/%u\n",
              static_cast<unsigned long long>(o.ticks), o.waypoints_done, o.readjustments[0],
              o.readjustments[1], o.readjustments[2]);
}

int hw_run(int argc, char** argv) {
  ArgParser p("fingerbench hw run",
              "Run a finger trajectory through a policy on the BH8-280 over SocketCAN, at the\n"
              "tactile rate on absolute deadlines. Faults and Ctrl-C leave the hand safe.");
  add_bus_options(p);
  p.option("--trajectory", "FILE", "trajectory CSV (F1,F2,F3,SPREAD counts)", Required::Yes);
  p.option("--thresholds", "FILE", "thresholds file (YAML)", Required::Yes);
  p.option("--policy", "NAME", "policy to run (fingerbench list policies)", std::string("paper"));
  p.option("--safe", "ACTION", "at the end: hold (position, safe torque) or idle",
           std::string("hold"));
  p.option("--timeout", "S", "task timeout in seconds", std::string("600"));
  p.option("--torque", "NM", "finger torque limit at the start (N*m at the proximal joint)",
           std::to_string(hw::BarrettHandConfig{}.initial_torque_nm));
  p.option("--torque-ceiling", "NM",
           "the drive's ceiling: readjustments are clipped there; a request above it faults",
           std::to_string(hw::BarrettHandConfig{}.torque_ceiling_nm));
  const Args args = p.parse(argc, argv);
  hw::restore_default_stop_signals();
  const core::Thresholds thresholds = io::read_thresholds_file(args.get("--thresholds"));
  const auto policy = core::make_policy(args.get("--policy"), thresholds);
  const io::Trajectory trajectory = io::read_trajectory(args.get("--trajectory"));

  core::TaskConfig task;
  task.timeout_s = positive(args, "--timeout");
  hw::BarrettHandConfig config = hand_config(args, task.tactile_rate_hz);
  config.initial_torque_nm = positive(args, "--torque");
  config.torque_ceiling_nm = positive(args, "--torque-ceiling");
  // As in simulation: the task loop clips readjustments at the ceiling, so the hand never gets
  // a request it must refuse (a request above it from elsewhere still faults the hand).
  task.max_torque_nm = config.torque_ceiling_nm;
  // Refused before anything moves: a step the pucks' MCV/MOV cannot follow in one cycle.
  hw::check_trajectory_steps(
      trajectory,
      hw::step_limits(config.close_velocity, config.open_velocity, task.tactile_rate_hz),
      args.get("--trajectory"));
  BusSetup setup(args, 0.0);
  hw::BarrettHand hand(setup.bus(), config);
  hw::StopSignalGuard guard;  // before start(): a Ctrl-C during the start-up is not lost
  if (!start_hand(hand, guard)) return kInterruptedStatus;
  hw::RtConfig rt;
  rt.realtime = !args.flag("--no-rt");
  core::NullEventSink events;
  const hw::HwRunResult r =
      hw::run_hw_task(hand, *policy, trajectory, events, task, rt, &guard.flag());
  print_realtime(r.realtime);
  std::printf("read window %.1f ms\n", static_cast<double>(config.read_timeout.count()) / 1000.0);
  print_outcome(r.outcome, r.interrupted);
  std::fputs(hw::format_timing_table(r.timing).c_str(), stdout);
  setup.commit_log();
  return r.outcome.end == core::TaskEnd::Fault ? 1 : 0;
}

// Reads, then holds the present positions: the loop's full bus traffic without a policy.
class HoldTask final : public hw::PhasedTask {
 public:
  explicit HoldTask(hw::BarrettHand& hand) : hand_(hand) {}
  void read(double now_s) override { hand_.read_cycle(now_s); }
  bool decide(double) override {
    max_kpa_ = core::finger_max_pressure(hand_.tactile_layout(), hand_.tactile().pressures_kpa);
    return !hand_.fault();
  }
  void command() override {
    hand_.command_positions(hand_.positions());
    hand_.command_cycle();
  }
  const hw::CycleTraffic* traffic() const override { return &hand_.last_cycle_traffic(); }

 private:
  hw::BarrettHand& hand_;
  core::FingerValues max_kpa_{};
};

int hw_loop_timing(int argc, char** argv) {
  ArgParser p("fingerbench hw loop-timing",
              "Time the hardware loop (read all positions and pads, hold position) and report\n"
              "the percentile table and the bus load per cycle.");
  add_bus_options(p);
  p.option("--rate", "HZ", "loop rate", std::string("30"));
  p.option("--cycles", "N", "cycles to run", std::string("300"));
  const Args args = p.parse(argc, argv);
  hw::restore_default_stop_signals();
  hw::RtConfig rt;
  rt.realtime = !args.flag("--no-rt");
  rt.rate_hz = positive(args, "--rate");
  const std::int64_t cycles = args.integer("--cycles");
  if (cycles <= 0) throw UsageError("--cycles must be > 0");
  rt.max_cycles = static_cast<std::uint64_t>(cycles);
  rt.reserve_cycles = static_cast<std::size_t>(rt.max_cycles);
  const hw::BarrettHandConfig config = hand_config(args, rt.rate_hz);
  BusSetup setup(args, 20.0);
  hw::BarrettHand hand(setup.bus(), config);
  hw::StopSignalGuard guard;  // before start(): a Ctrl-C during the start-up is not lost
  if (!start_hand(hand, guard)) return kInterruptedStatus;
  print_realtime(hw::apply_realtime(rt));
  std::printf("read window %.1f ms\n", static_cast<double>(config.read_timeout.count()) / 1000.0);
  std::fflush(stdout);  // a script waiting for the loop to run sees it now
  HoldTask task(hand);
  hw::RealClock clock;
  const hw::LoopStats stats = hw::run_periodic(task, clock, rt, &guard.flag());
  hand.make_safe();
  std::fputs(hw::format_timing_table(stats).c_str(), stdout);
  const hw::CycleTraffic plan = hw::planned_cycle_traffic(4, true, 0);
  std::printf(
      "planned cycle (4 pads, 6-byte positions, 4 SET P): %u frames, %llu bits = %.0f us;"
      " bus-limited rate %.0f Hz\n",
      plan.frames(), static_cast<unsigned long long>(plan.bits), plan.bus_time_s() * 1e6,
      plan.max_rate_hz());
  if (hand.fault())
    std::printf("ended by fault: %s (motor %d)\n", core::to_string(hand.fault().fault),
                hand.fault().motor);
  setup.commit_log();
  return hand.fault() ? 1 : 0;
}

// The candump log named LOG (a directory is refused by name).
hw::CandumpLog read_candump_log(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw io::FileError(path + ": is a directory; LOG must be a candump log file (hw run --log)");
  return hw::parse_candump_log(io::read_text_file(path), path);
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
}

// A log with the host's marks: the live run's decisions, exactly.
int replay_marked_log(const std::string& path, const hw::CandumpLog& log, core::Policy& policy,
                      bool json) {
  const std::unique_ptr<core::EventSink> printer = [&] {
    if (!json) {
      std::printf("hw replay %s: %zu frames, %zu host marks, policy %s (exact: the host's marks)\n",
                  path.c_str(), log.records.size(), log.marks.size(),
                  std::string(policy.name()).c_str());
      std::fflush(stdout);
    }
    return make_event_printer(json);
  }();
  const hw::TaskLogReplay r = hw::replay_task_log(log, path, policy, *printer);
  std::fflush(stdout);
  print_warnings(r.warnings);
  io::ReplayResult result;
  result.outcome = r.outcome;
  result.frames_used = static_cast<std::size_t>(r.outcome.ticks);
  print_replay_outcome(result, r.waypoints.size(), r.tactile_frames, json);
  const core::MotorCounts& p = r.final_positions;
  if (json) {
    const nlohmann::json j = {{"cycles", r.cycles},
                              {"incomplete_cycles", r.incomplete_cycles},
                              {"decode_errors", r.decode_errors},
                              {"fault", core::to_string(r.outcome.fault.fault)},
                              {"fault_motor", r.outcome.fault.motor},
                              {"final_positions", p}};
    std::cout << nlohmann::json{{"hw", j}}.dump() << '\n';
  } else {
    if (r.outcome.end == core::TaskEnd::Fault)
      std::printf("  fault %s (motor %d)\n", core::to_string(r.outcome.fault.fault),
                  r.outcome.fault.motor);
    std::printf("  read cycles %zu (%zu incomplete, dropped), decode errors %zu\n", r.cycles,
                r.incomplete_cycles, r.decode_errors);
    std::printf("  positions at the last tick F1 %d, F2 %d, F3 %d, spread %d counts\n", p[0], p[1],
                p[2], p[3]);
  }
  return 0;
}

int hw_replay(int argc, char** argv) {
  ArgParser p("fingerbench hw replay",
              "Replay a candump log of a hardware run through a policy offline and print every\n"
              "decision and the outcome, as `fingerbench replay` does. A log written by `hw run\n"
              "--log` carries the host's marks (ticks, waypoints, the initial grasp): the replay\n"
              "then takes the live run's decisions exactly. Any other candump log is decoded\n"
              "into read cycles (the host's GET P) and replayed approximately.");
  p.positional("LOG", "candump log ((SEC.USEC) IFACE ID#DATA)");
  p.option("--thresholds", "FILE", "thresholds file (YAML)", Required::Yes);
  p.option("--policy", "NAME", "policy to run (fingerbench list policies)", std::string("paper"));
  p.option("--trajectory", "FILE",
           "trajectory CSV instead of the targets found in the log (logs without marks)");
  p.flag("--json", "print one JSON object per line instead of a table");
  const Args args = p.parse(argc, argv);
  const std::string path = args.get("LOG");
  const hw::CandumpLog log = read_candump_log(path);
  const core::Thresholds thresholds = io::read_thresholds_file(args.get("--thresholds"));
  const auto policy = core::make_policy(args.get("--policy"), thresholds);
  const bool json = args.flag("--json");
  if (hw::has_task_marks(log)) {
    if (args.find("--trajectory"))
      throw UsageError("--trajectory: the log has the host's marks, which name the trajectory");
    return replay_marked_log(path, log, *policy, json);
  }
  const hw::DecodedCanLog decoded = hw::decode_can_log(log.records, path);
  print_warnings(decoded.warnings);
  if (decoded.tactile.frames.empty())
    throw io::FileError(path + ": no complete tactile frame in the log (" +
                        std::to_string(decoded.cycles) + " read cycles, " +
                        std::to_string(decoded.incomplete_cycles) + " incomplete)");
  const io::Trajectory trajectory =
      args.find("--trajectory") ? io::read_trajectory(args.get("--trajectory")) : decoded.commanded;
  if (!json)
    std::printf(
        "hw replay %s: %zu frames, %zu read cycles (%zu incomplete, dropped), %zu tactile "
        "frames, %zu waypoints, policy %s (no host marks: approximate)\n",
        path.c_str(), decoded.frames, decoded.cycles, decoded.incomplete_cycles,
        decoded.tactile.frames.size(), trajectory.size(), std::string(policy->name()).c_str());
  std::fflush(stdout);
  const std::unique_ptr<core::EventSink> printer = make_event_printer(json);
  const io::ReplayResult r = io::replay_log(decoded.tactile, *policy, trajectory, *printer);
  std::fflush(stdout);
  print_replay_outcome(r, trajectory.size(), decoded.tactile.frames.size(), json);
  return 0;
}

}  // namespace

int run_hw(int argc, char** argv) {
  const std::string usage =
      "usage: fingerbench hw <run|replay|loop-timing> [arguments]   (--help on each)\n";
  if (argc < 2) throw UsageError(usage);
  const std::string_view sub(argv[1]);
  if (sub == "--help" || sub == "-h") throw HelpRequested{usage};
  if (sub == "run") return hw_run(argc - 1, argv + 1);
  if (sub == "replay") return hw_replay(argc - 1, argv + 1);
  if (sub == "loop-timing") return hw_loop_timing(argc - 1, argv + 1);
  throw UsageError("fingerbench hw: unknown subcommand '" + std::string(sub) + "'\n" + usage);
}

}  // namespace fingerbench::cli
