// The sweep machinery's targets (issue 4, item 9), with a fake trial that burns a fixed amount of
// CPU instead of physics:
//   BM_SweepThroughput/jobs:J  trials per second with J worker threads (target: J=2 >= 1.8x J=1),
//                              db_write_share_pct, the share of the sweep's wall time spent in
//                              database writes (target <= 2 %), and worker_busy_pct (see below)
//   BM_SweepSleepingTrials/jobs:J  the engine's own scaling, with trials that need no CPU
//   BM_SweepRealTrialsSpeedup  real trials (sim::run_trial, stop quality on): each iteration runs
//                              the same 8-trial sweep with --jobs 1 and --jobs 2 (alternating
//                              which goes first) and reports `speedup` = throughput ratio (target
//                              >= 1.8), both throughputs, the DB write share and the load average
//                              at the start (`loadavg_1m`; the figure means little above ~0.5)
//   BM_WriteTrial/series:S     cost of committing one trial (with and without a 30 Hz series)
//   BM_Report10k               `fingerbench report` tables over 10 000 trials (target: the whole
//                              report, plots and Figure-6 re-runs included, < 30 s; see below)
// Run: bench_bench_sweep [--benchmark_filter=...]. Set FINGERBENCH_BENCH_PLOTS=1 to include the
// matplotlib plots and the Figure-6 plots (4 real trials re-run) in BM_Report10k.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/report.hpp"
#include "fingerbench/bench/sweep_runner.hpp"
#include "fingerbench/sim/stop_quality.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;

