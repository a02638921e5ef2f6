#pragma once
// The results database (SQLite, schema in results/README.md): one experiments row per sweep run
// (provenance, shard, start/end), one trials row per trial keyed by its index in the plan (with
// the evaluation of its stop, if it stopped), every override in trial_params, and optional
// per-trial series and events. Used from one thread: the sweep's writer. WAL journal with
// synchronous=NORMAL: every committed transaction survives a crash or kill -9 of the process.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <unordered_set>
#include <vector>

#include "fingerbench/bench/provenance.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/sweep_plan.hpp"
#include "fingerbench/bench/writer_lock.hpp"
#include "fingerbench/sim/stop_quality.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

// 2: stop quality columns in trials, override order (position) in trial_params.
// 3: experiments.fake_trials and meta 'trials' ("real" or "fake").
// Opening an older database upgrades it in place (ALTER TABLE ADD COLUMN; old rows read NULL
// there; a database without meta 'trials' holds real trials).
inline constexpr int kSchemaVersion = 4;

// What identifies the sweep a database belongs to; shards and resumed runs of one sweep share it.
struct PlanIdentity {
  std::string name;
  std::string plan_hash;
  std::int64_t plan_trials = 0;
  std::vector<std::string> swept_keys;
  // Trials of the fake stand-in (`--fake-trials`) are not results: a database holds one kind.
  bool fake_trials = false;
};
PlanIdentity identity_of(const SweepPlan& plan, bool fake_trials = false);
// "real" or "fake", as stored in meta 'trials'.
const char* trial_kind(bool fake_trials);

struct ExperimentRecord {
  std::string sweep_file;  // as given on the command line
  std::string sweep_text;  // the file's full text
  Shard shard;
  int jobs = 1;
  bool fake_trials = false;
  Provenance provenance;
};

// The evaluation of a trial's stop (sim::evaluate_stop): its counterfactual continuation.
struct StopRecord {
  sim::StopQuality quality;  // evaluated = false: `quality.note` (or `error`) says why
  std::string rule;          // what made a stop justified, e.g. "dropped or slip > 2 mm"
  std::string error;         // non-empty: the counterfactual threw this
  double wall_s = 0.0;       // of the evaluation (its counterfactual trial)
};

struct TrialRecord {
  const PlannedTrial* planned = nullptr;
  sim::TrialResult result;
  std::string error;  // non-empty: the trial threw this; stored with outcome "error", no metrics
  std::optional<StopRecord> stop;  // set for stops when stop quality is on
};

// A writer (create, resume) holds the database's WriterLock for its life: a second writer is
// refused at once (DatabaseBusy, naming the holder's PID and host) before anything is touched.
class ResultsStore {
 public:
  // Creates a new database for a plan, as its writer. Under the lock, the schema and identity
  // are written to a temporary file linked into place only if `path` is still absent, so a
  // failure leaves no file and two creators never both succeed. Throws if `path` exists (or is
  // a folder); removes what a killed writer of `path` left (remove_stale_temporaries).
  static ResultsStore create(const std::filesystem::path& path, const PlanIdentity& identity);
  // Opens an existing database to append to, as its writer. Refuses (SqliteError) a database of
  // another plan or of the other trial kind before changing anything, an older schema included;
  // then upgrades the schema.
  static ResultsStore resume(const std::filesystem::path& path, const PlanIdentity& expected);
  // Opens an existing results database to read (export, report, merge inputs); takes no lock,
  // so it works while a sweep writes. An older schema is upgraded in place, under the lock
  // (DatabaseBusy if a writer holds it). Throws if it is not a results database.
  static ResultsStore open(const std::filesystem::path& path);

  PlanIdentity identity() const;
  std::int64_t begin_experiment(const ExperimentRecord& record);
  // status: "completed", "interrupted" or "failed".
  void end_experiment(std::int64_t experiment_id, const std::string& status);
  // Marks runs that never ended (the process was killed) as "killed"; called on --resume, when
  // no other process may be writing the database.
  void close_abandoned_experiments();
  // Deletes the trials stored with outcome "error", so that --resume runs them again.
  std::int64_t delete_error_trials();
  // Ids of the trials already stored (what --resume skips).
  std::unordered_set<std::string> stored_trial_ids() const;
  std::int64_t trial_count() const;
  // How the code and machine of the stored trials differ from `now`: one line per differing
  // git revision, CPU model, compiler, Bullet or fingerbench version among the experiments that
  // stored trials, e.g. "git revision 1c5f... (this run: 2ab0...)". Results are bit-identical
  // only on one code revision and one kind of CPU (README "Determinism"), so a resumed sweep
  // that mixes them should say so.
  std::vector<std::string> provenance_differences(const Provenance& now) const;
  // Writes the trials in one transaction.
  void write_trials(std::int64_t experiment_id, std::span<const TrialRecord> trials);

  Database& database() { return db_; }

 private:
  ResultsStore(Database db, WriterLock lock);
  WriterLock lock_;  // declared first: released after the connection closes
  Database db_;
};

// Creates the tables of schema version kSchemaVersion in an empty database.
void create_schema(Database& db);
// Upgrades a database of an older schema version to kSchemaVersion (nothing when current).
// Throws on a version it does not know.
void upgrade_schema(Database& db);
// The schema version in meta; throws if `db` is not a results database.
int schema_version(const Database& db);

}  // namespace fingerbench::bench
