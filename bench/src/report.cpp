#include "fingerbench/bench/report.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/io/files.hpp"

extern char** environ;

namespace fingerbench::bench {
namespace {

struct Accumulator {
  int trials = 0, errors = 0, success = 0, stop = 0, drop = 0, timeouts = 0;
  std::vector<double> slip, goal, peak;
  double readjustments = 0.0;
  void add(const std::string& outcome, double slip_mm, double goal_mm, double peak_kpa,
           double readj) {
    if (outcome == "error") {
      ++errors;
      return;
    }
    ++trials;
    if (outcome == "completed") {
      ++success;
    } else if (outcome == "weak_contact_stop" || outcome == "pressure_change_stop") {
      ++stop;
    } else if (outcome == "dropped") {
      ++drop;
    } else {
      ++timeouts;
    }
    slip.push_back(slip_mm);
    goal.push_back(goal_mm);
    peak.push_back(peak_kpa);
    readjustments += readj;
  }
  GroupSummary summary(std::string policy, std::string object, std::string friction) const {
    GroupSummary g;
    g.policy = std::move(policy);
    g.object = std::move(object);
    g.friction = std::move(friction);
    g.trials = trials;
    g.errors = errors;
    g.success = wilson_interval(success, trials);
    g.stop = wilson_interval(stop, trials);
    g.drop = wilson_interval(drop, trials);
    g.timeouts = timeouts;
    g.median_slip_mm = median(slip);
    g.median_goal_error_mm = median(goal);
    g.median_peak_pressure_kpa = median(peak);
    g.mean_readjustments = trials > 0 ? readjustments / trials : 0.0;
    return g;
  }
};

// Numbers sort numerically, before any text.
bool friction_less(const std::string& a, const std::string& b) {
  double x = 0.0, y = 0.0;
  const bool xa = std::from_chars(a.data(), a.data() + a.size(), x).ec == std::errc{};
  const bool yb = std::from_chars(b.data(), b.data() + b.size(), y).ec == std::errc{};
  if (xa && yb && x != y) return x < y;
  if (xa != yb) return xa;
  return a < b;
}

// Friction levels for the tables: the values themselves, or for a numeric axis with more than
// kMaxLevels distinct values (a random axis) kBins equal-width bins labelled "lo–hi". The
// plots (results/report/plots.py) bin the same way.
constexpr std::size_t kMaxLevels = 12;
constexpr int kBins = 10;

std::function<std::string(const std::string&)> friction_binning(
    const std::vector<std::string>& values) {
  std::set<std::string> distinct(values.begin(), values.end());
  auto identity = [](const std::string& v) { return v; };
  if (distinct.size() <= kMaxLevels) return identity;
  std::vector<double> numbers;
  for (const auto& v : distinct) {
    double x = 0.0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (ec != std::errc{} || end != v.data() + v.size()) return identity;
    numbers.push_back(x);
  }
  const auto [lo_it, hi_it] = std::minmax_element(numbers.begin(), numbers.end());
  const double lo = *lo_it;
  const double width = (*hi_it - lo) / kBins > 0.0 ? (*hi_it - lo) / kBins : 1.0;
  return [lo, width](const std::string& v) {
    const double x = std::stod(v);
    const int k = std::min(kBins - 1, static_cast<int>((x - lo) / width));
    char text[64];
    std::snprintf(text, sizeof text, "%.3g–%.3g", lo + k * width, lo + (k + 1) * width);
    return std::string(text);
  };
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

std::string rate(const Proportion& p) {
  return fixed(100.0 * p.estimate, 1) + " [" + fixed(100.0 * p.low, 1) + ", " +
         fixed(100.0 * p.high, 1) + "]";
}

std::vector<std::string> group_header(bool detailed) {
  std::vector<std::string> h{"policy"};
  if (detailed) {
    h.emplace_back("object");
    h.emplace_back("friction");
  }
  for (const char* c : {"n", "success % [95 % CI]", "stop % [95 % CI]", "drop % [95 % CI]",
                        "timeouts", "errors", "median slip (mm)", "median goal error (mm)",
                        "median peak pressure (kPa)", "readjustments / trial"}) {
    h.emplace_back(c);
  }
  return h;
}

std::vector<std::string> group_row(const GroupSummary& g, bool detailed) {
  std::vector<std::string> r{g.policy};
  if (detailed) {
    r.push_back(g.object);
    r.push_back(g.friction.empty() ? "–" : g.friction);
  }
  r.push_back(std::to_string(g.trials));
  r.push_back(rate(g.success));
  r.push_back(rate(g.stop));
  r.push_back(rate(g.drop));
  r.push_back(std::to_string(g.timeouts));
  r.push_back(std::to_string(g.errors));
  r.push_back(fixed(g.median_slip_mm, 2));
  r.push_back(fixed(g.median_goal_error_mm, 2));
  r.push_back(fixed(g.median_peak_pressure_kpa, 1));
  r.push_back(fixed(g.mean_readjustments, 2));
  return r;
}

std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) {
      std::string cell = c;
      std::replace(cell.begin(), cell.end(), '|', '/');
      s += " " + cell + " |";
    }
    return s + "\n";
  };
  // Text columns (policy, object) left, numbers right.
  std::string out = line(header) + "|";
  for (const auto& h : header) out += h == "policy" || h == "object" ? " --- |" : " ---: |";
  out += "\n";
  for (const auto& r : rows) out += line(r);
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table>\n<thead><tr>";
  for (const auto& h : header) out += "<th>" + html_escape(h) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    out += "<tr>";
    for (const auto& c : r) out += "<td>" + html_escape(c) + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

std::vector<std::vector<std::string>> group_rows(const std::vector<GroupSummary>& groups,
                                                 bool detailed) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& g : groups) rows.push_back(group_row(g, detailed));
  return rows;
}

