#include "fingerbench/bench/results_store.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>

#include "fingerbench/core/events.hpp"

namespace fingerbench::bench {
namespace {

// Schema version 3; documented in results/README.md. Keep both in step. Columns added after
// version 1 are at the end of their tables (the upgrades add them there), so a fresh and an
// upgraded database have the same column order.
constexpr const char* kSchema = R"sql(
CREATE TABLE meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE swept_keys (
  position INTEGER PRIMARY KEY,
  key TEXT NOT NULL UNIQUE
);
CREATE TABLE experiments (
  id INTEGER PRIMARY KEY,
  sweep_file TEXT NOT NULL,
  sweep_text TEXT NOT NULL,
  shard_index INTEGER NOT NULL,
  shard_count INTEGER NOT NULL,
  jobs INTEGER NOT NULL,
  git_revision TEXT NOT NULL,
  host TEXT NOT NULL,
  cpu_model TEXT NOT NULL,
  compiler TEXT NOT NULL,
  bullet_version TEXT NOT NULL,
  fingerbench_version TEXT NOT NULL,
  started_at TEXT NOT NULL,
  finished_at TEXT,
  status TEXT NOT NULL,
  fake_trials INTEGER
);
CREATE TABLE trials (
  trial_index INTEGER PRIMARY KEY,
  trial_id TEXT NOT NULL UNIQUE,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  scenario TEXT NOT NULL,
  object TEXT NOT NULL,
  policy TEXT NOT NULL,
  seed INTEGER NOT NULL,
  outcome TEXT NOT NULL,
  stop_finger INTEGER,
  goal_error_mm REAL,
  slip_mm REAL,
  contact_breaks_f1 INTEGER, contact_breaks_f2 INTEGER, contact_breaks_f3 INTEGER,
  readjustments_f1 INTEGER, readjustments_f2 INTEGER, readjustments_f3 INTEGER,
  min_pressure_kpa_f1 REAL, min_pressure_kpa_f2 REAL, min_pressure_kpa_f3 REAL,
  max_pressure_kpa_f1 REAL, max_pressure_kpa_f2 REAL, max_pressure_kpa_f3 REAL,
  sim_time_s REAL,
  wall_time_s REAL,
  physics_wall_s REAL,
  params_json TEXT NOT NULL,
  error TEXT,
  stop_evaluated INTEGER,
  stop_justified INTEGER,
  stop_rule TEXT,
  counterfactual_policy TEXT,
  counterfactual_outcome TEXT,
  counterfactual_slip_mm REAL,
  counterfactual_contact_breaks INTEGER,
  counterfactual_wall_s REAL,
  stop_note TEXT
);
CREATE TABLE trial_params (
  trial_index INTEGER NOT NULL REFERENCES trials(trial_index),
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  swept INTEGER NOT NULL,
  position INTEGER,
  PRIMARY KEY (trial_index, key)
) WITHOUT ROWID;
CREATE INDEX trial_params_by_key ON trial_params(key, value);
CREATE TABLE trial_series (
  trial_index INTEGER NOT NULL REFERENCES trials(trial_index),
  sample INTEGER NOT NULL,
  time_s REAL NOT NULL,
  phase TEXT NOT NULL,
  counts_f1 INTEGER, counts_f2 INTEGER, counts_f3 INTEGER, counts_spread INTEGER,
  max_pressure_kpa_f1 REAL, max_pressure_kpa_f2 REAL, max_pressure_kpa_f3 REAL,
  x_m REAL, y_m REAL, z_m REAL, qw REAL, qx REAL, qy REAL, qz REAL,
  tip1_x_m REAL, tip1_y_m REAL, tip1_z_m REAL, tip2_x_m REAL, tip2_y_m REAL, tip2_z_m REAL,
  tip3_x_m REAL, tip3_y_m REAL, tip3_z_m REAL,
  PRIMARY KEY (trial_index, sample)
) WITHOUT ROWID;
CREATE TABLE trial_events (
  trial_index INTEGER NOT NULL REFERENCES trials(trial_index),
  event INTEGER NOT NULL,
  time_s REAL NOT NULL,
  frame_seq INTEGER NOT NULL,
  waypoint INTEGER NOT NULL,
  finger INTEGER NOT NULL,
  action TEXT NOT NULL,
  reason TEXT NOT NULL,
  pressure_kpa_f1 REAL, pressure_kpa_f2 REAL, pressure_kpa_f3 REAL,
  value REAL,
  PRIMARY KEY (trial_index, event)
) WITHOUT ROWID;
)sql";

// Version 1 -> 2: the stop quality columns and the override order.
constexpr const char* kUpgradeTo2 = R"sql(
ALTER TABLE trials ADD COLUMN stop_evaluated INTEGER;
ALTER TABLE trials ADD COLUMN stop_justified INTEGER;
ALTER TABLE trials ADD COLUMN stop_rule TEXT;
ALTER TABLE trials ADD COLUMN counterfactual_policy TEXT;
ALTER TABLE trials ADD COLUMN counterfactual_outcome TEXT;
ALTER TABLE trials ADD COLUMN counterfactual_slip_mm REAL;
ALTER TABLE trials ADD COLUMN counterfactual_contact_breaks INTEGER;
ALTER TABLE trials ADD COLUMN counterfactual_wall_s REAL;
ALTER TABLE trials ADD COLUMN stop_note TEXT;
ALTER TABLE trial_params ADD COLUMN position INTEGER;
UPDATE meta SET value = '2' WHERE key = 'schema_version';
)sql";

