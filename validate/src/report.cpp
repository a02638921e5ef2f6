#include "fingerbench/validate/report.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "fingerbench/bench/subprocess.hpp"
#include "fingerbench/bench/tables.hpp"
#include "fingerbench/io/files.hpp"
#include "trials.hpp"

namespace fingerbench::validate {
namespace {

const std::vector<std::string> kHeader = {"check", "measured", "goal", "pass"};

std::vector<std::vector<std::string>> table_rows(const ValidationRun& run) {
  std::vector<std::vector<std::string>> rows;
  for (const CheckResult& c : run.checks)
    rows.push_back({c.name, c.error.empty() ? c.measured_text : "error: " + c.error, c.goal_text,
                    c.passed ? "PASS" : "FAIL"});
  return rows;
}

std::string summary_line(const ValidationRun& run) {
  const auto passed = std::count_if(run.checks.begin(), run.checks.end(),
                                    [](const CheckResult& c) { return c.passed; });
  return std::to_string(passed) + " of " + std::to_string(run.checks.size()) + " checks pass (" +
         (run.quick ? "--quick" : "full") + " suite, " + std::to_string(run.jobs) + " jobs, " +
         fmt(run.wall_s, 0) + " s wall).";
}

std::string provenance_line(const ValidationRun& run) {
  const bench::Provenance& p = run.provenance;
  return "git " + p.git_revision + ", fingerbench " + p.fingerbench_version + ", Bullet " +
         p.bullet_version + ", " + p.compiler + ", " + p.cpu_model + " (" + p.host + "), " +
         run.started_at + " to " + run.finished_at;
}

}  // namespace

bool ValidationRun::all_passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const CheckResult& c) { return c.passed; });
}

nlohmann::json validation_json(const ValidationRun& run) {
  nlohmann::json j;
  j["revision"] = run.provenance.git_revision;
  j["fingerbench_version"] = run.provenance.fingerbench_version;
  j["bullet_version"] = run.provenance.bullet_version;
  j["compiler"] = run.provenance.compiler;
  j["cpu_model"] = run.provenance.cpu_model;
  j["host"] = run.provenance.host;
  j["started_at"] = run.started_at;
  j["finished_at"] = run.finished_at;
  j["wall_s"] = run.wall_s;
  j["quick"] = run.quick;
  j["jobs"] = run.jobs;
  j["command"] = run.command;
  j["all_passed"] = run.all_passed();
  nlohmann::json checks = nlohmann::json::array();
  for (const CheckResult& c : run.checks) checks.push_back(to_json(c));
  j["checks"] = checks;
  return j;
}

std::string validation_table(const ValidationRun& run) {
  std::vector<std::size_t> width(kHeader.size());
  const auto rows = table_rows(run);
  for (std::size_t i = 0; i < kHeader.size(); ++i) {
    width[i] = kHeader[i].size();
    for (const auto& r : rows) width[i] = std::max(width[i], r[i].size());
  }
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i)
      out << cells[i]
          << (i + 1 < cells.size() ? std::string(width[i] + 2 - cells[i].size(), ' ')
                                   : std::string());
    out << '\n';
  };
  line(kHeader);
  for (const auto& r : rows) line(r);
  out << summary_line(run) << '\n';
  return out.str();
}

std::string validation_markdown(const ValidationRun& run, const std::vector<std::string>& figures) {
  std::ostringstream out;
  out << "# fingerbench validation\n\n"
      << summary_line(run) << "\n\n"
      << "Goals come from physics or the paper, never from the simulator's own output; a check "
         "that fails shows its number. Made by `"
      << run.command << "`.\n\n"
      << bench::markdown_table(kHeader, table_rows(run), {"check", "measured", "goal", "pass"})
      << "\nProvenance: " << provenance_line(run) << ".\n";
  for (std::size_t i = 0; i < run.checks.size(); ++i) {
    const CheckResult& c = run.checks[i];
    out << "\n## " << c.name << " — " << (c.passed ? "PASS" : "FAIL") << "\n\n"
        << "Measured " << c.measured_text << "; goal " << c.goal_text << " (" << fmt(c.wall_s, 1)
        << " s).\n";
    if (!c.table_rows.empty())
      out << '\n' << bench::markdown_table(c.table_header, c.table_rows, {c.table_header.front()});
    if (!c.failures.empty()) {
      out << "\nFailing cases:\n\n";
      const std::size_t shown = std::min<std::size_t>(c.failures.size(), 40);
      for (std::size_t k = 0; k < shown; ++k) out << "- " << c.failures[k] << '\n';
      if (shown < c.failures.size())
        out << "- ... and " << c.failures.size() - shown << " more (validation.json)\n";
    }
    if (i < figures.size() && !figures[i].empty())
      out << "\n![" << c.name << "](" << figures[i] << ")\n";
  }
  return out.str();
}

