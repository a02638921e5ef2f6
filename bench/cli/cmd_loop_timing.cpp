// fingerbench loop-timing: the 30 Hz task loop in real time, timed. With --backend sim a trial
// of the scenario is set up in simulated time (close, lift, plan); its task phase then runs on
// hw::run_periodic's absolute deadlines (CLOCK_MONOTONIC, TIMER_ABSTIME): each period the
// physics (and with it the 30 Hz tactile model) is stepped to the period's time, then read ->
// decide (core::TaskLoop::tick, the policy) -> command, as on the hand. Trials are repeated
// (seed, seed + 1, ...) until --seconds of loop time are covered, so that p99.9 has enough
// cycles. With --backend hw the command is `fingerbench hw loop-timing` (one implementation of
// the hardware loop).
#include <pthread.h>
#include <sched.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/hw/rt_loop.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::cli {
namespace {

// core::Hand over a SimHand in the hardware loop's phases (as hw::BarrettHand's read_cycle and
// command_cycle): read_cycle() takes positions, frame, torque limits and fault; the policy's
// tick sees only those and its commands are queued; command_cycle() hands them to the SimHand.
// So the read, decide and command rows time the same work as on the hand.
class PhasedSimHand final : public core::Hand {
 public:
  explicit PhasedSimHand(sim::SimHand& hand) : hand_(hand) { read_cycle(); }

  void read_cycle() {
    positions_ = hand_.positions();
    frame_ = &hand_.tactile();
    for (int f = 1; f <= core::kFingerCount; ++f) torque_nm_[index(f)] = hand_.torque_limit(f);
    fault_ = hand_.fault();
  }
  void command_cycle() {
    for (int f = 1; f <= core::kFingerCount; ++f) {
      const std::size_t k = index(f);
      if (set_torque_nm_[k]) hand_.set_torque_limit(f, *set_torque_nm_[k]);
      if (torque_delta_nm_[k] != 0.0) hand_.increment_torque(f, torque_delta_nm_[k]);
      set_torque_nm_[k].reset();
      torque_delta_nm_[k] = 0.0;
    }
    if (target_) hand_.command_positions(*target_);
    target_.reset();
    if (safe_requested_) hand_.make_safe();
    safe_requested_ = false;
  }

  const core::TactileLayout& tactile_layout() const override { return hand_.tactile_layout(); }
  core::MotorCounts positions() override { return positions_; }
  const core::TactileFrame& tactile() override { return *frame_; }
  void command_positions(const core::MotorCounts& target) override { target_ = target; }
  void set_torque_limit(int finger, double torque_nm) override {
    set_torque_nm_.at(index(finger)) = torque_nm;
    torque_delta_nm_[index(finger)] = 0.0;
    torque_nm_[index(finger)] = torque_nm;
  }
  double torque_limit(int finger) const override { return torque_nm_.at(index(finger)); }
  void increment_torque(int finger, double delta_nm) override {
    torque_delta_nm_.at(index(finger)) += delta_nm;
    torque_nm_[index(finger)] += delta_nm;
  }
  core::FaultStatus fault() const override { return fault_; }
  void make_safe() override { safe_requested_ = true; }

 private:
  static std::size_t index(int finger) { return static_cast<std::size_t>(finger - 1); }

  sim::SimHand& hand_;
  core::MotorCounts positions_{};
  const core::TactileFrame* frame_ = nullptr;
  core::FingerValues torque_nm_{};
  core::FaultStatus fault_{};
  std::optional<core::MotorCounts> target_;
  std::array<std::optional<double>, core::kFingerCount> set_torque_nm_{};
  core::FingerValues torque_delta_nm_{};
  bool safe_requested_ = false;
};

// The task phase as hw::PhasedTask. The physics follows real time: at a wake-up in period k
// (counted from the first cycle) the scene is stepped to task start + k periods, so periods
// skipped after a miss are simulated too, as the real object would keep moving.
class SimLoopTask final : public hw::PhasedTask {
 public:
  SimLoopTask(sim::TaskPhase& phase, PhasedSimHand& hand, core::TaskLoop& loop,
              hw::RealClock& clock, double period_s, std::size_t reserve)
      : phase_(phase), hand_(hand), loop_(loop), clock_(clock), period_s_(period_s) {
    physics_s_.reserve(reserve);
  }

