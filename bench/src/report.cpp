#include "fingerbench/bench/report.hpp"
#include "fingerbench/bench/report_document.hpp"
#include "fingerbench/bench/tables.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/subprocess.hpp"
#include "fingerbench/io/files.hpp"

namespace fingerbench::bench {
namespace {

struct Accumulator {
  int trials = 0, errors = 0, success = 0, stop = 0, drop = 0, timeouts = 0, faults = 0;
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
    } else if (is_stop_outcome(outcome)) {
      ++stop;
    } else if (outcome == "dropped") {
      ++drop;
    } else if (outcome == "fault") {
      ++faults;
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
    g.faults = faults;
    g.median_slip_mm = median(slip);
    g.median_goal_error_mm = median(goal);
    g.median_peak_pressure_kpa = median(peak);
    g.mean_readjustments = trials > 0 ? readjustments / trials : 0.0;
    return g;
  }
};

struct StopAccumulator {
  int stops = 0, evaluated = 0, justified = 0, not_evaluated = 0, not_asked = 0, dropped = 0;
  std::vector<double> slip;
  void add(std::optional<std::int64_t> was_evaluated, bool was_justified,
           const std::string& counterfactual_outcome, double counterfactual_slip_mm) {
    ++stops;
    if (!was_evaluated) {
      ++not_asked;
    } else if (*was_evaluated == 0) {
      ++not_evaluated;
    } else {
      ++evaluated;
      justified += was_justified ? 1 : 0;
      dropped += counterfactual_outcome == "dropped" ? 1 : 0;
      slip.push_back(counterfactual_slip_mm);
    }
  }
  StopQualitySummary summary(std::string policy, std::string object) const {
    StopQualitySummary s;
    s.policy = std::move(policy);
    s.object = std::move(object);
    s.stops = stops;
    s.evaluated = evaluated;
    s.not_evaluated = not_evaluated;
    s.not_asked = not_asked;
    s.justified = wilson_interval(justified, evaluated);
    s.unjustified = evaluated - justified;
    s.counterfactual_dropped = dropped;
    s.median_counterfactual_slip_mm = median(slip);
    return s;
  }
};

// Notes differ in their event numbers ("diverged at event 12"); grouped with the numbers as N.
std::string note_kind(const std::string& note) {
  std::string kind;
  for (std::size_t i = 0; i < note.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(note[i])) == 0) {
      kind += note[i];
    } else if (i == 0 || std::isdigit(static_cast<unsigned char>(note[i - 1])) == 0) {
      kind += 'N';
    }
  }
  return kind;
}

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

// "success % [95 % CI]" with no-break spaces: a narrow column breaks before the interval note,
// not inside it.
std::string with_ci(const char* rate) { return std::string(rate) + "\u00a0% [95\u00a0%\u00a0CI]"; }

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// "52.8 [37.0–68.0]": compact, and without a space inside the interval to break it at.
std::string rate(const Proportion& p) {
  return fixed(100.0 * p.estimate, 1) + " [" + fixed(100.0 * p.low, 1) + "–" +
         fixed(100.0 * p.high, 1) + "]";
}

// The first section: the rates against the swept planner error and path length; its tables come
// after every figure.
constexpr const char* kOutcomeAxesTitle = "Outcomes against planner error and path length";
constexpr const char* kAxisTablesTitle = "Rates against planner error and path length";
constexpr const char* kHeatmapsTitle = "Outcomes per policy and swept axis";
constexpr const char* kOtherPlotsTitle = "More plots";

std::string axis_caption(const OutcomeAxes& a) {
  std::string text =
      "Success, stop and drop rates per policy against each axis, pooled over every other axis "
      "and the seeds; 95 % Wilson intervals; n excludes errors. The same rates are in "
      "outcome_axes.json.";
  for (const auto& note : a.notes) text += " Not shown: " + note + ".";
  return text;
}

// `level`: the axis' column (its unit); empty for the one-cell baseline table, whose title says
// which cell.
std::vector<std::string> axis_header(const std::string& level) {
  std::vector<std::string> h{"policy"};
  if (!level.empty()) h.push_back(level);
  for (auto c : {std::string("n"), with_ci("success"), with_ci("stop"), with_ci("drop"),
                 std::string("errors")})
    h.push_back(std::move(c));
  return h;
}

