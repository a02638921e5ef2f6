// fingerbench merge / export / report: the results databases that sweeps write.
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/bench/export_csv.hpp"
#include "fingerbench/bench/merge.hpp"
#include "fingerbench/bench/report.hpp"

namespace fingerbench::cli {

int run_merge(int argc, char** argv) {
  // ArgParser has no variadic positionals: OUT IN... are read here, --help through it.
  ArgParser p("fingerbench merge", "Combine the shard databases of one sweep into a new database.");
  p.positional("OUT", "merged database to create (must not exist)");
  p.positional("IN...", "shard databases (`fingerbench sweep --shard K/N` outputs)");
  p.epilog("Refuses databases of different sweeps (plan hash) and trials that disagree.\n");
  std::vector<std::filesystem::path> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a(argv[i]);
    if (a == "--help" || a == "-h") throw HelpRequested{p.usage()};
    if (a.starts_with("-"))
      throw UsageError("fingerbench merge: unknown option '" + std::string(a) + "'");
    paths.emplace_back(a);
  }
  if (paths.size() < 2) throw UsageError("fingerbench merge: expected OUT IN... (see --help)");
  const std::vector<std::filesystem::path> inputs(paths.begin() + 1, paths.end());
  const auto stats = bench::merge_databases(paths.front(), inputs);
  std::cout << paths.front().string() << ": " << stats.trials << " of " << stats.plan_trials
            << " trials from " << stats.inputs << " databases";
  if (stats.duplicates > 0) std::cout << " (" << stats.duplicates << " duplicates kept once)";
  std::cout << "\n";
  return 0;
}

int run_export(int argc, char** argv) {
  ArgParser p("fingerbench export", "Export a results database as CSV tables for pandas and R.");
  p.positional("DB", "results database");
  p.option("--csv", "FILE", "CSV file to write, or - for standard output", Required::Yes);
  p.flag("--all-params",
         "also one in_force.PATH column per parameter in force in each trial (mass, thresholds, "
         "...), not only the overrides");
  p.flag("--events", "one row per decision event instead of per trial");
  p.flag("--series", "one row per 30 Hz sample (sweeps with record_series) instead of per trial");
  p.epilog(
      "Trials: the trials table, derived totals, param.KEY for every override key (object and\n"
      "policy are trials columns). Events and series: long tables, each row led by trial_index,\n"
      "trial_id, scenario, object, policy, seed, outcome. A missing value is an empty field;\n"
      "integer columns (0/1 flags too) hold integers. Schema in results/README.md.\n"
      "pandas: pd.read_csv(FILE) (dtype={'stop_justified': 'Int64'} keeps integers with <NA>);\n"
      "R: read.csv(FILE).\n"
      "A FIFO, device or symbolic link is written in place, a regular file replaced atomically.\n");
  const Args args = p.parse(argc, argv);
  bench::ExportOptions options;
  options.all_params = args.flag("--all-params");
  if (args.flag("--events") && args.flag("--series"))
    throw UsageError("fingerbench export: --events and --series are separate tables; give one");
  if (args.flag("--events")) options.table = bench::ExportTable::Events;
  if (args.flag("--series")) options.table = bench::ExportTable::Series;
  if (options.all_params && options.table != bench::ExportTable::Trials)
    throw UsageError("fingerbench export: --all-params is for the trials table");
  const std::string out = args.get("--csv");
  const auto rows = bench::export_csv(args.get("DB"), out, options);
  const char* what = options.table == bench::ExportTable::Events   ? " events"
                     : options.table == bench::ExportTable::Series ? " samples"
                                                                   : " trials";
  // With the CSV on standard output, the count goes to standard error.
  (out == "-" ? std::cerr : std::cout)
      << (out == "-" ? "standard output" : out) << ": " << rows << what << "\n";
  return 0;
}

int run_report(int argc, char** argv) {
  ArgParser p("fingerbench report", "Write report.md and report.html (tables and plots) of a DB.");
  p.positional("DB", "results database");
  p.option("--out", "DIR", "output folder", Required::Yes);
  p.flag("--no-plots", "tables only (no plots.py, no figures)");
  p.flag("--no-figures", "no Figure-6 plots of chosen trials (they may re-run trials)");
  p.repeated("--figure-trial", "INDEX",
             "draw this trial (its trial_index) in the Figure-6 layout instead of the automatic "
             "choice");
  p.option("--max-figures", "N", "at most N automatically chosen trials", "4");
  p.option("--python", "PATH", "Python with matplotlib for the plots", "/usr/bin/python3");
  p.epilog(
      "Figures: the first stop, then the first completed trial, then the first drop of each\n"
      "policy, drawn by results/plots/figure6.py from the stored series, or (when the sweep did\n"
      "not record series) re-run deterministically from the stored parameters and seed.\n");
  const Args args = p.parse(argc, argv);
  bench::ReportOptions options;
  options.plots = !args.flag("--no-plots");
  options.python = args.get("--python");
  options.figures.enabled = !args.flag("--no-figures");
  const auto max_figures = args.integer("--max-figures");
  if (max_figures < 0 || max_figures > 100) throw UsageError("--max-figures must be in [0, 100]");
  options.figures.max_trials = static_cast<std::size_t>(max_figures);
  for (const std::string& index : args.all("--figure-trial")) {
    try {
      std::size_t used = 0;
      options.figures.trials.push_back(std::stoll(index, &used));
      if (used != index.size()) throw std::invalid_argument(index);
    } catch (const std::logic_error&) {
      throw UsageError("--figure-trial " + index + ": expected a trial index (an integer)");
    }
  }
  const auto data = bench::write_report(args.get("DB"), args.get("--out"), options);
  if (!options.plot_warning.empty())
    std::cerr << "report: warning: " << options.plot_warning << "\n";
  if (!options.figure_warning.empty())
    std::cerr << "report: warning: figures: " << options.figure_warning << "\n";
  std::cout << args.get("--out") << "/report.md, report.html: " << data.stored_trials << " trials, "
            << data.by_policy.size() << " policies, " << data.by_policy_object_friction.size()
            << " policy x object x friction groups\n";
  return 0;
}

}  // namespace fingerbench::cli