  void read(double now_s) override {
    if (!started_) {
      real_start_s_ = now_s;
      sim_start_s_ = phase_.scene.time_s();
      started_ = true;
    }
    const double k = std::round((now_s - real_start_s_) / period_s_);
    phase_.scene.step_until(sim_start_s_ + k * period_s_);
    const double stepped = clock_.now_s();
    if (physics_s_.size() < physics_s_.capacity()) physics_s_.push_back(stepped - now_s);
    hand_.read_cycle();
  }
  bool decide(double) override {
    if (!loop_.tick(phase_.scene.time_s())) return false;
    if (!phase_.after_tick(loop_.outcome())) {
      dropped_ = true;
      return false;
    }
    return true;
  }
  void command() override { hand_.command_cycle(); }

  const std::vector<double>& physics_s() const { return physics_s_; }
  bool dropped() const { return dropped_; }

 private:
  sim::TaskPhase& phase_;
  PhasedSimHand& hand_;
  core::TaskLoop& loop_;
  hw::RealClock& clock_;
  double period_s_;
  bool started_ = false;
  double real_start_s_ = 0.0;
  double sim_start_s_ = 0.0;
  std::vector<double> physics_s_;
  bool dropped_ = false;
};

// SCHED_FIFO only while a loop runs: the trials' set-up between loops is ordinary CPU work
// and must not run at real-time priority on a shared machine.
class RealtimeScope {
 public:
  explicit RealtimeScope(const hw::RtConfig& config) {
    pthread_getschedparam(pthread_self(), &policy_, &param_);
    setup_ = hw::apply_realtime(config);
  }
  ~RealtimeScope() {
    if (setup_.fifo) pthread_setschedparam(pthread_self(), policy_, &param_);
  }
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;
  const hw::RtSetup& setup() const { return setup_; }

