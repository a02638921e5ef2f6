// fingerbench validate: the fidelity suite. Runs the named checks (validate/), prints the table
// (check, measured, goal, pass) and writes DIR/validation.json, .md, .html and the figures.
// Exit 0 when it ran; with --require-pass, 1 when a check fails.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/validate/check.hpp"
#include "fingerbench/validate/report.hpp"

namespace fingerbench::cli {

int run_validate(int argc, char** argv) {
  ArgParser p("fingerbench validate",
              "Measure the simulator against physics and the paper (the fidelity suite).");
  p.flag("--quick",
         "the reduced set (fewer objects, levels and perturbations; < 15 min on 2 cores)");
  p.repeated("--only", "NAME", "run only this check (repeatable)");
  p.option("--jobs", "N", "worker threads for the checks' trials", "1");
  p.flag("--require-pass", "exit 1 when any check fails");
  p.repeated(
      "--set", "KEY=VALUE",
      "override a scenario value in every simulated trial (not in the checks' goals, which "
      "stay the catalogue's and the paper's: a way to see a check fail on a broken setting)");
  p.flag("--list", "list the checks and exit");
  p.option("--out", "DIR", "output folder (validation.json, .md, .html, figures/)");
  std::string checks_help = "checks:\n";
  for (const validate::CheckInfo& c : validate::all_checks())
    checks_help += "  " + std::string(c.name) + ": " + std::string(c.summary) + "\n";
  p.epilog(checks_help);
  const Args args = p.parse(argc, argv);
  if (args.flag("--list")) {
    std::cout << checks_help;
    return 0;
  }
  const auto out = args.find("--out");
  if (!out) throw UsageError("fingerbench validate: --out DIR is required");
  const std::int64_t jobs = args.integer("--jobs");
  if (jobs < 1 || jobs > 256) throw UsageError("--jobs must be in 1..256");

  std::vector<const validate::CheckInfo*> chosen;
  for (const std::string& name : args.all("--only")) {
    const validate::CheckInfo* c = validate::find_check(name);
    if (c == nullptr) {
      std::string known;
      for (const validate::CheckInfo& k : validate::all_checks())
        known += (known.empty() ? "" : ", ") + std::string(k.name);
      throw UsageError("--only " + name + ": unknown check (known: " + known + ")");
    }
    if (std::find(chosen.begin(), chosen.end(), c) == chosen.end()) chosen.push_back(c);
  }
  if (chosen.empty())
    for (const validate::CheckInfo& c : validate::all_checks()) chosen.push_back(&c);

  const std::filesystem::path out_dir = *out;
  if (std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir))
    throw UsageError("--out " + out_dir.string() + ": exists and is not a directory");
  std::filesystem::create_directories(out_dir / "scratch");

  validate::ValidationRun run;
  run.quick = args.flag("--quick");
  run.jobs = static_cast<int>(jobs);
  run.command = "fingerbench validate";
  for (int i = 1; i < argc; ++i) run.command += std::string(" ") + argv[i];
  run.provenance = bench::collect_provenance();
  run.started_at = bench::utc_timestamp();
  const auto start = std::chrono::steady_clock::now();

  validate::CheckContext context;
  context.scope = run.quick ? validate::Scope::Quick : validate::Scope::Full;
  context.jobs = run.jobs;
  context.self_exe = std::filesystem::read_symlink("/proc/self/exe");
  for (const std::string& text : args.all("--set")) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set " + text + ": expected KEY=VALUE");
    context.extra.emplace_back(text.substr(0, eq), text.substr(eq + 1));
  }
  std::mutex print_mutex;
  for (const validate::CheckInfo* c : chosen) {
    context.scratch_dir = out_dir / "scratch" / std::string(c->name);
    std::filesystem::create_directories(context.scratch_dir);
    const std::string name(c->name);
    context.progress = [&print_mutex, name](const std::string& line) {
      const std::lock_guard lock(print_mutex);
      std::cerr << "[" << name << "] " << line << '\n';
    };
    std::cerr << "validate: " << name << " ...\n";
    validate::CheckResult r = validate::run_check(*c, context);
    std::cerr << "validate: " << name << ": " << (r.passed ? "PASS" : "FAIL") << "  "
              << r.measured_text << " (goal " << r.goal_text << ", " << static_cast<int>(r.wall_s)
              << " s)\n";
    run.checks.push_back(std::move(r));
  }
  std::filesystem::remove_all(out_dir / "scratch");
  run.finished_at = bench::utc_timestamp();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const validate::ReportFiles files = validate::write_validation_report(out_dir, run);
  if (!files.warning.empty())
    std::cerr << "fingerbench validate: warning: " << files.warning << '\n';
  std::cout << validate::validation_table(run) << "Report: " << (out_dir / "validation.md").string()
            << '\n';
  return args.flag("--require-pass") && !run.all_passed() ? 1 : 0;
}

}  // namespace fingerbench::cli