// Version 2 -> 3: which kind of trials a run stored. Older runs read NULL (unknown); the
// database's meta 'trials' is absent, which reads "real".
constexpr const char* kUpgradeTo3 = R"sql(
ALTER TABLE experiments ADD COLUMN fake_trials INTEGER;
UPDATE meta SET value = '3' WHERE key = 'schema_version';
)sql";

// Version 3 -> 4: each fingertip's position in the series (the Figure-6 displacement panel of a
// stored trial). Older samples read NULL.
constexpr const char* kUpgradeTo4 = R"sql(
ALTER TABLE trial_series ADD COLUMN tip1_x_m REAL;
ALTER TABLE trial_series ADD COLUMN tip1_y_m REAL;
ALTER TABLE trial_series ADD COLUMN tip1_z_m REAL;
ALTER TABLE trial_series ADD COLUMN tip2_x_m REAL;
ALTER TABLE trial_series ADD COLUMN tip2_y_m REAL;
ALTER TABLE trial_series ADD COLUMN tip2_z_m REAL;
ALTER TABLE trial_series ADD COLUMN tip3_x_m REAL;
ALTER TABLE trial_series ADD COLUMN tip3_y_m REAL;
ALTER TABLE trial_series ADD COLUMN tip3_z_m REAL;
UPDATE meta SET value = '4' WHERE key = 'schema_version';
)sql";

void configure_connection(Database& db) {
  // WAL + NORMAL: a commit is durable against a crash of the process (kill -9), and writers do
  // not block readers such as a report run during a sweep.
  db.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;");
}