std::string validation_html(const ValidationRun& run, const std::vector<std::string>& figures) {
  using bench::html_escape;
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<title>fingerbench validation</title>\n<style>body{font-family:sans-serif;max-width:"
         "70em;margin:auto}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:"
         "2px 6px}.PASS{color:#070}.FAIL{color:#b00}img{max-width:100%}</style>\n</head>\n<body>\n"
      << "<h1>fingerbench validation</h1>\n<p>" << html_escape(summary_line(run)) << "</p>\n<p>"
      << "Goals come from physics or the paper, never from the simulator's own output. Made by "
         "<code>"
      << html_escape(run.command) << "</code>.</p>\n"
      << bench::html_table(kHeader, table_rows(run))
      << "<p>Provenance: " << html_escape(provenance_line(run)) << ".</p>\n";
  for (std::size_t i = 0; i < run.checks.size(); ++i) {
    const CheckResult& c = run.checks[i];
    const std::string verdict = c.passed ? "PASS" : "FAIL";
    out << "<h2>" << html_escape(c.name) << " — <span class=\"" << verdict << "\">" << verdict
        << "</span></h2>\n<p>Measured " << html_escape(c.measured_text) << "; goal "
        << html_escape(c.goal_text) << ".</p>\n";
    if (!c.table_rows.empty()) out << bench::html_table(c.table_header, c.table_rows);
    if (!c.failures.empty()) {
      out << "<ul>\n";
      const std::size_t shown = std::min<std::size_t>(c.failures.size(), 40);
      for (std::size_t k = 0; k < shown; ++k)
        out << "<li>" << html_escape(c.failures[k]) << "</li>\n";
      if (shown < c.failures.size())
        out << "<li>... and " << c.failures.size() - shown << " more (validation.json)</li>\n";
      out << "</ul>\n";
    }
    if (i < figures.size() && !figures[i].empty())
      out << "<figure><img src=\"" << html_escape(figures[i]) << "\" alt=\"" << html_escape(c.name)
          << "\"></figure>\n";
  }
  out << "</body>\n</html>\n";
  return out.str();
}

std::filesystem::path default_validation_plot_script() {
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0')
    return std::filesystem::path(env) / "results/report/validation_plots.py";
  return std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "results/report/validation_plots.py";
}

ReportFiles write_validation_report(const std::filesystem::path& dir, const ValidationRun& run,
                                    const std::filesystem::path& python,
                                    const std::filesystem::path& script) {
  std::filesystem::create_directories(dir);
  const nlohmann::json j = validation_json(run);
  io::write_text_file_atomically(dir / "validation.json", j.dump(2) + "\n");
  ReportFiles files;
  files.figures.assign(run.checks.size(), "");
  const std::filesystem::path fig_dir = dir / "figures";
  std::filesystem::create_directories(fig_dir);
  const std::filesystem::path plot_script =
      script.empty() ? default_validation_plot_script() : script;
  const int status =
      bench::run_program({python.string(), plot_script.string(), (dir / "validation.json").string(),
                          "--out", fig_dir.string()});
  if (status != 0) {
    files.warning = "figures not drawn: " + plot_script.string() + " exited with " +
                    std::to_string(status) + " (python3-matplotlib?)";
  } else {
    for (std::size_t i = 0; i < run.checks.size(); ++i) {
      const std::string rel = "figures/" + run.checks[i].name + ".png";
      if (std::filesystem::exists(dir / rel)) files.figures[i] = rel;
    }
  }
  io::write_text_file_atomically(dir / "validation.md", validation_markdown(run, files.figures));
  io::write_text_file_atomically(dir / "validation.html", validation_html(run, files.figures));
  return files;
}

}  // namespace fingerbench::validate
