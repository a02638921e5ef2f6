// determinism: a trial is a pure function of its request (README "Determinism": the same code on
// the same kind of CPU gives bit-identical results), so that a sweep's verdicts can be reproduced
// and do not depend on how it was run. Two kinds of cases:
//  * repeats: the same request run twice in this process (on two threads when --jobs > 1),
//    compared by determinism::compare_trials: summary (wall time aside), every series sample and
//    every event, bit for bit. The paper's three scenarios (Full, Quick; paper-box in Tiny) and
//    default-scenario trials with sensor noise and planner error (seeded);
//  * a sweep (a YAML in the scratch folder) run by `fingerbench sweep` as two child processes,
//    with --jobs 1 and --jobs 2, their databases compared by determinism::compare_databases
//    (every trial row, parameter, series sample and event).
// measured = the number of cases that are not identical; goal 0, tolerance 0.
#include <sqlite3.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <type_traits>

#include "checks.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/subprocess.hpp"
#include "fingerbench/validate/determinism.hpp"
#include "trials.hpp"

namespace fingerbench::validate {

namespace determinism {
namespace {

// Collects difference lines up to a limit, counting the rest.
class Differences {
 public:
  explicit Differences(std::size_t max_lines) : max_(std::max<std::size_t>(1, max_lines)) {}
  void add(std::string line) {
    ++count_;
    if (lines_.size() < max_) lines_.push_back(std::move(line));
  }
  std::vector<std::string> take() {
    if (count_ > max_) {
      lines_.resize(max_ - 1);
      lines_.push_back("... and " + std::to_string(count_ - (max_ - 1)) + " more differences");
    }
    return std::move(lines_);
  }