std::vector<std::string> experiment_header() {
  return {"run",          "shard", "jobs", "status",   "started", "finished",
          "git revision", "host",  "CPU",  "compiler", "Bullet",  "fingerbench"};
}

std::vector<std::vector<std::string>> experiment_rows(const ReportData& d) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& e : d.experiments) {
    rows.push_back({std::to_string(e.id), e.shard, std::to_string(e.jobs), e.status, e.started_at,
                    e.finished_at.empty() ? "–" : e.finished_at, e.git_revision, e.host,
                    e.cpu_model, e.compiler, e.bullet_version, e.fingerbench_version});
  }
  return rows;
}

std::string summary_line(const ReportData& d) {
  return "Sweep **" + d.identity.name + "** (plan " + d.identity.plan_hash +
         "): " + std::to_string(d.stored_trials) + " of " + std::to_string(d.identity.plan_trials) +
         " trials stored, from `" + d.database + "`.";
}

constexpr const char* kDefinitions =
    "Success: the task completed (outcome `completed`). Stop: the policy stopped the task "
    "(`weak_contact_stop` or `pressure_change_stop`). Drop: the object fell (`dropped`). "
    "Errors: trials that threw (e.g. the planner could not reach the object); they are not "
    "counted in n, the rates or the medians. "
    "Intervals are 95 % Wilson score intervals. Peak pressure: the highest maximum pressure "
    "of any finger during the trial.";

std::vector<Plot> read_manifest(const std::filesystem::path& file) {
  std::vector<Plot> plots;
  std::ifstream in(file);
  if (!in) return plots;
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_array()) return plots;
  for (const auto& p : j) {
    plots.push_back({"plots/" + p.value("file", std::string()), p.value("title", std::string()),
                     p.value("caption", std::string())});
  }
  return plots;
}

// Runs argv without a shell; returns the exit status (or -1 when it could not start).
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::filesystem::path default_plot_script() {
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0') {
    return std::filesystem::path(env) / "results/report/plots.py";
  }
  return std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "results/report/plots.py";
}