 private:
  int policy_ = SCHED_OTHER;
  sched_param param_{};
  hw::RtSetup setup_;
};

// One trial's real-time loop: read_s excludes the physics step, which is kept apart.
struct LoopSegment {
  hw::LoopStats stats;
  std::vector<double> physics_s;
};

// Trials of the scenario (seed, seed + 1, ...) until the requested number of cycles is covered.
struct SimLoopReport {
  std::vector<LoopSegment> segments;
  hw::RtSetup realtime;
  double rate_hz = 0.0;
  std::uint64_t cycles = 0, deadline_misses = 0, skipped_periods = 0;
  double sim_task_s = 0.0;             // simulated time the loops covered
  std::map<std::string, int> endings;  // how each trial's task ended
};

// The percentile rows of the table, in seconds; jitter only between cycles of one trial.
std::vector<std::pair<std::string, hw::Percentiles>> timing_rows(const SimLoopReport& r) {
  std::vector<double> jitter, wake, physics, read, decide, command, compute, cycle, slack;
  for (const LoopSegment& segment : r.segments) {
    const hw::LoopStats& s = segment.stats;
    for (std::size_t i = 0; i < s.cycles.size(); ++i) {
      const hw::CycleTiming& c = s.cycles[i];
      const double plant = i < segment.physics_s.size() ? segment.physics_s[i] : 0.0;
      if (i > 0) jitter.push_back(std::fabs(c.wake_s - s.cycles[i - 1].wake_s - s.period_s));
      wake.push_back(c.wake_s - c.deadline_s);
      physics.push_back(plant);
      read.push_back(c.read_s);
      decide.push_back(c.decide_s);
      command.push_back(c.command_s);
      compute.push_back(c.read_s + c.decide_s + c.command_s);
      cycle.push_back(plant + c.read_s + c.decide_s + c.command_s);
      slack.push_back(c.slack_s);
    }
  }
  return {{"period_jitter", hw::percentiles(jitter)}, {"wake_latency", hw::percentiles(wake)},
          {"physics", hw::percentiles(physics)},      {"read", hw::percentiles(read)},
          {"decide", hw::percentiles(decide)},        {"command", hw::percentiles(command)},
          {"compute", hw::percentiles(compute)},      {"cycle", hw::percentiles(cycle)},
          {"slack", hw::percentiles(slack)}};
}

std::string ending(const core::TaskOutcome& task, bool finished, bool dropped) {
  if (dropped) return "dropped";
  if (!finished) return "running";  // stopped by --seconds or Ctrl-C
  std::string text = core::to_string(task.end);
  if (task.finger != 0) text += " F" + std::to_string(task.finger);
  return text;
}

std::string endings_text(const SimLoopReport& r) {
  std::string text;
  for (const auto& [name, count] : r.endings)
    text += (text.empty() ? "" : ", ") + name + " x" + std::to_string(count);
  return text;
}

void print_text(const std::string& scenario, const SimLoopReport& r) {
  std::printf(
      "loop-timing --backend sim, scenario %s: %llu cycles at %.1f Hz in %zu trial(s), "
      "%.2f s simulated\n",
      scenario.c_str(), static_cast<unsigned long long>(r.cycles), r.rate_hz, r.segments.size(),
      r.sim_task_s);
  std::printf("realtime: %s; %s\n", r.realtime.fifo_note.c_str(), r.realtime.lock_note.c_str());
  std::printf("%-14s %10s %10s %10s %10s %8s\n", "us", "p50", "p99", "p99.9", "max", "n");
  for (const auto& [name, p] : timing_rows(r)) {
    std::printf("%-14s %10.1f %10.1f %10.1f %10.1f %8zu\n", name.c_str(), p.p50 * 1e6, p.p99 * 1e6,
                p.p999 * 1e6, p.max * 1e6, p.count);
  }
  std::printf("deadline misses %llu (%llu periods skipped); tasks: %s\n",
              static_cast<unsigned long long>(r.deadline_misses),
              static_cast<unsigned long long>(r.skipped_periods), endings_text(r).c_str());
  std::printf(
      "physics = stepping the scene to the period's time (Bullet, contact sweep and the\n"
      "tactile model's frame); compute = read + decide + command; cycle = physics +\n"
      "compute; jitter = |wake-to-wake - period|; slack = next deadline - end.\n");
}

void print_json(const std::string& scenario, const SimLoopReport& r) {
  nlohmann::json rows = nlohmann::json::object();
  for (const auto& [name, p] : timing_rows(r)) {
    rows[name + "_us"] = {{"p50", p.p50 * 1e6},
                          {"p99", p.p99 * 1e6},
                          {"p99.9", p.p999 * 1e6},
                          {"max", p.max * 1e6},
                          {"n", p.count}};
  }
  const nlohmann::json j = {
      {"backend", "sim"},
      {"scenario", scenario},
      {"rate_hz", r.rate_hz},
      {"cycles", r.cycles},
      {"trials", r.segments.size()},
      {"sim_time_s", r.sim_task_s},
      {"deadline_misses", r.deadline_misses},
      {"skipped_periods", r.skipped_periods},
      {"realtime", {{"fifo", r.realtime.fifo}, {"memory_locked", r.realtime.memory_locked}}},
      {"tasks", r.endings},
      {"timing", rows}};
  std::printf("%s\n", j.dump(2).c_str());
}

int loop_timing_sim(const Args& args) {
  const double seconds = args.number("--seconds");
  if (!(seconds > 0.0)) throw UsageError("--seconds must be > 0");
  sim::TrialRequest request;
  request.scenario = args.get("--scenario");
  for (const std::string& kv : args.all("--set")) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set expects KEY=VALUE, got '" + kv + "'");
    request.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (const auto rate = args.find("--rate"))
    request.overrides.emplace_back("task.tactile_rate_hz", *rate);
  const auto first_seed = static_cast<std::uint64_t>(args.integer("--seed"));

  hw::RtConfig rt;
  rt.realtime = !args.flag("--no-rt");
  SimLoopReport report;
  std::uint64_t wanted_cycles = 0;
  hw::StopSignalGuard guard;
  request.task_driver = [&](sim::TaskPhase& phase) {
    if (report.segments.empty()) {
      report.rate_hz = phase.config.tactile_rate_hz;
      wanted_cycles = static_cast<std::uint64_t>(std::ceil(seconds * report.rate_hz));
      rt.rate_hz = report.rate_hz;
    }
    rt.max_cycles = wanted_cycles - report.cycles;
    rt.reserve_cycles = static_cast<std::size_t>(rt.max_cycles);
    PhasedSimHand hand(phase.hand);
    // The trial plans its path as its task reaches it; here it is planned whole before the loop,
    // so that no planner step (milliseconds, more in substeps) lands in a timed cycle.
    const std::vector<core::MotorCounts> trajectory = core::all_waypoints(phase.trajectory);
    core::TaskLoop loop(hand, phase.policy, trajectory, phase.events, phase.config);
    const double sim_start_s = phase.scene.time_s();
    loop.start(sim_start_s);
    hw::RealClock clock;
    SimLoopTask task(phase, hand, loop, clock, 1.0 / rt.rate_hz, rt.reserve_cycles);
    LoopSegment segment;
    {
      const RealtimeScope realtime(rt);
      if (report.segments.empty()) report.realtime = realtime.setup();
      segment.stats = hw::run_periodic(task, clock, rt, &guard.flag());
    }
    segment.physics_s = task.physics_s();
    for (std::size_t i = 0; i < segment.stats.cycles.size() && i < segment.physics_s.size(); ++i)
      segment.stats.cycles[i].read_s -= segment.physics_s[i];
    report.cycles += segment.stats.cycles.size();
    report.deadline_misses += segment.stats.deadline_misses;
    report.skipped_periods += segment.stats.skipped_periods;
    report.sim_task_s += phase.scene.time_s() - sim_start_s;
    ++report.endings[ending(loop.outcome(), loop.finished(), task.dropped())];
    report.segments.push_back(std::move(segment));
    return sim::TaskPhaseResult{loop.outcome(), task.dropped()};
  };
  // The set-up of each trial (close, lift, plan) runs in simulated time between the loops.
  for (std::uint64_t k = 0;
       report.segments.empty() || (report.cycles < wanted_cycles && !guard.stop_requested()); ++k) {
    request.seed = first_seed + k;
    sim::run_trial(request);
  }
  if (args.flag("--json"))
    print_json(request.scenario, report);
  else
    print_text(request.scenario, report);
  return 0;
}

// `fingerbench hw loop-timing` with this command's options translated.
int loop_timing_hw(const Args& args) {
  if (args.flag("--json")) throw UsageError("--json is not available with --backend hw");
  if (!args.all("--set").empty()) throw UsageError("--set applies to --backend sim only");
  std::vector<std::string> forwarded = {"hw", "loop-timing"};
  if (const auto can = args.find("--can")) forwarded.insert(forwarded.end(), {"--can", *can});
  if (args.flag("--emulate")) forwarded.emplace_back("--emulate");
  if (const auto log = args.find("--log")) forwarded.insert(forwarded.end(), {"--log", *log});
  if (args.flag("--no-home")) forwarded.emplace_back("--no-home");
  if (args.flag("--no-rt")) forwarded.emplace_back("--no-rt");
  if (const auto window = args.find("--read-window"))
    forwarded.insert(forwarded.end(), {"--read-window", *window});
  const double rate_hz = args.find("--rate") ? args.number("--rate") : 30.0;
  const double seconds = args.number("--seconds");
  if (!(seconds > 0.0) || !(rate_hz > 0.0)) throw UsageError("--seconds and --rate must be > 0");
  forwarded.insert(forwarded.end(),
                   {"--rate", args.find("--rate").value_or("30"), "--cycles",
                    std::to_string(static_cast<std::uint64_t>(std::ceil(seconds * rate_hz)))});
  std::vector<char*> argv;
  for (std::string& s : forwarded) argv.push_back(s.data());
  argv.push_back(nullptr);
  return run_hw(static_cast<int>(forwarded.size()), argv.data());
}

}  // namespace

