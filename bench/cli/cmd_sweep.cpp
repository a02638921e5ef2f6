// fingerbench sweep: a sweep file's trials on N worker threads into a results database. Ctrl-C
// stops taking new trials, commits the running ones and exits 130; --resume continues.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/progress.hpp"
#include "fingerbench/bench/report.hpp"
#include "fingerbench/bench/sweep_runner.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/stop_quality.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::cli {
namespace {

// Set by SIGINT/SIGTERM. A signal handler can reach nothing else, hence the one global; it is
// lock-free, so setting it from the handler is async-signal-safe.
std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void request_stop(int) { g_stop_requested.store(true); }

// The first Ctrl-C asks for a clean stop; SA_RESETHAND makes a second one kill at once (the
// database keeps every committed trial either way).
void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The scenario loader checks every key and value (unknown keys, types, objects); the policy name
// is checked against the registry, which the loader leaves to the trial.
void validate_with_scenario_loader(const sim::TrialRequest& request) {
  std::vector<std::string> sets;
  sets.reserve(request.overrides.size());
  for (const auto& [key, value] : request.overrides) sets.push_back(key + "=" + value);
  const sim::Scenario scenario = sim::load_scenario(request.scenario, sets);
  std::string known;
  for (const core::PolicyInfo& info : core::policy_catalogue()) {
    if (info.name == scenario.policy) return;
    known += (known.empty() ? "" : ", ") + std::string(info.name);
  }
  throw std::invalid_argument("unknown policy '" + scenario.policy + "' (known: " + known + ")");
}

// A folder a command will write into: it exists as a writable folder, or can be created in the
// nearest existing ancestor, which must be a writable folder. Checked before any work is done.
void check_writable_folder(const std::filesystem::path& dir, const std::string& option) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(option + " " + dir.string() + ": exists and is not a folder");
  std::filesystem::path existing = std::filesystem::absolute(dir);
  while (!std::filesystem::exists(existing, ec) && existing.has_parent_path() &&
         existing != existing.parent_path())
    existing = existing.parent_path();
  if (!std::filesystem::is_directory(existing, ec))
    throw std::runtime_error(option + " " + dir.string() + ": " + existing.string() +
                             " is not a folder");
  // Permissions do not tell (root, read-only mounts): make and remove a probe folder there.
  std::string probe = (existing / ".fingerbench-probe-XXXXXX").string();
  if (mkdtemp(probe.data()) == nullptr)
    throw std::runtime_error(option + " " + dir.string() + ": cannot write in " +
                             existing.string() + " (" + std::strerror(errno) + ")");
  rmdir(probe.c_str());
}

