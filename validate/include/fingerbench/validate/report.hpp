#pragma once
// What `fingerbench validate` writes: DIR/validation.json (every check's verdict, measured value,
// goal, tolerance, details and figure data, plus provenance), DIR/validation.md and .html (the
// table, each check's failures and figure) and DIR/figures/NAME.png, drawn by
// results/report/validation_plots.py from the JSON.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerbench/bench/provenance.hpp"
#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate {

struct ValidationRun {
  std::vector<CheckResult> checks;
  bool quick = false;
  int jobs = 1;
  std::string command;  // the command line, for the report
  bench::Provenance provenance;
  std::string started_at, finished_at;
  double wall_s = 0.0;
  bool all_passed() const;
};

nlohmann::json validation_json(const ValidationRun& run);
// The table the CLI prints: check, measured, goal, pass.
std::string validation_table(const ValidationRun& run);
std::string validation_markdown(const ValidationRun& run, const std::vector<std::string>& figures);
std::string validation_html(const ValidationRun& run, const std::vector<std::string>& figures);

struct ReportFiles {
  std::vector<std::string> figures;  // per check, relative to DIR ("" when not drawn)
  std::string warning;               // why figures are missing, if they are
};

// Writes the three files (each atomically) and the figures (a failing plot script is not fatal:
// the warning says why). python: the interpreter; script: default_validation_plot_script().
ReportFiles write_validation_report(const std::filesystem::path& dir, const ValidationRun& run,
                                    const std::filesystem::path& python = "/usr/bin/python3",
                                    const std::filesystem::path& script = {});

// results/report/validation_plots.py under $FINGERBENCH_DATA_DIR if set, else the source tree's.
std::filesystem::path default_validation_plot_script();

}  // namespace fingerbench::validate