std::vector<std::vector<std::string>> axis_rows(const std::vector<AxisRate>& rates,
                                                bool with_level) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : rates) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", r.value);
    std::vector<std::string> row{r.policy};
    if (with_level) row.emplace_back(value);
    for (auto cell : {std::to_string(r.trials), rate(r.success), rate(r.stop), rate(r.drop),
                      std::to_string(r.errors)})
      row.push_back(std::move(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The tables of the first section: (title, header, rows), one per axis and the baseline.
struct AxisTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<AxisTable> axis_tables(const OutcomeAxes& a) {
  std::vector<AxisTable> tables;
  for (const auto& axis : a.axes) {
    tables.push_back(
        {"By " + axis_title(axis), axis_header(axis.unit), axis_rows(axis.rates, true)});
  }
  if (!a.baseline.empty()) {
    tables.push_back(
        {"At " + a.baseline.front().level, axis_header(""), axis_rows(a.baseline, false)});
  }
  return tables;
}

const Plot* outcome_axes_plot(const std::vector<Plot>& plots) {
  const auto it = std::find_if(plots.begin(), plots.end(), [](const Plot& p) {
    return p.file == "plots/" + std::string(kOutcomeAxesPlot);
  });
  return it == plots.end() ? nullptr : &*it;
}

std::vector<std::string> group_header(bool detailed) {
  std::vector<std::string> h{"policy"};
  if (detailed) {
    h.emplace_back("object");
    h.emplace_back("friction");
  }
  h.emplace_back("n");
  for (const char* c : {"success", "stop", "drop"}) h.push_back(with_ci(c));
  for (const char* c :
       {"timeouts", "faults", "errors", "median slip (mm)", "median goal error (mm)",
        "median peak pressure (kPa)", "readjustments / trial"})
    h.emplace_back(c);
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
  r.push_back(std::to_string(g.faults));
  r.push_back(std::to_string(g.errors));
  r.push_back(fixed(g.median_slip_mm, 2));
  r.push_back(fixed(g.median_goal_error_mm, 2));
  r.push_back(fixed(g.median_peak_pressure_kpa, 1));
  r.push_back(fixed(g.mean_readjustments, 2));
  return r;
}

std::vector<std::vector<std::string>> group_rows(const std::vector<GroupSummary>& groups,
                                                 bool detailed) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& g : groups) rows.push_back(group_row(g, detailed));
  return rows;
}

std::vector<std::string> stop_header(bool detailed) {
  std::vector<std::string> h{"policy"};
  if (detailed) h.emplace_back("object");
  h.emplace_back("stops");
  h.emplace_back("evaluated");
  h.push_back(with_ci("justified"));
  for (const char* c : {"justified", "unjustified", "counterfactual drops",
                        "median counterfactual slip (mm)", "not evaluated", "not asked"})
    h.emplace_back(c);
  return h;
}

