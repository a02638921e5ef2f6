// A whole `paper-cylinder` trial (close, lift, the paper policy over the long translation, hold)
// through sim::run_trial, as a sweep runs it (no series); /replay:1 also records the 3-D replay
// (sim/replay.hpp) as `fingerbench run` does, whose cost is the difference. Counters per trial:
//   sim_time_s      simulated time of the trial
//   rtf_wall        real-time factor, simulated time / wall time (target >= 20 on one core)
//   rtf_cpu         the same against this thread's CPU time (robust on a loaded machine)
//   bullet_share    wall time inside Bullet's stepSimulation / wall time of the trial
//   overhead_pct    framework overhead = (wall - Bullet stepping) / Bullet stepping (target <= 10)
//   tactile_share   wall time in the tactile model (SimHand::sample, 30 Hz) / wall time
//   planner_share   wall time in the planner (default set-up, nominal grasp, plan) / wall time
// The Bullet stepping time is wall time measured by sim::World around stepSimulation, so on a
// loaded machine both it and the trial's wall time include preemption; callgrind's instruction
// counts (results/bench/README.md) give the load-independent split.
//
//   bench_sim_trial --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <ctime>
#include <exception>
#include <string>

#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fb = fingerbench;

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void BM_PaperCylinderTrial(benchmark::State& state) {
  fb::sim::TrialRequest request;
  request.scenario = "paper-cylinder";
  request.record_series = false;
  request.record_replay = state.range(0) != 0;
  double sim_s = 0.0, wall_s = 0.0, bullet_s = 0.0, cpu_s = 0.0, tactile_s = 0.0, planner_s = 0.0;
  std::string outcome;
  std::size_t frames = 0;
  for (auto _ : state) {
    const double cpu0 = thread_cpu_s();
    fb::sim::TrialResult r;
    try {
      r = fb::sim::run_trial(request);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    cpu_s += thread_cpu_s() - cpu0;
    sim_s += r.sim_time_s;
    wall_s += r.wall_time_s;
    bullet_s += r.physics_wall_s;
    tactile_s += r.tactile_wall_s;
    planner_s += r.planner_wall_s;
    outcome = fb::sim::to_string(r.outcome);
    frames = r.replay.frame_count();
    benchmark::DoNotOptimize(r.metrics.slip_mm);
  }
  if (state.error_occurred()) return;
  if (wall_s <= 0.0 || bullet_s <= 0.0) {
    state.SkipWithError("the trial reported no wall or stepping time");
    return;
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["sim_time_s"] = sim_s / n;
  state.counters["rtf_wall"] = sim_s / wall_s;
  state.counters["rtf_cpu"] = sim_s / cpu_s;
  state.counters["bullet_share"] = bullet_s / wall_s;
  state.counters["overhead_pct"] = 100.0 * (wall_s - bullet_s) / bullet_s;
  state.counters["tactile_share"] = tactile_s / wall_s;
  state.counters["planner_share"] = planner_s / wall_s;
  state.counters["replay_frames"] = static_cast<double>(frames);
  state.SetLabel(outcome);
}
BENCHMARK(BM_PaperCylinderTrial)
    ->ArgName("replay")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// One physics step of each paper scenario as its trial steps it, with the hand holding the
// object after the trial's own close and lift (the task phase about to start): Scene::step with
// the SimHand's 30 Hz tactile sampler and the trial recorder on its hook, in the scenario's
// physics settings. (bench_sim_step times Scene::step alone in a hand-made grasp of the same
// catalogue objects.) Counters: bullet_us per step inside stepSimulation, tactile_us per frame.
// The iteration count is fixed so that Google Benchmark does not repeat the set-up to size it.
constexpr benchmark::IterationCount kHeldSteps = 2000;

void BM_PaperScenarioStep(benchmark::State& state, const std::string& scenario) {
  fb::sim::TrialRequest request;
  request.scenario = scenario;
  request.task_driver = [&state](fb::sim::TaskPhase& phase) {
    fb::sim::Scene& scene = phase.scene;
    const double bullet0 = scene.stepping_wall_s();
    const double tactile0 = phase.hand.tactile_wall_s();
    const std::uint64_t steps0 = scene.steps();
    const std::uint64_t frames0 = phase.hand.frames_sampled();
    for (auto _ : state) scene.step();
    const auto steps = static_cast<double>(scene.steps() - steps0);
    const auto frames = static_cast<double>(phase.hand.frames_sampled() - frames0);
    state.counters["bullet_us"] = 1e6 * (scene.stepping_wall_s() - bullet0) / steps;
    state.counters["tactile_us"] =
        frames > 0 ? 1e6 * (phase.hand.tactile_wall_s() - tactile0) / frames : 0.0;
    state.counters["rate_hz"] = 1.0 / scene.dt_s();
    state.counters["touching"] = scene.any_finger_touching() ? 1.0 : 0.0;
    return fb::sim::TaskPhaseResult{};  // the task never runs: only the steps are timed
  };
  try {
    fb::sim::run_trial(request);
  } catch (const std::exception& e) {  // a scenario that does not plan: report, don't abort
    state.SkipWithError(e.what());
  }
}
BENCHMARK_CAPTURE(BM_PaperScenarioStep, paper_cylinder, std::string("paper-cylinder"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kHeldSteps);
BENCHMARK_CAPTURE(BM_PaperScenarioStep, paper_sphere, std::string("paper-sphere"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kHeldSteps);
BENCHMARK_CAPTURE(BM_PaperScenarioStep, paper_box, std::string("paper-box"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kHeldSteps);

}  // namespace

BENCHMARK_MAIN();