namespace {

// ~25 ms of CPU per trial on this machine: long enough that thread start-up does not matter,
// short enough for a quick benchmark. Real trials take seconds, so the DB share only shrinks.
constexpr std::uint64_t kBurnIterations = 6'000'000;
constexpr int kTrialsPerSweep = 24;

fs::path scratch(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("fingerbench-bench-" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path write_sweep(const std::string& name, int frictions, int seeds, bool series) {
  const auto path = scratch(name + ".yaml");
  std::ofstream out(path);
  out << "name: " << name << "\nscenario: default\nseed: 1\nseeds: " << seeds
      << "\nrecord_series: " << (series ? "true" : "false")
      << "\naxes:\n  - grid:\n      policy: [paper, open-loop, squeeze, pi]\n"
         "  - random:\n      samples: "
      << frictions
      << "\n      params:\n        object.friction: {uniform: [0.2, 1.0]}\n"
         "        object.mass: {uniform: [0.1, 0.5]}\n";
  return path;
}

void remove_db(const fs::path& p) {
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(p.string() + suffix);
}

// One sweep into a scratch database that is removed before and after.
fb::SweepJobResult run_scratch_sweep(const fs::path& sweep, const std::string& db_name, int jobs,
                                     const fb::TrialFunction& trial,
                                     fb::StopEvaluator stop_evaluator = {}) {
  fb::SweepJob job;
  job.sweep_file = sweep;
  job.out = scratch(db_name + "-" + std::to_string(jobs) + ".sqlite");
  remove_db(job.out);
  job.run.jobs = jobs;
  job.run.stop_evaluator = std::move(stop_evaluator);
  fb::SweepJobResult result = fb::execute_sweep(job, trial, {});
  remove_db(job.out);
  return result;
}

void BM_SweepThroughput(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const auto sweep = write_sweep("throughput", kTrialsPerSweep / 8, 2, false);
  const fb::TrialFunction trial = [](const fingerbench::sim::TrialRequest& r) {
    const auto start = std::chrono::steady_clock::now();
    auto result = fb::fake_trial(r, {.burn_iterations = kBurnIterations});
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  double wall = 0.0, db = 0.0, busy = 0.0;
  std::size_t trials = 0;
  for (auto _ : state) {
    const auto result = run_scratch_sweep(sweep, "throughput", jobs, trial);
    wall += result.stats.wall_s;
    db += result.stats.db_write_s;
    trials += result.stats.ran;
    busy += result.stats.trial_wall_s;
    state.SetIterationTime(result.stats.wall_s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(trials));
  state.counters["trials_per_s"] = static_cast<double>(trials) / wall;
  state.counters["db_write_share_pct"] = 100.0 * db / wall;
  // Time the workers spent inside trials over wall x jobs: ~100 % means the engine never keeps a
  // worker waiting, so throughput scales with the cores actually available (on a loaded machine
  // trials_per_s cannot show that; this can).
  state.counters["worker_busy_pct"] = 100.0 * busy / (wall * jobs);
}
BENCHMARK(BM_SweepThroughput)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// The same with trials that sleep 20 ms instead of computing: they need no CPU, so the ratio of
// jobs:2 to jobs:1 shows the engine's own scaling even on a loaded machine (ideal: 2.0).
void BM_SweepSleepingTrials(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const auto sweep = write_sweep("sleeping", kTrialsPerSweep / 8, 2, false);
  const fb::TrialFunction trial = [](const fingerbench::sim::TrialRequest& r) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return fb::fake_trial(r);
  };
  double wall = 0.0;
  std::size_t trials = 0;
  for (auto _ : state) {
    const auto result = run_scratch_sweep(sweep, "sleeping", jobs, trial);
    wall += result.stats.wall_s;
    trials += result.stats.ran;
    state.SetIterationTime(result.stats.wall_s);
  }
  state.counters["trials_per_s"] = static_cast<double>(trials) / wall;
}
BENCHMARK(BM_SweepSleepingTrials)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// The paper's tin on a short path (10 mm over 280 frames): ~1 s of CPU per trial on this machine,
// similar lengths, so two workers are not left waiting on one long last trial.
fs::path write_real_sweep() {
  const auto path = scratch("real.yaml");
  std::ofstream(path) << "name: real-throughput\nscenario: paper-cylinder\nseed: 4\nseeds: 8\n"
                         "base:\n  sensor.noise_std_kpa: 0.3\n  path.translate_m: [0, -0.01, 0]\n"
                         "  path.steps: 280\naxes:\n  - grid: {policy: [paper]}\n";
  return path;
}

void BM_SweepRealTrialsSpeedup(benchmark::State& state) {
  const auto sweep = write_real_sweep();
  double load[1] = {0.0};
  getloadavg(load, 1);
  double wall[3] = {0.0, 0.0, 0.0}, db = 0.0, all_wall = 0.0;
  std::size_t trials[3] = {0, 0, 0};
  int iteration = 0;
  for (auto _ : state) {
    double this_wall = 0.0;
    for (int k = 0; k < 2; ++k) {
      const int jobs = (iteration + k) % 2 == 0 ? 1 : 2;
      const auto result = run_scratch_sweep(
          sweep, "real", jobs, fingerbench::sim::run_trial,
          [](const auto& request, const auto& trial_result, const auto& options) {
            return fingerbench::sim::evaluate_stop(request, trial_result, options);
          });
      if (result.stats.errors > 0) state.SkipWithError(result.stats.first_error.c_str());
      wall[jobs] += result.stats.wall_s;
      trials[jobs] += result.stats.ran;
      db += result.stats.db_write_s;
      this_wall += result.stats.wall_s;
    }
    all_wall += this_wall;
    state.SetIterationTime(this_wall);
    ++iteration;
  }
  const double jobs1 = static_cast<double>(trials[1]) / wall[1];
  const double jobs2 = static_cast<double>(trials[2]) / wall[2];
  state.counters["trials_per_s_jobs1"] = jobs1;
  state.counters["trials_per_s_jobs2"] = jobs2;
  state.counters["speedup"] = jobs2 / jobs1;
  state.counters["db_write_share_pct"] = 100.0 * db / all_wall;
  state.counters["loadavg_1m"] = load[0];
}
BENCHMARK(BM_SweepRealTrialsSpeedup)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(2);

void BM_WriteTrial(benchmark::State& state) {
  const bool series = state.range(0) != 0;
  const auto sweep = write_sweep("write", 64, 4, series);
  const auto loaded = fb::load_sweep(sweep, {}, {});
  const auto db = scratch("write.sqlite");
  remove_db(db);
  auto store = fb::ResultsStore::create(db, fb::identity_of(loaded.plan));
  const auto experiment = store.begin_experiment({});
  std::vector<fb::TrialRecord> records;
  for (const auto& t : loaded.plan.trials)
    records.push_back({&t, fb::fake_trial(t.request), {}, std::nullopt});
  std::size_t next = 0;
  for (auto _ : state) {
    if (next == records.size()) {  // start over in a fresh table
      state.PauseTiming();
      store.database().exec(
          "DELETE FROM trial_events; DELETE FROM trial_series; DELETE FROM trial_params; "
          "DELETE FROM trials;");
      next = 0;
      state.ResumeTiming();
    }
    store.write_trials(experiment, std::span(&records[next++], 1));  // one commit per trial
  }
  state.SetItemsProcessed(state.iterations());
  remove_db(db);
}
BENCHMARK(BM_WriteTrial)->ArgName("series")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Report10k(benchmark::State& state) {
  const auto sweep = write_sweep("report10k", 250, 10, false);  // 4 x 250 x 10 = 10 000 trials
  const auto db = scratch("report10k.sqlite");
  remove_db(db);
  fb::SweepJob job;
  job.sweep_file = sweep;
  job.out = db;
  job.run.jobs = 2;
  job.run.stop_evaluator = fb::fake_stop_quality;  // the stop quality tables have rows
  fb::execute_sweep(job, [](const auto& r) { return fb::fake_trial(r); }, {});
  const char* with_plots = std::getenv("FINGERBENCH_BENCH_PLOTS");
  for (auto _ : state) {
    fb::ReportOptions options;
    options.plots = with_plots != nullptr && std::string(with_plots) == "1";
    const auto data = fb::write_report(db, scratch("report10k-out"), options);
    benchmark::DoNotOptimize(data.stored_trials);
    if (!options.plot_warning.empty()) state.SkipWithError(options.plot_warning.c_str());
  }
  state.counters["trials"] = 10000;
  remove_db(db);
}
BENCHMARK(BM_Report10k)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
