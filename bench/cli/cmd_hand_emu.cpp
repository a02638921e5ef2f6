// fingerbench hand-emu: the four pucks and tactile pads of a BH8-280 on a SocketCAN interface,
// driven by the simulator. The trial's own procedure (sim::run_trial) builds the scene, closes the
// hand on the object and lifts it; then, instead of the simulator's task loop, the emulator serves
// the bus until Ctrl-C, stepping the physics to the bus time of every request. A host (`fingerbench
// hw run|loop-timing --can IFACE`) then drives the simulated hand through the Puck protocol.
//
// The physics runs on its own thread (emu::BusTimeHandModel), so the pucks answer at once from the
// last finished step. Nothing in the serving loop waits without a bound: each bus wait is at
// most 10 ms, at most 64 frames are answered before the stop flag is checked again, and Ctrl-C
// works from the start (see restore_default_stop_signals).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/emu/bus_time_hand_model.hpp"
#include "fingerbench/emu/sim_hand_model.hpp"
#include "fingerbench/hw/puck_emulator.hpp"
#include "fingerbench/hw/rt_loop.hpp"
#include "fingerbench/hw/socketcan_bus.hpp"
#include "fingerbench/io/files.hpp"
#include "fingerbench/io/thresholds_file.hpp"
#include "fingerbench/io/trajectory.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = s.find(sep, start);
    out.emplace_back(s.substr(start, at == std::string_view::npos ? s.size() - start : at - start));
    if (at == std::string_view::npos) return out;
    start = at + 1;
  }
}

// F1, F2, F3, spread, or the puck ids 11..14 -> motor index 0..3.
std::size_t parse_puck(const std::string& text, const std::string& fault) {
  static constexpr std::string_view names[] = {"F1", "F2", "F3", "spread"};
  for (std::size_t m = 0; m < 4; ++m)
    if (text == names[m] || text == std::to_string(11 + m)) return m;
  throw UsageError("--fault " + fault + ": puck '" + text +
                   "' is not F1, F2, F3, spread or 11..14");
}

int parse_count(const std::string& text, const std::string& fault) {
  try {
    std::size_t used = 0;
    const int v = std::stoi(text, &used);
    if (used == text.size() && v >= 0) return v;
  } catch (const std::exception&) {
  }
  throw UsageError("--fault " + fault + ": '" + text + "' is not a non-negative integer");
}

// KIND[:PUCK[:N]] (see the usage text) applied to `f`.
void apply_fault(const std::string& spec, hw::PuckFaults& f) {
  const std::vector<std::string> part = split(spec, ':');
  const std::string& kind = part[0];
  if (kind == "bus-off") {
    if (part.size() != 1) throw UsageError("--fault bus-off takes no puck");
    f.bus_off = true;
    return;
  }
  if (part.size() < 2) throw UsageError("--fault " + spec + ": give KIND:PUCK");
  const std::size_t m = parse_puck(part[1], spec);
  const bool wants_n = kind == "drop-every" || kind == "delay" || kind == "corrupt-positions";
  if (part.size() != (wants_n ? 3u : 2u))
    throw UsageError("--fault " + spec + (wants_n ? ": give KIND:PUCK:N" : ": give KIND:PUCK"));
  if (kind == "silent")
    f.silent[m] = true;
  else if (kind == "drop-positions")
    f.drop_positions[m] = true;
  else if (kind == "drop-tactile")
    f.drop_tactile[m] = true;
  else if (kind == "corrupt-tactile")
    f.corrupt_tactile[m] = true;
  else if (kind == "out-of-range")
    f.position_out_of_range[m] = true;
  else if (kind == "drop-every")
    f.drop_every[m] = parse_count(part[2], spec);
  else if (kind == "delay")
    f.reply_delay[m] = std::chrono::milliseconds(parse_count(part[2], spec));
  else if (kind == "corrupt-positions")
    f.corrupt_positions[m] = parse_count(part[2], spec);
  else
    throw UsageError("--fault: unknown kind '" + kind + "' (see --help)");
}

// Frames answered back to back before the stop flag is checked again (a flood on the bus must
// not hide a Ctrl-C).
constexpr int kMaxFramesBetweenChecks = 64;
// The longest single wait on a quiet bus.
constexpr std::chrono::microseconds kMaxBusWait{10000};