std::optional<std::string> find_meta(const Database& db, const std::string& key) {
  const bool has_meta = [&] {
    Statement t(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
    t.step();
    return t.int64(0) > 0;
  }();
  if (!has_meta) throw SqliteError(db.path().string() + ": not a fingerbench results database");
  Statement q(db, "SELECT value FROM meta WHERE key = ?");
  q.bind(1, std::string_view(key));
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

std::string meta_value(const Database& db, const std::string& key) {
  auto value = find_meta(db, key);
  if (!value) {
    throw SqliteError(db.path().string() + ": not a fingerbench results database (no meta '" + key +
                      "')");
  }
  return *value;
}

// A database path must name a file: a folder there would make SQLite's message misleading.
void check_not_a_folder(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) {
    throw SqliteError(path.string() + ": is a folder; a results database is a file (e.g. " +
                      (path / "NAME.sqlite").string() + ")");
  }
}

PlanIdentity read_identity(const Database& db) {
  PlanIdentity id;
  id.name = meta_value(db, "name");
  id.plan_hash = meta_value(db, "plan_hash");
  id.plan_trials = std::stoll(meta_value(db, "plan_trials"));
  id.fake_trials = find_meta(db, "trials").value_or("real") == "fake";
  Statement q(db, "SELECT key FROM swept_keys ORDER BY position");
  while (q.step()) id.swept_keys.push_back(q.text(0));
  return id;
}

// The columns from stop_finger to physics_wall_s: NULL for a trial that threw.
constexpr int kResultColumns = 1 + 2 + 4 * core::kFingerCount + 3;
// The stop quality columns, from stop_evaluated to stop_note.
constexpr int kStopColumns = 9;

// The override's value, or "" when the request does not set it (an errored trial's object and
// policy columns; the simulator would have named the scenario's defaults).
std::string value_of(const PlannedTrial& p, const std::string& key) {
  for (const auto& [k, v] : p.request.overrides) {
    if (k == key) return v;
  }
  return {};
}

void insert_params(const PlannedTrial& p, const std::set<std::string>& swept, Statement& param) {
  std::int64_t position = 0;  // the override order: re-running a trial needs it
  for (const auto& [key, value] : p.request.overrides) {
    RowBinder(param)
        .add(static_cast<std::int64_t>(p.index))
        .add(std::string_view(key))
        .add(std::string_view(value))
        .add(static_cast<std::int64_t>(swept.count(key)))
        .add(position++);
    param.run();
  }
}

// NULL throughout when the trial was not a stop or stop quality was off.
void add_stop_columns(RowBinder& row, const std::optional<StopRecord>& stop) {
  if (!stop) {
    for (int i = 0; i < kStopColumns; ++i) row.null();
    return;
  }
  const sim::StopQuality& q = stop->quality;
  row.add(std::int64_t{q.evaluated ? 1 : 0});
  if (q.evaluated) {
    row.add(std::int64_t{q.justified ? 1 : 0}).add(std::string_view(stop->rule));
  } else {
    row.null().null();
  }
  if (q.counterfactual_policy.empty()) {
    row.null();
  } else {
    row.add(std::string_view(q.counterfactual_policy));
  }
  if (q.evaluated) {
    std::int64_t breaks = 0;
    for (const int b : q.counterfactual_contact_breaks) breaks += b;
    row.add(std::string_view(sim::to_string(q.counterfactual_outcome)))
        .add(q.counterfactual_slip_mm)
        .add(breaks);
  } else {
    row.null().null().null();
  }
  row.add(stop->wall_s);
  const std::string& note = stop->error.empty() ? q.note : stop->error;
  if (note.empty()) {
    row.null();
  } else {
    row.add(std::string_view(note));
  }
}

void insert_trial(std::int64_t experiment_id, const TrialRecord& t,
                  const std::set<std::string>& swept, Statement& trial, Statement& param,
                  Statement& series, Statement& event) {
  const auto& p = *t.planned;
  const auto& r = t.result;
  const auto& m = r.metrics;
  const auto index = static_cast<std::int64_t>(p.index);
  if (!t.error.empty()) {  // identity and parameters, no results
    RowBinder row(trial);
    row.add(index).add(std::string_view(p.id)).add(experiment_id);
    row.add(std::string_view(p.request.scenario)).add(std::string_view(value_of(p, "object")));
    row.add(std::string_view(value_of(p, "policy"))).add(static_cast<std::int64_t>(p.request.seed));
    row.add(std::string_view("error"));
    for (int i = 0; i < kResultColumns; ++i) row.null();
    row.add(std::string_view("{}")).add(std::string_view(t.error));
    add_stop_columns(row, std::nullopt);
    trial.run();
    insert_params(p, swept, param);
    return;
  }
  RowBinder row(trial);
  row.add(index).add(std::string_view(p.id)).add(experiment_id);
  row.add(std::string_view(r.scenario.empty() ? p.request.scenario : r.scenario));
  row.add(std::string_view(r.object)).add(std::string_view(r.policy));
  row.add(static_cast<std::int64_t>(p.request.seed));
  row.add(std::string_view(sim::to_string(r.outcome)));
  if (r.stop_finger > 0) {
    row.add(static_cast<std::int64_t>(r.stop_finger));
  } else {
    row.null();
  }
  row.add(m.goal_error_mm).add(m.slip_mm);
  for (const int v : m.contact_breaks) row.add(static_cast<std::int64_t>(v));
  for (const int v : m.readjustments) row.add(static_cast<std::int64_t>(v));
  for (const double v : m.min_pressure_kpa) row.add(v);
  for (const double v : m.max_pressure_kpa) row.add(v);
  row.add(r.sim_time_s).add(r.wall_time_s).add(r.physics_wall_s);
  row.add(std::string_view(r.params.is_null() ? std::string("{}") : r.params.dump())).null();
  add_stop_columns(row, t.stop);
  trial.run();
  insert_params(p, swept, param);
  std::int64_t n = 0;
  for (const auto& s : r.series) {
    RowBinder sample(series);
    sample.add(index).add(n++).add(s.time_s).add(std::string_view(s.phase));
    for (const auto v : s.counts) sample.add(static_cast<std::int64_t>(v));
    for (const double v : s.max_pressure_kpa) sample.add(v);
    for (const double v : s.object_pose) sample.add(v);
    for (const auto& tip : s.fingertip_m)
      for (const double v : tip) sample.add(v);
    series.run();
  }
  n = 0;
  for (const auto& e : r.events) {
    RowBinder ev(event);
    ev.add(index).add(n++).add(e.time_s).add(static_cast<std::int64_t>(e.seq));
    ev.add(static_cast<std::int64_t>(e.waypoint)).add(static_cast<std::int64_t>(e.finger));
    ev.add(std::string_view(core::to_string(e.action)));
    ev.add(std::string_view(core::to_string(e.reason)));
    for (const double v : e.pressures_kpa) ev.add(v);
    ev.add(e.value);
    event.run();
  }
}

}  // namespace