int run_loop_timing(int argc, char** argv) {
  ArgParser p("fingerbench loop-timing",
              "Run the task loop in real time on absolute deadlines and print percentiles (p50,\n"
              "p99, p99.9, max) of the period jitter and of the compute latency (read, decide,\n"
              "command, total), and the deadline misses.");
  p.option("--backend", "NAME", "sim (simulated hand) or hw (the BH8-280 over SocketCAN)",
           std::string("sim"));
  p.option("--scenario", "NAME", "sim: scenario name or YAML file", std::string("paper-cylinder"));
  p.repeated("--set", "KEY=VALUE", "sim: override a scenario value");
  p.option("--seed", "N", "sim: seed of the first trial", std::string("0"));
  p.option("--seconds", "S", "loop time to cover (sim: trials are repeated until then)",
           std::string("10"));
  p.option("--rate", "HZ", "loop rate (default: the scenario's tactile rate; hw: 30)");
  p.flag("--json", "print the result as JSON (sim)");
  p.flag("--no-rt", "do not ask for SCHED_FIFO and locked memory");
  p.option("--can", "IFACE", "hw: SocketCAN interface of the hand (can0, vcan0)");
  p.flag("--emulate", "hw: the in-process puck emulator instead of --can");
  p.option("--log", "FILE", "hw: write a candump log");
  p.flag("--no-home", "hw: skip HI (the hand is already initialised)");
  p.option("--read-window", "MS",
           "hw: longest wait per cycle for the replies (default: fingerbench hw loop-timing's)");
  p.epilog(
      "examples:\n"
      "  fingerbench loop-timing --backend sim --scenario paper-sphere --seconds 20\n"
      "  fingerbench loop-timing --backend hw --can can0 --seconds 10\n");
  const Args args = p.parse(argc, argv);
  const std::string backend = args.get("--backend");
  if (backend == "sim") {
    for (const char* hw_only : {"--can", "--log", "--read-window"})
      if (args.find(hw_only)) throw UsageError(std::string(hw_only) + " needs --backend hw");
    if (args.flag("--emulate") || args.flag("--no-home"))
      throw UsageError("--emulate and --no-home need --backend hw");
    return loop_timing_sim(args);
  }
  if (backend == "hw") return loop_timing_hw(args);
  throw UsageError("--backend must be sim or hw, not '" + backend + "'");
}

}  // namespace fingerbench::cli