// The files a host needs to run the trial's own task against this emulator (`fingerbench hw run
// $(cat DIR/host-options)`): the planned trajectory, the scenario's thresholds, and the options
// that make the host's torques mean what the simulated hand's do.
void write_task_files(const std::filesystem::path& dir, const sim::TaskPhase& phase,
                      const core::Thresholds& thresholds, const std::string& policy) {
  std::filesystem::create_directories(dir);
  io::write_trajectory(dir / "trajectory.csv", core::all_waypoints(phase.trajectory));
  io::write_thresholds_file(dir / "thresholds.yaml", thresholds);
  const sim::FingerDriveConfig& drive = phase.scene.hand().config().drive;
  char text[400];
  std::snprintf(text, sizeof text,
                "--trajectory %s --thresholds %s --policy %s --torque %.6g --torque-ceiling %.6g "
                "--timeout %.6g --safe idle\n",
                (dir / "trajectory.csv").c_str(), (dir / "thresholds.yaml").c_str(), policy.c_str(),
                phase.hand.torque_limit(1), drive.max_torque_limit_nm, phase.config.timeout_s);
  io::write_text_file_atomically(dir / "host-options", text);
}

// Serves the bus from the grasped, lifted scene until Ctrl-C (or the interface goes away).
class EmulatorServer {
 public:
  EmulatorServer(std::string iface, hw::PuckFaults faults, std::uint64_t fault_after)
      : iface_(std::move(iface)), faults_(faults), fault_after_(fault_after) {}

  // Where to write the task files (empty: none), and what to put in them.
  void set_task_out(std::filesystem::path dir, core::Thresholds thresholds, std::string policy) {
    task_out_ = std::move(dir);
    thresholds_ = std::move(thresholds);
    policy_ = std::move(policy);
  }

  sim::TaskPhaseResult serve(sim::TaskPhase& phase) {
    if (!task_out_.empty()) write_task_files(task_out_, phase, thresholds_, policy_);
    emu::SimHandModel model(phase.scene, phase.hand);
    const double sim_origin_s = phase.scene.time_s();
    const auto wall_origin = Clock::now();
    model.set_time_source([&] {
      return sim_origin_s + std::chrono::duration<double>(Clock::now() - wall_origin).count();
    });
    sim::TaskPhaseResult result;
    const double period_s = 1.0 / phase.config.tactile_rate_hz;
    double next_check_s = sim_origin_s + period_s;
    // The trial's per-tick bookkeeping and drop check, at the tactile rate of simulated time
    // (on the physics thread, the only one that touches the scene).
    const auto after_step = [&] {
      if (phase.scene.time_s() < next_check_s) return;
      next_check_s += period_s;
      if (!result.dropped && !phase.after_tick(result.outcome)) {
        result.dropped = true;
        std::printf("hand-emu: the object dropped at t = %.3f s\n", phase.scene.time_s());
        std::fflush(stdout);
      }
    };
    emu::BusTimeHandModel hand(model, after_step);
    hw::PuckEmulator emulator(hand);
    hw::SocketCanBus bus(iface_);
    emulator.set_bus_off_hook([&] {
      if (!hw::send_bus_off_error_frame(bus))
        std::fprintf(stderr, "hand-emu: the kernel refused the bus-off error frame\n");
    });
    emulator.schedule_faults(fault_after_, faults_);
    hw::StopSignalGuard guard;  // before announcing: a Ctrl-C from then on is never lost
    std::printf("hand-emu: serving pucks 11..14 on %s (object %s); Ctrl-C to stop\n",
                iface_.c_str(), phase.scene.object().spec().name.c_str());
    std::fflush(stdout);
    while (!guard.stop_requested()) {
      hw::RecvStatus s = emulator.serve(bus, kMaxBusWait);
      for (int n = 0; s == hw::RecvStatus::Frame && n < kMaxFramesBetweenChecks; ++n)
        s = emulator.serve(bus, std::chrono::microseconds(0));
      if (s == hw::RecvStatus::Closed) {
        std::fprintf(stderr, "hand-emu: %s went away\n", iface_.c_str());
        break;
      }
    }
    hand.stop();
    model.set_time_source({});  // the trial's own clock steps the scene from here
    std::printf(
        "hand-emu: %llu host frames handled, %llu replies dropped, %llu delayed; physics at "
        "%.3f s, %.3f s behind the bus\n",
        static_cast<unsigned long long>(emulator.frames_handled()),
        static_cast<unsigned long long>(emulator.frames_dropped()),
        static_cast<unsigned long long>(emulator.frames_delayed()), phase.scene.time_s(),
        model.lag_s());
    return result;
  }