 private:
  std::size_t max_;
  std::size_t count_ = 0;
  std::vector<std::string> lines_;
};

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void compare_value(Differences& d, const std::string& where, double a, double b) {
  if (!same_bits(a, b)) d.add(where + ": " + exact(a) + " vs " + exact(b));
}
template <class T>
requires std::is_integral_v<T> || std::is_enum_v<T>
void compare_value(Differences& d, const std::string& where, T a, T b) {
  if (a != b)
    d.add(where + ": " + std::to_string(static_cast<long long>(a)) + " vs " +
          std::to_string(static_cast<long long>(b)));
}
void compare_value(Differences& d, const std::string& where, const std::string& a,
                   const std::string& b) {
  if (a != b) d.add(where + ": '" + a + "' vs '" + b + "'");
}
template <class T, std::size_t N>
void compare_value(Differences& d, const std::string& where, const std::array<T, N>& a,
                   const std::array<T, N>& b) {
  for (std::size_t i = 0; i < N; ++i)
    compare_value(d, where + "[" + std::to_string(i) + "]", a[i], b[i]);
}

std::string short_text(const nlohmann::json& j) {
  std::string s = j.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

void compare_summaries(Differences& d, const sim::TrialResult& a, const sim::TrialResult& b) {
  nlohmann::json ja = sim::summary_json(a), jb = sim::summary_json(b);
  ja.erase("wall_time_s");
  jb.erase("wall_time_s");
  // The text holds every double to its last bit (nlohmann writes the shortest exact form).
  if (ja.dump() == jb.dump()) return;
  const nlohmann::json patch = nlohmann::json::diff(ja, jb);
  if (patch.empty()) {
    d.add("summary: the JSON texts differ (a sign of zero or a NaN)");
    return;
  }
  for (const nlohmann::json& op : patch) {
    const nlohmann::json::json_pointer at(op.at("path").get<std::string>());
    const std::string left = ja.contains(at) ? short_text(ja.at(at)) : "(none)";
    const std::string right = jb.contains(at) ? short_text(jb.at(at)) : "(none)";
    d.add("summary" + at.to_string() + ": " + left + " vs " + right);
  }
}

}  // namespace

std::vector<std::string> compare_trials(const sim::TrialResult& a, const sim::TrialResult& b,
                                        std::size_t max_lines) {
  Differences d(max_lines);
  compare_summaries(d, a, b);
  if (a.series.size() != b.series.size())
    d.add("series: " + std::to_string(a.series.size()) + " vs " + std::to_string(b.series.size()) +
          " samples");
  for (std::size_t i = 0; i < std::min(a.series.size(), b.series.size()); ++i) {
    const sim::SeriesSample& x = a.series[i];
    const sim::SeriesSample& y = b.series[i];
    const std::string at = "series[" + std::to_string(i) + "].";
    compare_value(d, at + "time_s", x.time_s, y.time_s);
    compare_value(d, at + "counts", x.counts, y.counts);
    compare_value(d, at + "target_counts", x.target_counts, y.target_counts);
    compare_value(d, at + "max_pressure_kpa", x.max_pressure_kpa, y.max_pressure_kpa);
    compare_value(d, at + "object_pose", x.object_pose, y.object_pose);
    compare_value(d, at + "proximal_force_n", x.proximal_force_n, y.proximal_force_n);
    compare_value(d, at + "distal_force_n", x.distal_force_n, y.distal_force_n);
    compare_value(d, at + "torque_limit_nm", x.torque_limit_nm, y.torque_limit_nm);
    compare_value(d, at + "inner_mass_in_object_m", x.inner_mass_in_object_m,
                  y.inner_mass_in_object_m);
    compare_value(d, at + "phase", x.phase, y.phase);
  }
  if (a.events.size() != b.events.size())
    d.add("events: " + std::to_string(a.events.size()) + " vs " + std::to_string(b.events.size()));
  for (std::size_t i = 0; i < std::min(a.events.size(), b.events.size()); ++i) {
    const core::Event& x = a.events[i];
    const core::Event& y = b.events[i];
    const std::string at = "events[" + std::to_string(i) + "].";
    compare_value(d, at + "time_s", x.time_s, y.time_s);
    compare_value(d, at + "seq", x.seq, y.seq);
    compare_value(d, at + "waypoint", x.waypoint, y.waypoint);
    compare_value(d, at + "finger", x.finger, y.finger);
    compare_value(d, at + "action", x.action, y.action);
    compare_value(d, at + "reason", x.reason, y.reason);
    compare_value(d, at + "pressures_kpa", x.pressures_kpa, y.pressures_kpa);
    compare_value(d, at + "value", x.value, y.value);
  }
  return d.take();
}

namespace {

// A column's value as stored, to compare bit for bit and to show.
struct Cell {
  int type = SQLITE_NULL;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;  // TEXT and BLOB bytes
  bool operator==(const Cell& o) const {
    return type == o.type && integer == o.integer && same_bits(real, o.real) && text == o.text;
  }
  std::string show() const {
    switch (type) {
      case SQLITE_NULL:
        return "NULL";
      case SQLITE_INTEGER:
        return std::to_string(integer);
      case SQLITE_FLOAT:
        return exact(real);
      default:
        return "'" + (text.size() > 60 ? text.substr(0, 57) + "..." : text) + "'";
    }
  }
};

Cell read_cell(const bench::Statement& q, int column) {
  sqlite3_stmt* s = q.handle();
  Cell c;
  c.type = sqlite3_column_type(s, column);
  if (c.type == SQLITE_INTEGER) {
    c.integer = sqlite3_column_int64(s, column);
  } else if (c.type == SQLITE_FLOAT) {
    c.real = sqlite3_column_double(s, column);
  } else if (c.type == SQLITE_TEXT || c.type == SQLITE_BLOB) {
    const void* bytes = c.type == SQLITE_TEXT
                            ? static_cast<const void*>(sqlite3_column_text(s, column))
                            : sqlite3_column_blob(s, column);
    const int n = sqlite3_column_bytes(s, column);
    if (bytes != nullptr && n > 0) c.text.assign(static_cast<const char*>(bytes), std::size_t(n));
  }
  return c;
}

struct Table {
  const char* name;
  const char* key;  // ORDER BY, and the columns that name a row in a difference
};
constexpr Table kTables[] = {{"trials", "trial_index"},
                             {"trial_params", "trial_index, key"},
                             {"trial_series", "trial_index, sample"},
                             {"trial_events", "trial_index, event"}};
// Columns that differ between identical runs: when and by which run a trial was stored.
const std::set<std::string> kIgnoredColumns{"experiment_id", "wall_time_s", "physics_wall_s",
                                            "counterfactual_wall_s"};

void compare_table(Differences& d, const bench::Database& da, const bench::Database& db,
                   const Table& table) {
  const std::string sql = std::string("SELECT * FROM ") + table.name + " ORDER BY " + table.key;
  bench::Statement qa(da, sql), qb(db, sql);
  const int columns = qa.column_count();
  if (columns != qb.column_count()) {
    d.add(std::string(table.name) + ": " + std::to_string(columns) + " vs " +
          std::to_string(qb.column_count()) + " columns");
    return;
  }
  std::vector<std::string> names;
  for (int c = 0; c < columns; ++c) names.push_back(qa.column_name(c));
  std::set<std::string> keys;
  {
    std::istringstream in(table.key);
    for (std::string k; std::getline(in >> std::ws, k, ',');) keys.insert(k);
  }
  std::vector<int> key_columns;
  for (int c = 0; c < columns; ++c)
    if (keys.count(names[static_cast<std::size_t>(c)]) != 0) key_columns.push_back(c);
  std::int64_t rows_a = 0, rows_b = 0;
  for (;;) {
    const bool has_a = qa.step();
    const bool has_b = qb.step();
    rows_a += has_a;
    rows_b += has_b;
    if (!has_a || !has_b) {
      while (has_a && qa.step()) ++rows_a;
      while (has_b && qb.step()) ++rows_b;
      break;
    }
    std::string row = std::string(table.name) + "[";
    for (std::size_t k = 0; k < key_columns.size(); ++k)
      row += (k ? ", " : "") + names[static_cast<std::size_t>(key_columns[k])] + " " +
             read_cell(qa, key_columns[k]).show();
    row += "]";
    for (int c = 0; c < columns; ++c) {
      const std::string& name = names[static_cast<std::size_t>(c)];
      if (kIgnoredColumns.count(name) != 0) continue;
      if (name != qb.column_name(c)) {
        d.add(std::string(table.name) + ": column " + name + " vs " + qb.column_name(c));
        return;
      }
      const Cell x = read_cell(qa, c), y = read_cell(qb, c);
      if (!(x == y)) d.add(row + "." + name + ": " + x.show() + " vs " + y.show());
    }
  }
  if (rows_a != rows_b)
    d.add(std::string(table.name) + ": " + std::to_string(rows_a) + " vs " +
          std::to_string(rows_b) + " rows");
}

}  // namespace

std::vector<std::string> compare_databases(const std::filesystem::path& a,
                                           const std::filesystem::path& b, std::size_t max_lines) {
  const bench::Database da(a, bench::Database::Mode::ReadOnly);
  const bench::Database db(b, bench::Database::Mode::ReadOnly);
  Differences d(max_lines);
  for (const Table& t : kTables) compare_table(d, da, db, t);
  return d.take();
}

CheckResult evaluate(std::span<const CaseResult> cases) {
  CheckResult r;
  r.goal = 0.0;
  r.tolerance = 0.0;
  r.goal_text = "0 cases differ (bit for bit, wall times aside)";
  r.figure.kind = "bars";
  r.figure.title = "Repeated runs and --jobs 1 vs 2 sweeps: 0 = identical, 1 = differs";
  r.figure.xlabel = "case";
  r.figure.ylabel = "differs";
  r.figure.goal_band = {{kNaN, 0.5}};
  FigureSeries bars{"differs", {}, {}, {}, {}};
  r.table_header = {"case", "trials", "identical", "first difference"};
  nlohmann::json rows = nlohmann::json::array();
  int differing = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CaseResult& c = cases[i];
    const bool same = c.identical();
    differing += same ? 0 : 1;
    r.figure.categories.push_back(c.name);
    bars.x.push_back(static_cast<double>(i));
    bars.y.push_back(same ? 0.0 : 1.0);
    if (!c.error.empty()) {
      r.failures.push_back(c.name + ": could not run: " + c.error);
    } else if (!same) {
      std::string line = c.name + ": differs:";
      for (std::size_t k = 0; k < std::min<std::size_t>(3, c.differences.size()); ++k)
        line += (k ? "; " : " ") + c.differences[k];
      if (c.differences.size() > 3) line += "; ...";
      r.failures.push_back(line);
    }
    r.table_rows.push_back({c.name, std::to_string(c.trials),
                            !c.error.empty() ? "could not run"
                            : same           ? "yes"
                                             : "no",
                            !c.error.empty()        ? c.error
                            : c.differences.empty() ? ""
                                                    : c.differences.front()});
    nlohmann::json row = {{"case", c.name},
                          {"trials", c.trials},
                          {"identical", same},
                          {"differences", c.differences}};
    if (!c.error.empty()) row["error"] = c.error;
    rows.push_back(row);
  }
  r.figure.series.push_back(bars);
  if (cases.empty()) r.failures.push_back("no case was compared");
  r.details["cases"] = rows;
  r.measured = differing;
  r.measured_text =
      std::to_string(differing) + " of " + std::to_string(cases.size()) + " cases differ";
  r.passed = r.failures.empty();
  return r;
}

}  // namespace determinism

namespace {

struct RepeatCase {
  std::string name;
  std::string scenario;
  Overrides overrides;
  std::uint64_t seed = 0;
};

// Sensor noise and planner error, both drawn from the trial's seed.
Overrides noisy_default(const std::string& object, const std::string& policy, bool short_path) {
  Overrides o{{"object", object},
              {"policy", policy},
              {"sensor.noise_std_kpa", "0.3"},
              {"planner.bias_counts", "-20"},
              {"planner.noise_counts", "5"}};
  if (short_path) o.emplace_back("path.steps", "60");
  return o;
}

std::vector<RepeatCase> repeat_cases(const CheckContext& ctx) {
  std::vector<RepeatCase> cases;
  const std::vector<std::string> paper =
      ctx.tiny() ? std::vector<std::string>{"paper-box"}
                 : std::vector<std::string>{"paper-cylinder", "paper-sphere", "paper-box"};
  for (const std::string& s : paper) cases.push_back({s, s, {}, 0});
  struct Noisy {
    const char* object;
    const char* policy;
    std::uint64_t seed;
  };
  std::vector<Noisy> noisy{{"tin", "paper", 1}, {"tin", "open-loop", 2}, {"soda-can", "paper", 3}};
  if (ctx.scope == Scope::Quick) noisy.resize(2);
  if (ctx.tiny()) noisy.resize(1);
  for (const Noisy& n : noisy)
    cases.push_back(
        {std::string(n.object) + " " + n.policy + ", noise, seed " + std::to_string(n.seed),
         "default", noisy_default(n.object, n.policy, ctx.tiny()), n.seed});
  return cases;
}

// The sweep of the --jobs comparison: default-scenario trials with noise and planner error.
std::string sweep_yaml(const CheckContext& ctx, int& trials) {
  std::ostringstream y;
  y << "# Written by `fingerbench validate` (determinism): run with --jobs 1 and --jobs 2.\n"
    << "name: determinism\nscenario: default\nseed: 11\nseeds: 2\nrecord_series: true\n"
    << "stop_quality: " << (ctx.full() ? "true" : "false") << "\n"
    << "base:\n  sensor.noise_std_kpa: 0.3\n  planner.bias_counts: -20\n"
    << "  planner.noise_counts: 5\n";
  if (ctx.tiny()) {
    y << "  path.steps: 60\naxes:\n  - grid:\n      policy: [paper]\n";
    trials = 2;
  } else if (ctx.full()) {
    y << "axes:\n  - grid:\n      object: [tin, soda-can]\n      policy: [paper, open-loop]\n"
      << "      object.friction: [0.4, 0.8]\n";
    trials = 16;
  } else {
    y << "axes:\n  - grid:\n      object: [tin, soda-can]\n      policy: [paper, open-loop]\n";
    trials = 8;
  }
  return y.str();
}

determinism::CaseResult sweep_case(const CheckContext& ctx) {
  int trials = 0;
  const std::string yaml = sweep_yaml(ctx, trials);
  determinism::CaseResult c;
  c.name = "sweep (" + std::to_string(trials) + " trials) --jobs 1 vs 2";
  c.trials = trials;
  try {
    if (ctx.self_exe.empty())
      throw std::runtime_error("no fingerbench executable (CheckContext::self_exe) to run");
    std::filesystem::path dir = ctx.scratch_dir;
    const bool own_dir = dir.empty();
    if (own_dir)
      dir = std::filesystem::temp_directory_path() /
            ("fingerbench-determinism-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    // A folder of our own goes when the case is done; the CLI removes its scratch folder itself.
    struct RemoveOnExit {
      std::filesystem::path dir;
      ~RemoveOnExit() {
        std::error_code ignored;
        if (!dir.empty()) std::filesystem::remove_all(dir, ignored);
      }
    } cleanup{own_dir ? dir : std::filesystem::path()};
    const std::filesystem::path file = dir / "determinism-sweep.yaml";
    std::ofstream(file) << yaml;
    std::array<std::filesystem::path, 2> db;
    std::array<std::filesystem::path, 2> log;
    std::array<int, 2> status{-1, -1};
    std::array<std::string, 2> failure;
    const auto run = [&](std::size_t i) {
      const int jobs = static_cast<int>(i) + 1;
      db[i] = dir / ("determinism-jobs" + std::to_string(jobs) + ".sqlite");
      log[i] = dir / ("determinism-jobs" + std::to_string(jobs) + ".log");
      for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(db[i].string() + suffix);
      std::vector<std::string> args{"sweep", file.string(), "--jobs", std::to_string(jobs),
                                    "--out", db[i].string()};
      for (const auto& [k, v] : ctx.extra) args.insert(args.end(), {"--set", k + "=" + v});
      try {
        args.insert(args.begin(), ctx.self_exe.string());
        bench::ProgramOptions options;
        options.output = log[i];
        status[i] = bench::run_program(args, options);
      } catch (const std::exception& e) {
        failure[i] = e.what();
      }
    };
    ctx.say("sweep of " + std::to_string(trials) + " trials with --jobs 1 and --jobs 2");
    if (ctx.jobs >= 2) {
      std::thread second(run, 1);
      run(0);
      second.join();
    } else {
      run(0);
      run(1);
    }
    for (std::size_t i = 0; i < 2; ++i) {
      if (!failure[i].empty()) throw std::runtime_error(failure[i]);
      if (status[i] != 0)
        throw std::runtime_error("fingerbench sweep --jobs " + std::to_string(i + 1) +
                                 " exited with " + std::to_string(status[i]) + ": " +
                                 bench::last_line(log[i]));
    }
    // Two empty databases would be identical too: the trials must all be there, and real.
    {
      const bench::Database stored(db[0], bench::Database::Mode::ReadOnly);
      bench::Statement q(stored,
                         "SELECT COUNT(*), COALESCE(SUM(outcome = 'error'), 0), "
                         "(SELECT COUNT(*) FROM trial_series), COALESCE(MIN(error), '') "
                         "FROM trials");
      q.step();
      const std::int64_t rows = q.int64(0), errors = q.int64(1), samples = q.int64(2);
      if (rows != trials)
        throw std::runtime_error("the --jobs 1 database holds " + std::to_string(rows) + " of " +
                                 std::to_string(trials) + " trials");
      if (errors > 0)
        throw std::runtime_error(std::to_string(errors) + " trials threw, e.g. " + q.text(3));
      if (samples == 0) throw std::runtime_error("the databases hold no series");
      ctx.say("sweep databases: " + std::to_string(rows) + " trials, " + std::to_string(samples) +
              " series samples each");
    }
    c.differences = determinism::compare_databases(db[0], db[1]);
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  return c;
}

}  // namespace

CheckResult check_determinism(const CheckContext& ctx) {
  const std::vector<RepeatCase> repeats = repeat_cases(ctx);
  // Both runs of every case in one pool: with --jobs > 1 a case's two runs may share no thread.
  struct Run {
    sim::TrialResult result;
    std::string error;
  };
  const auto runs = parallel_map<Run>(ctx.jobs, 2 * repeats.size(), [&](std::size_t i) {
    const RepeatCase& c = repeats[i / 2];
    Run run;
    try {
      run.result = sim::run_trial(make_request(c.scenario, c.overrides, ctx, c.seed, true));
    } catch (const std::exception& e) {
      run.error = e.what();
    }
    return run;
  });
  std::vector<determinism::CaseResult> cases;
  for (std::size_t i = 0; i < repeats.size(); ++i) {
    const Run& first = runs[2 * i];
    const Run& second = runs[2 * i + 1];
    determinism::CaseResult c;
    c.name = repeats[i].name + " twice";
    c.trials = 1;
    if (!first.error.empty() || !second.error.empty())
      c.error = first.error.empty() ? second.error : first.error;
    else
      c.differences = determinism::compare_trials(first.result, second.result);
    ctx.say(c.name + ": " +
            (c.error.empty() ? std::string(c.differences.empty() ? "identical" : "differs") + " (" +
                                   sim::to_string(first.result.outcome) + ", " +
                                   std::to_string(first.result.series.size()) + " samples)"
                             : "failed: " + c.error));
    cases.push_back(std::move(c));
  }
  cases.push_back(sweep_case(ctx));
  ctx.say(cases.back().name + ": " + (cases.back().identical() ? "identical" : "differs"));
  CheckResult r = determinism::evaluate(cases);
  nlohmann::json outcomes = nlohmann::json::array();
  for (std::size_t i = 0; i < repeats.size(); ++i)
    outcomes.push_back({{"case", repeats[i].name},
                        {"outcome", sim::to_string(runs[2 * i].result.outcome)},
                        {"series_samples", runs[2 * i].result.series.size()},
                        {"events", runs[2 * i].result.events.size()}});
  r.details["repeat_outcomes"] = outcomes;
  return r;
}

}  // namespace fingerbench::validate