PlanIdentity identity_of(const SweepPlan& plan, bool fake_trials) {
  return {plan.name, plan.plan_hash, static_cast<std::int64_t>(plan.trials.size()), plan.swept_keys,
          fake_trials};
}

const char* trial_kind(bool fake_trials) { return fake_trials ? "fake" : "real"; }

int schema_version(const Database& db) {
  const auto text = meta_value(db, "schema_version");
  try {
    return std::stoi(text);
  } catch (const std::logic_error&) {
    throw SqliteError(db.path().string() + ": schema version '" + text + "' is not a number");
  }
}

void create_schema(Database& db) {
  Transaction tx(db);
  db.exec(kSchema);
  tx.commit();
}

void upgrade_schema(Database& db) {
  const int version = schema_version(db);
  if (version == kSchemaVersion) return;
  if (version < 1 || version > kSchemaVersion) {
    throw SqliteError(db.path().string() + ": schema version " + std::to_string(version) +
                      ", this fingerbench reads versions 1 to " + std::to_string(kSchemaVersion));
  }
  Transaction tx(db);
  if (version < 2) db.exec(kUpgradeTo2);
  if (version < 3) db.exec(kUpgradeTo3);
  db.exec(kUpgradeTo4);
  tx.commit();
}

ResultsStore::ResultsStore(Database db, WriterLock lock)
    : lock_(std::move(lock)), db_(std::move(db)) {}

