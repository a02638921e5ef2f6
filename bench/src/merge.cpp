#include "fingerbench/bench/merge.hpp"

#include <unistd.h>

#include <set>
#include <string>
#include <vector>

#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/writer_lock.hpp"

namespace fingerbench::bench {
namespace {

// Columns that differ between two runs of the same trial on the same code: which run stored it,
// and how long things took. Every other trials column is the trial's result.
const std::set<std::string> kRunColumns = {"trial_index", "experiment_id", "wall_time_s",
                                           "physics_wall_s", "counterfactual_wall_s"};

std::vector<std::string> columns_of(const Database& db, const std::string& table) {
  std::vector<std::string> columns;
  Statement q(db, "SELECT name FROM pragma_table_info(?) ORDER BY cid");
  q.bind(1, std::string_view(table));
  while (q.step()) columns.push_back(q.text(0));
  return columns;
}

std::string quoted(const std::string& column) { return "\"" + column + "\""; }

// INSERT OR IGNORE every row of src.TABLE into main.TABLE, adding `offset` to `shifted_column`.
void copy_table(Database& db, const std::string& table, const std::string& shifted_column,
                std::int64_t offset) {
  std::string list;
  std::string select;
  for (const auto& c : columns_of(db, table)) {
    const std::string sep = list.empty() ? "" : ", ";
    list += sep + quoted(c);
    select += sep + (c == shifted_column ? quoted(c) + " + " + std::to_string(offset) : quoted(c));
  }
  db.exec("INSERT OR IGNORE INTO main." + table + " (" + list + ") SELECT " + select +
          " FROM src." + table);
}

std::int64_t scalar(const Database& db, const std::string& sql) {
  Statement q(db, sql);
  q.step();
  return q.int64(0);
}

std::string shown(const Statement& q, int column) {
  return q.is_null(column) ? std::string("NULL") : "'" + q.text(column) + "'";
}

// Refuses src trials that main holds with another result: one plan entry stored by two runs that
// did not agree (real and fake trials, other code or machine) is not one trial.
void check_agreement(const Database& db, std::span<const std::filesystem::path> inputs,
                     std::size_t current) {
  std::vector<std::string> compared;
  for (const auto& c : columns_of(db, "trials")) {
    if (kRunColumns.count(c) == 0) compared.push_back(c);
  }
  std::string differs;
  std::string select;
  for (const auto& c : compared) {
    differs += (differs.empty() ? "" : " OR ") + ("s." + quoted(c) + " IS NOT m." + quoted(c));
    select += ", s." + quoted(c) + ", m." + quoted(c);
  }
  const std::string from =
      " FROM src.trials s JOIN main.trials m ON m.trial_index = s.trial_index"
      " JOIN temp.merged_from f ON f.trial_index = s.trial_index WHERE " +
      differs;
  const auto conflicts = scalar(db, "SELECT count(*)" + from);
  if (conflicts == 0) return;
  Statement q(db, "SELECT s.trial_index, f.input" + select + from + " ORDER BY s.trial_index");
  q.step();
  const auto earlier = static_cast<std::size_t>(q.int64(1));
  std::string what;
  int shown_columns = 0;
  for (std::size_t i = 0; i < compared.size(); ++i) {
    const int s = 2 + 2 * static_cast<int>(i);
    if (q.is_null(s) == q.is_null(s + 1) && q.text(s) == q.text(s + 1)) continue;
    if (shown_columns++ == 4) {
      what += ", ...";
      break;
    }
    what += (what.empty() ? "" : ", ") + compared[i] + " " + shown(q, s + 1) + " vs " + shown(q, s);
  }
  if (what.empty()) what = "reals that differ beyond the digits shown";
  throw std::invalid_argument(
      "merge: trial " + q.text(0) + " differs between " + inputs[earlier].string() + " and " +
      inputs[current].string() + " (" + what + ")" +
      (conflicts > 1 ? "; " + std::to_string(conflicts - 1) + " more trials differ" : "") +
      ": the same plan entry with another result, so these are not parts of one run");
}

}  // namespace

MergeStats merge_databases(const std::filesystem::path& out,
                           std::span<const std::filesystem::path> inputs) {
  if (inputs.empty()) throw std::invalid_argument("merge: no input databases");
  if (std::filesystem::is_directory(out))
    throw std::invalid_argument(out.string() + ": is a folder; merge writes a database file");
  // As OUT's writer: a sweep or another merge into OUT is refused, and what a killed merge left
  // (OUT.tmp-*) is ours to remove.
  const WriterLock out_lock = WriterLock::acquire(out, "merge");
  if (std::filesystem::exists(out)) throw std::invalid_argument(out.string() + ": already exists");
  remove_stale_temporaries(out);

  std::vector<PlanIdentity> identities;
  for (const auto& in : inputs) identities.push_back(ResultsStore::open(in).identity());
  // Inputs are held too: a shard still being written would merge half.
  std::vector<WriterLock> input_locks;
  std::set<std::filesystem::path> locked;
  for (const auto& in : inputs) {
    if (locked.insert(std::filesystem::weakly_canonical(in)).second)
      input_locks.push_back(WriterLock::acquire(in, "merge (reading it)"));
  }
  for (std::size_t i = 1; i < inputs.size(); ++i) {
    if (identities[i].plan_hash != identities[0].plan_hash) {
      throw std::invalid_argument(
          "merge: " + inputs[i].string() + " holds sweep '" + identities[i].name + "' (plan " +
          identities[i].plan_hash + ") but " + inputs[0].string() + " holds '" +
          identities[0].name + "' (plan " + identities[0].plan_hash + "): not shards of one sweep");
    }
    if (identities[i].fake_trials != identities[0].fake_trials) {
      throw std::invalid_argument(
          "merge: " + inputs[i].string() + " holds " + trial_kind(identities[i].fake_trials) +
          " trials but " + inputs[0].string() + " holds " + trial_kind(identities[0].fake_trials) +
          " ones (--fake-trials): refusing to mix them");
    }
  }

  const std::filesystem::path temp = out.string() + ".tmp-" + std::to_string(getpid());
  MergeStats stats;
  stats.inputs = inputs.size();
  stats.plan_trials = static_cast<std::size_t>(identities[0].plan_trials);
  try {
    {
      auto store = ResultsStore::create(temp, identities[0]);
      Database& db = store.database();
      // Which input each merged trial came from, for the disagreement message.
      db.exec("CREATE TEMP TABLE merged_from (trial_index INTEGER PRIMARY KEY, input INTEGER)");
      for (std::size_t i = 0; i < inputs.size(); ++i) {
        {
          Statement attach(db, "ATTACH DATABASE ? AS src");
          attach.bind(1, std::string_view(inputs[i].string()));
          attach.run();
        }
        Transaction tx(db);
        const auto conflicts =
            scalar(db,
                   "SELECT count(*) FROM src.trials s JOIN main.trials m "
                   "ON m.trial_index = s.trial_index AND m.trial_id <> s.trial_id");
        if (conflicts > 0) {
          throw std::invalid_argument("merge: " + inputs[i].string() + ": " +
                                      std::to_string(conflicts) +
                                      " trials disagree with earlier inputs");
        }
        check_agreement(db, inputs, i);
        stats.duplicates += static_cast<std::size_t>(
            scalar(db, "SELECT count(*) FROM src.trials s JOIN main.trials m USING (trial_index)"));
        const auto offset = scalar(db, "SELECT coalesce(max(id), 0) FROM main.experiments");
        copy_table(db, "experiments", "id", offset);
        copy_table(db, "trials", "experiment_id", offset);
        for (const char* t : {"trial_params", "trial_series", "trial_events"}) {
          copy_table(db, t, "", 0);
        }
        db.exec("INSERT OR IGNORE INTO temp.merged_from SELECT trial_index, " + std::to_string(i) +
                " FROM src.trials");
        tx.commit();
        db.exec("DETACH DATABASE src");
      }
      stats.trials = static_cast<std::size_t>(store.trial_count());
      db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    }
    std::filesystem::rename(temp, out);
  } catch (...) {
    std::error_code ignored;
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::filesystem::remove(temp.string() + suffix, ignored);
    }
    throw;
  }
  return stats;
}

}  // namespace fingerbench::bench