std::vector<std::vector<std::string>> stop_rows(const std::vector<StopQualitySummary>& groups,
                                                bool detailed) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& g : groups) {
    std::vector<std::string> r{g.policy};
    if (detailed) r.push_back(g.object);
    r.push_back(std::to_string(g.stops));
    r.push_back(std::to_string(g.evaluated));
    r.push_back(g.evaluated > 0 ? rate(g.justified) : "–");
    r.push_back(std::to_string(g.justified.successes));
    r.push_back(std::to_string(g.unjustified));
    r.push_back(std::to_string(g.counterfactual_dropped));
    r.push_back(fixed(g.median_counterfactual_slip_mm, 2));
    r.push_back(std::to_string(g.not_evaluated));
    r.push_back(std::to_string(g.not_asked));
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string stop_explanation(const ReportData& d) {
  std::string rules;
  for (const auto& r : d.stop_rules) rules += (rules.empty() ? "" : "; ") + r;
  return "Every stop (`weak_contact_stop`, `pressure_change_stop`) is re-run as a counterfactual: "
         "the same trial (scenario, parameters, seed) with the policy's stop-free variant, "
         "bit-identical up to the stop frame, where it goes on instead of stopping. A stop is "
         "**justified** when the counterfactual " +
         (rules.empty() ? std::string("dropped the object or slipped beyond the tolerance")
                        : "met the rule \"" + rules + "\"") +
         "; otherwise it was **unjustified** (the object would have been kept). Justified % is "
         "over the evaluated stops, with 95 % Wilson intervals. Not evaluated: the policy has no "
         "stop-free variant with an identical prefix, or the counterfactual diverged before the "
         "stop. Not asked: the sweep ran with stop quality off.";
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
    "Faults: the hand reported a fault and the task ended safely (`fault`). "
    "Errors: trials that threw (e.g. the planner could not reach the object); they are not "
    "counted in n, the rates or the medians. "
    "Intervals are 95 % Wilson score intervals. Peak pressure: the highest maximum pressure "
    "of any finger during the trial.";

constexpr const char* kFigureIntro =
    "The layout of the paper's Figure 6 for a few trials: motor counts against time at the top, "
    "each finger's maximum pressure in the middle with its readjustment (dashed) and safety "
    "(dotted) thresholds, readjustments (triangles) and the stop (red cross), and below the "
    "object's displacement relative to the fingertips' centroid from the task's start (not drawn "
    "for series stored before results schema 4, which kept no fingertip positions). Chosen in plan "
    "order: the first stop of each policy, then the first completed trial, then the first drop "
    "(or the trials given with `--figure-trial`).";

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

void add_stop_quality(const Database& db, const std::vector<std::string>& policies,
                      const std::vector<std::string>& objects, ReportData& d) {
  std::map<std::string, StopAccumulator> per_policy;
  std::map<std::pair<std::string, std::string>, StopAccumulator> per_object;
  std::set<std::string> rules;
  std::map<std::string, int> notes;
  Statement q(db,
              "SELECT policy, object, stop_evaluated, stop_justified, counterfactual_outcome, "
              "counterfactual_slip_mm, stop_rule, stop_note FROM trials WHERE outcome IN "
              "('weak_contact_stop', 'pressure_change_stop') ORDER BY trial_index");
  while (q.step()) {
    const std::optional<std::int64_t> evaluated =
        q.is_null(2) ? std::nullopt : std::optional<std::int64_t>(q.int64(2));
    const bool justified = !q.is_null(3) && q.int64(3) != 0;
    per_policy[q.text(0)].add(evaluated, justified, q.text(4), q.real(5));
    per_object[{q.text(0), q.text(1)}].add(evaluated, justified, q.text(4), q.real(5));
    if (!q.is_null(6)) rules.insert(q.text(6));
    if (evaluated && *evaluated == 0) ++notes[note_kind(q.text(7))];
  }
  for (const auto& p : policies) {
    const auto it = per_policy.find(p);
    d.stops_by_policy.push_back(it == per_policy.end() ? StopAccumulator{}.summary(p, "")
                                                       : it->second.summary(p, ""));
    for (const auto& o : objects) {
      if (const auto g = per_object.find({p, o}); g != per_object.end())
        d.stops_by_policy_object.push_back(g->second.summary(p, o));
    }
  }
  d.stop_rules.assign(rules.begin(), rules.end());
  d.stop_notes.assign(notes.begin(), notes.end());
  std::stable_sort(d.stop_notes.begin(), d.stop_notes.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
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
  add_stop_quality(db, policies, objects, d);
  d.outcome_axes = outcome_rates_by_axis(db, d.identity.swept_keys);
  return d;
}

ReportDocument report_document(const ReportData& d, const std::vector<Plot>& plots,
                               const std::vector<Figure>& figures) {
  ReportDocument doc;
  doc.title = "fingerbench report: " + d.identity.name;
  doc.paragraph(summary_line(d));
  if (!d.identity.swept_keys.empty()) {
    std::string keys;
    for (const auto& k : d.identity.swept_keys)
      keys += (keys.empty() ? "" : ", ") + ("`" + k + "`");
    doc.paragraph("Swept keys: " + keys + ".");
  }
  doc.paragraph(kDefinitions);

  // The figures first, then the tables behind them.
  const Plot* axes_plot = outcome_axes_plot(plots);
  doc.section(kOutcomeAxesTitle);
  if (!d.outcome_axes.skip_reason.empty()) {
    doc.paragraph("No figure: " + d.outcome_axes.skip_reason + ".");
  } else if (axes_plot != nullptr) {
    doc.image(axes_plot->file, axes_plot->title, axis_caption(d.outcome_axes));
  } else {
    doc.paragraph(
        "No figure (the report was drawn without plots); its rates are in the tables "
        "of the section \"" +
        std::string(kAxisTablesTitle) + "\".");
  }
  std::vector<const Plot*> heatmaps, others;
  for (const auto& p : plots) {
    if (&p == axes_plot) continue;
    (p.file.starts_with("plots/heatmap_") ? heatmaps : others).push_back(&p);
  }
  for (const auto& [title, group] :
       {std::pair{kHeatmapsTitle, &heatmaps}, std::pair{kOtherPlotsTitle, &others}}) {
    if (group->empty()) continue;
    doc.section(title);
    for (const Plot* p : *group) {
      doc.subsection(p->title);
      doc.image(p->file, p->title, p->caption);
    }
  }

  if (d.outcome_axes.skip_reason.empty()) {
    doc.section(kAxisTablesTitle);
    doc.paragraph(axis_caption(d.outcome_axes));
    for (auto& t : axis_tables(d.outcome_axes)) {
      doc.subsection(t.title);
      doc.table(std::move(t.header), std::move(t.rows));
    }
  }
  doc.section("By policy");
  doc.table(group_header(false), group_rows(d.by_policy, false));
  doc.section("By policy, object and friction");
  doc.table(group_header(true), group_rows(d.by_policy_object_friction, true));
  doc.section("Stop quality");
  doc.paragraph(stop_explanation(d));
  if (d.stops_by_policy_object.empty()) {
    doc.paragraph("No trial stopped.");
  } else {
    doc.subsection("By policy");
    doc.table(stop_header(false), stop_rows(d.stops_by_policy, false));
    doc.subsection("By policy and object");
    doc.table(stop_header(true), stop_rows(d.stops_by_policy_object, true));
    if (!d.stop_notes.empty()) {
      doc.paragraph("Why stops were not evaluated:");
      std::vector<std::string> items;
      for (const auto& [note, n] : d.stop_notes) items.push_back(std::to_string(n) + " × " + note);
      doc.bullets(std::move(items));
    }
  }
  if (!figures.empty()) {
    doc.section("Chosen trials (Figure 6 layout)");
    doc.paragraph(kFigureIntro);
    for (const auto& f : figures) {
      doc.subsection(f.title);
      doc.image(f.file, f.title, f.caption, f.replay,
                f.replay.empty() ? std::string() : "Open the 3-D replay");
    }
  }
  doc.section("Runs (provenance)");
  doc.table(experiment_header(), experiment_rows(d),
            {"shard", "status", "started", "finished", "git revision", "host", "CPU", "compiler",
             "Bullet", "fingerbench"});
  return doc;
}

std::string report_markdown(const ReportData& d, const std::vector<Plot>& plots,
                            const std::vector<Figure>& figures) {
  return render_markdown(report_document(d, plots, figures));
}

std::string report_html(const ReportData& d, const std::vector<Plot>& plots,
                        const std::vector<Figure>& figures) {
  return render_html(report_document(d, plots, figures));
}

ReportData write_report(const std::filesystem::path& db, const std::filesystem::path& out_dir,
                        ReportOptions& options) {
  const auto data = compute_report(db);  // fails before anything is written on a bad database
  std::filesystem::create_directories(out_dir);
  const auto axes_json = out_dir / "outcome_axes.json";
  io::write_text_file_atomically(axes_json, to_json(data.outcome_axes).dump(1) + "\n");
  std::vector<Plot> plots;
  if (options.plots) {
    const auto script = options.script.empty() ? default_plot_script() : options.script;
    const auto plot_dir = out_dir / "plots";
    const auto manifest = plot_dir / "plots.json";
    std::filesystem::create_directories(plot_dir);
    const int status = run_program({options.python.string(), script.string(), db.string(), "--out",
                                    plot_dir.string(), "--manifest", manifest.string(),
                                    "--outcome-axes", axes_json.string()});
    if (status == 0) {
      plots = read_manifest(manifest);
    } else {
      options.plot_warning = script.string() + " failed (exit status " + std::to_string(status) +
                             " with " + options.python.string() + "); the report has no plots";
    }
  }
  std::vector<Figure> figures;
  if (options.plots && options.figures.enabled) {
    FigureOptions figure_options = options.figures;
    figure_options.python = options.python;
    figures = write_figures(db, out_dir, figure_options, options.figure_warning);
  }
  io::write_text_file_atomically(out_dir / "report.md", report_markdown(data, plots, figures));
  io::write_text_file_atomically(out_dir / "report.html", report_html(data, plots, figures));
  return data;
}

}  // namespace fingerbench::bench