ResultsStore ResultsStore::create(const std::filesystem::path& path, const PlanIdentity& identity) {
  check_not_a_folder(path);
  WriterLock lock = WriterLock::acquire(path, "sweep");
  // Under the lock no other fingerbench creates `path`; link() below refuses anything else.
  if (std::filesystem::exists(path)) {
    throw SqliteError(path.string() +
                      ": already exists (use --resume to continue it, or remove it)");
  }
  remove_stale_temporaries(path);
  const auto temp = path.string() + ".tmp-" + std::to_string(getpid());
  try {
    {
      Database db(temp, Database::Mode::Create);
      create_schema(db);
      Transaction tx(db);
      Statement meta(db, "INSERT INTO meta(key, value) VALUES (?, ?)");
      const std::pair<const char*, std::string> rows[] = {
          {"schema_version", std::to_string(kSchemaVersion)},
          {"name", identity.name},
          {"plan_hash", identity.plan_hash},
          {"plan_trials", std::to_string(identity.plan_trials)},
          {"trials", trial_kind(identity.fake_trials)},
      };
      for (const auto& [k, v] : rows) {
        meta.bind(1, std::string_view(k)).bind(2, std::string_view(v));
        meta.run();
      }
      Statement key(db, "INSERT INTO swept_keys(position, key) VALUES (?, ?)");
      std::int64_t position = 0;
      for (const auto& k : identity.swept_keys) {
        key.bind(1, position++).bind(2, std::string_view(k));
        key.run();
      }
      tx.commit();
    }  // closed (rollback journal, no WAL files) before the link
    // link() fails if `path` exists: unlike rename(), it never replaces a file.
    if (::link(temp.c_str(), path.c_str()) != 0) {
      const int error = errno;
      throw SqliteError(path.string() + ": cannot create (" + std::strerror(error) + ")");
    }
    std::filesystem::remove(temp);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw;
  }
  Database db(path, Database::Mode::ReadWrite);
  configure_connection(db);
  return ResultsStore(std::move(db), std::move(lock));
}

ResultsStore ResultsStore::resume(const std::filesystem::path& path, const PlanIdentity& expected) {
  check_not_a_folder(path);
  WriterLock lock = WriterLock::acquire(path, "sweep --resume");
  if (!std::filesystem::exists(path)) throw SqliteError(path.string() + ": no such database");
  remove_stale_temporaries(path);
  Database db(path, Database::Mode::ReadWrite);
  // The identity reads alike in every schema version: check it before upgrading anything.
  const auto found = read_identity(db);
  if (found.plan_hash != expected.plan_hash) {
    throw SqliteError(
        path.string() + ": holds sweep '" + found.name + "' (plan " + found.plan_hash + ", " +
        std::to_string(found.plan_trials) + " trials), not this sweep '" + expected.name +
        "' (plan " + expected.plan_hash + ", " + std::to_string(expected.plan_trials) + " trials)");
  }
  if (found.fake_trials != expected.fake_trials) {
    throw SqliteError(path.string() + ": holds " + trial_kind(found.fake_trials) +
                      " trials, and this run would add " + trial_kind(expected.fake_trials) +
                      " ones (--fake-trials); a database holds one kind: use another --out");
  }
  upgrade_schema(db);
  configure_connection(db);
  return ResultsStore(std::move(db), std::move(lock));
}

ResultsStore ResultsStore::open(const std::filesystem::path& path) {
  check_not_a_folder(path);
  if (!std::filesystem::exists(path)) throw SqliteError(path.string() + ": no such database");
  Database db(path, Database::Mode::ReadWrite);
  if (schema_version(db) != kSchemaVersion) {
    const WriterLock upgrading = WriterLock::acquire(path, "schema upgrade");
    upgrade_schema(db);
  }
  configure_connection(db);
  return ResultsStore(std::move(db), WriterLock{});
}

std::vector<std::string> ResultsStore::provenance_differences(const Provenance& now) const {
  const std::pair<const char*, const std::string*> fields[] = {
      {"git_revision", &now.git_revision},
      {"cpu_model", &now.cpu_model},
      {"compiler", &now.compiler},
      {"bullet_version", &now.bullet_version},
      {"fingerbench_version", &now.fingerbench_version}};
  std::vector<std::string> lines;
  for (const auto& [column, current] : fields) {
    // The column names come from the list above, never from input.
    Statement q(db_, std::string("SELECT DISTINCT e.") + column +
                         " FROM experiments e WHERE EXISTS (SELECT 1 FROM trials t WHERE "
                         "t.experiment_id = e.id) ORDER BY e.id");
    while (q.step()) {
      const std::string stored = q.text(0);
      if (stored == *current) continue;
      std::string name = column;
      std::replace(name.begin(), name.end(), '_', ' ');
      lines.push_back(name + " " + stored + " (this run: " + *current + ")");
    }
  }
  return lines;
}