ReportData compute_report(const std::filesystem::path& db_path) {
  auto store = ResultsStore::open(db_path);
  const Database& db = store.database();
  ReportData d;
  d.database = db_path.string();
  d.identity = store.identity();
  d.stored_trials = store.trial_count();
  {
    Statement q(
        db,
        "SELECT id, shard_index || '/' || shard_count, jobs, git_revision, host, cpu_model, "
        "compiler, bullet_version, fingerbench_version, started_at, finished_at, status "
        "FROM experiments ORDER BY id");
    while (q.step()) {
      ExperimentSummary e;
      e.id = q.int64(0);
      e.shard = q.text(1);
      e.jobs = static_cast<int>(q.int64(2));
      e.git_revision = q.text(3);
      e.host = q.text(4);
      e.cpu_model = q.text(5);
      e.compiler = q.text(6);
      e.bullet_version = q.text(7);
      e.fingerbench_version = q.text(8);
      e.started_at = q.text(9);
      e.finished_at = q.text(10);
      e.status = q.text(11);
      d.experiments.push_back(std::move(e));
    }
  }

  struct Row {
    std::string policy, object, friction, outcome;
    double slip, goal, peak, readjustments;
  };
  std::vector<Row> rows;
  Statement q(db,
              "SELECT t.policy, t.object, coalesce((SELECT p.value FROM trial_params p WHERE "
              "p.trial_index = t.trial_index AND p.key = 'object.friction'), CAST(CASE WHEN "
              "json_valid(t.params_json) AND json_type(t.params_json, '$.object') = 'object' THEN "
              "json_extract(t.params_json, '$.object.friction') END AS TEXT), ''), t.outcome, "
              "t.slip_mm, t.goal_error_mm, max(t.max_pressure_kpa_f1, t.max_pressure_kpa_f2, "
              "t.max_pressure_kpa_f3), t.readjustments_f1 + t.readjustments_f2 + "
              "t.readjustments_f3 FROM trials t ORDER BY t.trial_index");
  while (q.step()) {
    rows.push_back(
        {q.text(0), q.text(1), q.text(2), q.text(3), q.real(4), q.real(5), q.real(6), q.real(7)});
  }
  std::vector<std::string> all_frictions;
  for (const auto& r : rows) all_frictions.push_back(r.friction);
  const auto friction_level = friction_binning(all_frictions);

  std::vector<std::string> policies, objects;  // in order of first appearance
  std::map<std::string, Accumulator> per_policy;
  std::map<std::tuple<std::string, std::string, std::string>, Accumulator> per_group;
  for (const auto& r : rows) {
    if (std::find(policies.begin(), policies.end(), r.policy) == policies.end()) {
      policies.push_back(r.policy);
    }
    if (std::find(objects.begin(), objects.end(), r.object) == objects.end()) {
      objects.push_back(r.object);
    }
    per_policy[r.policy].add(r.outcome, r.slip, r.goal, r.peak, r.readjustments);
    per_group[{r.policy, r.object, friction_level(r.friction)}].add(r.outcome, r.slip, r.goal,
                                                                    r.peak, r.readjustments);
  }
  for (const auto& p : policies) d.by_policy.push_back(per_policy.at(p).summary(p, "", ""));
  for (const auto& p : policies) {
    for (const auto& o : objects) {
      std::vector<std::string> frictions;
      for (const auto& [key, acc] : per_group) {
        if (std::get<0>(key) == p && std::get<1>(key) == o) frictions.push_back(std::get<2>(key));
      }
      std::sort(frictions.begin(), frictions.end(), friction_less);
      for (const auto& f : frictions) {
        d.by_policy_object_friction.push_back(per_group.at({p, o, f}).summary(p, o, f));
      }
    }
  }
  return d;
}