 private:
  std::string iface_;
  hw::PuckFaults faults_;
  std::uint64_t fault_after_;
  std::filesystem::path task_out_;
  core::Thresholds thresholds_{};
  std::string policy_;
};

}  // namespace

int run_hand_emu(int argc, char** argv) {
  ArgParser p("fingerbench hand-emu",
              "Emulate the four pucks and tactile pads of a BH8-280 on a SocketCAN interface,\n"
              "driven by the simulator: the emulated hand is the Bullet hand holding the object\n"
              "(closed and lifted as in a trial). Serves until Ctrl-C.");
  p.option("--can", "IFACE", "SocketCAN interface to serve (can0, vcan0)", Required::Yes);
  p.option("--scenario", "NAME", "scenario (name or .yaml path)", std::string("paper-sphere"));
  p.option("--object", "NAME", "catalogue object to hold instead of the scenario's");
  p.repeated("--set", "KEY=VALUE", "override a scenario value (as in fingerbench run)");
  p.option("--seed", "N", "trial seed (sensor noise)", std::string("0"));
  p.repeated("--fault", "KIND[:PUCK[:N]]", "inject a fault (repeatable; see below)");
  p.option("--fault-after", "FRAMES", "host frames to handle before the faults start",
           std::string("0"));
  p.option("--task-out", "DIR",
           "write the trial's task for a host: DIR/trajectory.csv, DIR/thresholds.yaml and\n"
           "DIR/host-options (`fingerbench hw run --can IFACE $(cat DIR/host-options)`)");
  p.epilog(
      "Faults (PUCK = F1, F2, F3, spread or 11..14):\n"
      "  silent:PUCK  drop-positions:PUCK  drop-tactile:PUCK  corrupt-tactile:PUCK\n"
      "  out-of-range:PUCK  drop-every:PUCK:N (one reply in N)  delay:PUCK:MS\n"
      "  corrupt-positions:PUCK:N (the next N position replies)  bus-off\n"
      "The pads are the BH8-280's own (hand.tactile_layout is set to bh8-280).\n");
  const Args args = p.parse(argc, argv);
  // Started with `&` from a script, SIGINT arrives ignored; the set-up (close, lift: seconds)
  // has nothing to leave safe, so Ctrl-C must end it, and the serving loop's guard takes over.
  hw::restore_default_stop_signals();

  hw::PuckFaults faults;
  for (const std::string& spec : args.all("--fault")) apply_fault(spec, faults);
  const std::int64_t after = args.integer("--fault-after");
  if (after < 0) throw UsageError("--fault-after must be >= 0");
  const std::int64_t seed = args.integer("--seed");
  if (seed < 0) throw UsageError("--seed must be >= 0");

  sim::TrialRequest request;
  request.scenario = args.get("--scenario");
  request.seed = static_cast<std::uint64_t>(seed);
  if (const auto object = args.find("--object")) request.overrides.emplace_back("object", *object);
  for (const std::string& kv : args.all("--set")) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set " + kv + ": expected KEY=VALUE");
    request.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  request.overrides.emplace_back("hand.tactile_layout", "bh8-280");
  EmulatorServer server(args.get("--can"), faults, static_cast<std::uint64_t>(after));
  if (const auto dir = args.find("--task-out")) {
    std::vector<std::string> texts;
    for (const auto& [k, v] : request.overrides) texts.push_back(k + "=" + v);
    const sim::Scenario scenario = sim::load_scenario(request.scenario, texts);
    server.set_task_out(*dir, scenario.thresholds, scenario.policy);
  }
  request.task_driver = [&](sim::TaskPhase& phase) { return server.serve(phase); };
  const sim::TrialResult r = sim::run_trial(request);
  std::printf("hand-emu: object %s after the hold: %s\n", r.object.c_str(),
              r.outcome == sim::TrialOutcome::Dropped ? "dropped" : "held");
  return 0;
}

}  // namespace fingerbench::cli