PlanIdentity ResultsStore::identity() const { return read_identity(db_); }

std::int64_t ResultsStore::begin_experiment(const ExperimentRecord& r) {
  Transaction tx(db_);
  Statement q(
      db_,
      "INSERT INTO experiments(sweep_file, sweep_text, shard_index, shard_count, jobs, "
      "git_revision, host, cpu_model, compiler, bullet_version, fingerbench_version, "
      "started_at, status, fake_trials) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'running', "
      "?)");
  const auto& p = r.provenance;
  q.bind(1, std::string_view(r.sweep_file)).bind(2, std::string_view(r.sweep_text));
  q.bind(3, std::int64_t{r.shard.index}).bind(4, std::int64_t{r.shard.count});
  q.bind(5, std::int64_t{r.jobs});
  q.bind(6, std::string_view(p.git_revision)).bind(7, std::string_view(p.host));
  q.bind(8, std::string_view(p.cpu_model)).bind(9, std::string_view(p.compiler));
  q.bind(10, std::string_view(p.bullet_version)).bind(11, std::string_view(p.fingerbench_version));
  q.bind(12, std::string_view(utc_timestamp()));
  q.bind(13, std::int64_t{r.fake_trials ? 1 : 0});
  q.run();
  const auto id = db_.last_insert_rowid();
  tx.commit();
  return id;
}

void ResultsStore::end_experiment(std::int64_t experiment_id, const std::string& status) {
  Statement q(db_, "UPDATE experiments SET finished_at = ?, status = ? WHERE id = ?");
  q.bind(1, std::string_view(utc_timestamp())).bind(2, std::string_view(status));
  q.bind(3, experiment_id);
  q.run();
}

std::int64_t ResultsStore::delete_error_trials() {
  Transaction tx(db_);
  db_.exec(
      "DELETE FROM trial_params WHERE trial_index IN (SELECT trial_index FROM trials WHERE "
      "outcome = 'error'); DELETE FROM trials WHERE outcome = 'error';");
  const auto n = sqlite3_changes64(db_.handle());
  tx.commit();
  return n;
}

void ResultsStore::close_abandoned_experiments() {
  db_.exec("UPDATE experiments SET status = 'killed' WHERE status = 'running'");
}

std::unordered_set<std::string> ResultsStore::stored_trial_ids() const {
  std::unordered_set<std::string> ids;
  Statement q(db_, "SELECT trial_id FROM trials");
  while (q.step()) ids.insert(q.text(0));
  return ids;
}

std::int64_t ResultsStore::trial_count() const {
  Statement q(db_, "SELECT count(*) FROM trials");
  q.step();
  return q.int64(0);
}

void ResultsStore::write_trials(std::int64_t experiment_id, std::span<const TrialRecord> trials) {
  if (trials.empty()) return;
  const auto id = identity();
  const std::set<std::string> swept(id.swept_keys.begin(), id.swept_keys.end());
  Transaction tx(db_);
  Statement trial(db_,
                  "INSERT INTO trials VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                  "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  Statement param(db_,
                  "INSERT INTO trial_params(trial_index, key, value, swept, position) "
                  "VALUES (?,?,?,?,?)");
  Statement series(db_,
                   "INSERT INTO trial_series VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,"
                   "?,?,?,?,?,?,?,?,?)");
  Statement event(db_, "INSERT INTO trial_events VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const auto& t : trials) insert_trial(experiment_id, t, swept, trial, param, series, event);
  tx.commit();
}

}  // namespace fingerbench::bench