std::string report_markdown(const ReportData& d, const std::vector<Plot>& plots) {
  std::ostringstream out;
  out << "# fingerbench report: " << d.identity.name << "\n\n" << summary_line(d) << "\n\n";
  if (!d.identity.swept_keys.empty()) {
    out << "Swept keys: ";
    for (std::size_t i = 0; i < d.identity.swept_keys.size(); ++i) {
      out << (i ? ", " : "") << "`" << d.identity.swept_keys[i] << "`";
    }
    out << ".\n\n";
  }
  out << kDefinitions << "\n\n## By policy\n\n"
      << markdown_table(group_header(false), group_rows(d.by_policy, false))
      << "\n## By policy, object and friction\n\n"
      << markdown_table(group_header(true), group_rows(d.by_policy_object_friction, true));
  if (!plots.empty()) {
    out << "\n## Plots\n";
    for (const auto& p : plots) {
      out << "\n### " << p.title << "\n\n![" << p.title << "](" << p.file << ")\n\n"
          << p.caption << "\n";
    }
  }
  out << "\n## Runs (provenance)\n\n" << markdown_table(experiment_header(), experiment_rows(d));
  return out.str();
}

std::string report_html(const ReportData& d, const std::vector<Plot>& plots) {
  std::ostringstream out;
  const auto title = html_escape("fingerbench report: " + d.identity.name);
  const std::string summary = "Sweep <b>" + html_escape(d.identity.name) + "</b> (plan " +
                              d.identity.plan_hash + "): " + std::to_string(d.stored_trials) +
                              " of " + std::to_string(d.identity.plan_trials) +
                              " trials stored, from <code>" + html_escape(d.database) + "</code>.";
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << title
      << "</title>\n<style>\nbody{font-family:sans-serif;max-width:1200px;margin:2em auto;"
         "padding:0 1em;color:#222}\ntable{border-collapse:collapse;margin:1em 0;font-size:90%}\n"
         "th,td{border:1px solid #ccc;padding:3px 8px;text-align:right}\n"
         "th:first-child,td:first-child{text-align:left}\nthead{background:#eee}\n"
         "img{max-width:100%;border:1px solid #ddd}\n</style>\n</head>\n<body>\n<h1>"
      << title << "</h1>\n<p>" << summary << "</p>\n<p>" << html_escape(kDefinitions)
      << "</p>\n<h2>By policy</h2>\n"
      << html_table(group_header(false), group_rows(d.by_policy, false))
      << "<h2>By policy, object and friction</h2>\n"
      << html_table(group_header(true), group_rows(d.by_policy_object_friction, true));
  if (!plots.empty()) {
    out << "<h2>Plots</h2>\n";
    for (const auto& p : plots) {
      out << "<h3>" << html_escape(p.title) << "</h3>\n<figure><img src=\"" << html_escape(p.file)
          << "\" alt=\"" << html_escape(p.title) << "\"><figcaption>" << html_escape(p.caption)
          << "</figcaption></figure>\n";
    }
  }
  out << "<h2>Runs (provenance)</h2>\n"
      << html_table(experiment_header(), experiment_rows(d)) << "</body>\n</html>\n";
  return out.str();
}

ReportData write_report(const std::filesystem::path& db, const std::filesystem::path& out_dir,
                        ReportOptions& options) {
  const auto data = compute_report(db);  // fails before anything is written on a bad database
  std::filesystem::create_directories(out_dir);
  std::vector<Plot> plots;
  if (options.plots) {
    const auto script = options.script.empty() ? default_plot_script() : options.script;
    const auto plot_dir = out_dir / "plots";
    const auto manifest = plot_dir / "plots.json";
    std::filesystem::create_directories(plot_dir);
    const int status = run_program({options.python.string(), script.string(), db.string(), "--out",
                                    plot_dir.string(), "--manifest", manifest.string()});
    if (status == 0) {
      plots = read_manifest(manifest);
    } else {
      options.plot_warning = script.string() + " failed (exit status " + std::to_string(status) +
                             " with " + options.python.string() + "); the report has no plots";
    }
  }
  io::write_text_file_atomically(out_dir / "report.md", report_markdown(data, plots));
  io::write_text_file_atomically(out_dir / "report.html", report_html(data, plots));
  return data;
}

}  // namespace fingerbench::bench