bench::Shard shard_argument(const Args& args) {
  try {
    return bench::parse_shard(args.get("--shard"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void print_plan(const bench::LoadedSweep& loaded, const bench::Shard& shard) {
  std::size_t in_shard = 0;
  for (const auto& t : loaded.plan.trials) in_shard += bench::in_shard(t, shard) ? 1 : 0;
  std::cout << loaded.plan.name << ": " << loaded.plan.trials.size() << " trials (plan "
            << loaded.plan.plan_hash << "), " << in_shard << " in shard " << shard.str() << "\n";
  for (const auto& t : loaded.plan.trials) {
    if (!bench::in_shard(t, shard)) continue;
    std::cout << "  " << t.index << "  " << t.id << "  seed=" << t.request.seed;
    for (const auto& [key, value] : t.request.overrides) std::cout << "  " << key << "=" << value;
    std::cout << "\n";
  }
}

}  // namespace

int run_sweep(int argc, char** argv) {
  const unsigned cores = std::max(1U, std::thread::hardware_concurrency());
  ArgParser p("fingerbench sweep", "Run the trials of a sweep file into a results database.");
  p.positional("SWEEP", "sweep file (YAML; format in results/README.md, examples in sweeps/)");
  p.option("--jobs", "N", "worker threads (results do not depend on N)", std::to_string(cores));
  p.option("--out", "DB", "results database (default: results/NAME.sqlite)");
  p.flag("--resume", "continue DB if it exists: skip the trials it already holds");
  p.option("--shard", "K/N", "run only the K-th of N deterministic parts (cluster job arrays)",
           "1/1");
  p.repeated("--set", "KEY=VALUE",
             "override a scenario value in every trial (fingerbench list keys)");
  p.option("--report", "DIR", "write the report of DB to DIR afterwards");
  p.flag("--stop-on-error", "stop at the first trial that throws (default: store it as 'error')");
  p.flag("--no-stop-quality",
         "do not evaluate stops by their counterfactual continuation (overrides the sweep file)");
  p.flag("--dry-run", "print the expanded trials and exit; nothing is written");
  p.flag("--fake-trials",
         "replace the simulator by a fast deterministic fake (pipeline tests); recorded in DB, "
         "which then never mixes with real trials");
  p.epilog(
      "Everything is validated before DB is created. Progress goes to stderr. Ctrl-C (or\n"
      "SIGTERM) lets the running trials finish and exits 130; kill -9 loses no committed trial.\n"
      "Either way, run again with --resume. One writer per DB: a second sweep, --resume or\n"
      "merge into it while one runs is refused at once, naming its PID and host. A trial that "
      "throws (e.g. the planner cannot grasp)\n"
      "is stored with outcome 'error' and its message, and --resume retries it.\n"
      "Every stop is evaluated by a counterfactual continuation with stops disabled (one more\n"
      "trial per stop; sweep-file key stop_quality) and the verdict stored with the trial.\n"
      "Merge shard databases with `fingerbench merge`.\n");
  const Args args = p.parse(argc, argv);
  const auto jobs = args.integer("--jobs");
  if (jobs < 1 || jobs > 1024) throw UsageError("--jobs must be in [1, 1024]");
  const bool fake = args.flag("--fake-trials");
  const bench::RequestValidator validate =
      fake ? bench::RequestValidator{} : bench::RequestValidator{validate_with_scenario_loader};

  bench::SweepJob job;
  job.sweep_file = args.get("SWEEP");
  job.sets.assign(args.all("--set").begin(), args.all("--set").end());
  job.resume = args.flag("--resume");
  job.run.jobs = static_cast<int>(jobs);
  job.run.shard = shard_argument(args);
  job.run.stop_on_error = args.flag("--stop-on-error");
  job.stop_quality = !args.flag("--no-stop-quality");
  job.fake_trials = fake;
  job.run.stop_evaluator = fake ? bench::StopEvaluator{bench::fake_stop_quality}
                                : bench::StopEvaluator{sim::evaluate_stop};
  if (args.flag("--dry-run")) {
    print_plan(bench::load_sweep(job.sweep_file, job.sets, validate), job.run.shard);
    return 0;
  }
  if (const auto out = args.find("--out"); out && !out->empty()) {
    job.out = *out;
  } else {
    // The name is only known from the file; parse it (validation happens in execute_sweep).
    job.out = "results/" + bench::load_sweep(job.sweep_file, job.sets, {}).spec.name + ".sqlite";
  }
  const auto report_dir = args.find("--report");
  if (report_dir && !report_dir->empty()) check_writable_folder(*report_dir, "--report");
  job.run.progress = &std::cerr;
  job.run.live_progress = isatty(STDERR_FILENO) != 0;
  job.run.cancel = &g_stop_requested;
  install_stop_handlers();

  const bench::TrialFunction trial =
      fake ? bench::TrialFunction{[](const sim::TrialRequest& r) { return bench::fake_trial(r); }}
           : bench::TrialFunction{sim::run_trial};
  const auto result = bench::execute_sweep(job, trial, validate);
  const auto& s = result.stats;
  std::cerr << "sweep: " << s.ran << " trials run, " << s.already_stored << " already stored, "
            << s.in_shard << " in shard " << job.run.shard.str() << " of " << result.plan_trials
            << "; " << bench::format_duration(s.wall_s) << " wall, database writes " << std::fixed
            << std::setprecision(2) << (s.wall_s > 0 ? 100.0 * s.db_write_s / s.wall_s : 0.0)
            << " % of it -> " << job.out.string() << "\n";
  if (s.counterfactual_wall_s > 0.0) {
    std::cerr << "sweep: " << s.stops_evaluated << " stops evaluated by a counterfactual ("
              << bench::format_duration(s.counterfactual_wall_s) << " of trial time)\n";
  }
  if (s.errors > 0) {
    std::cerr << "sweep: warning: " << s.errors << " trials threw and are stored with outcome "
              << "'error' (--resume runs them again); the first: " << s.first_error << "\n";
  }
  if (result.status == "interrupted") {
    std::cerr << "sweep: interrupted; continue with --resume\n";
    return 130;
  }
  if (const auto& dir = report_dir; dir && !dir->empty()) {
    bench::ReportOptions options;
    bench::write_report(job.out, *dir, options);
    if (!options.plot_warning.empty())
      std::cerr << "report: warning: " << options.plot_warning << "\n";
    if (!options.figure_warning.empty())
      std::cerr << "report: warning: figures: " << options.figure_warning << "\n";
    std::cerr << "report: " << *dir << "/report.md, " << *dir << "/report.html\n";
  }
  return 0;
}

}  // namespace fingerbench::cli
