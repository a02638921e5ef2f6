#include "fingerbench/bench/merge.hpp"

#include <unistd.h>

#include <string>
#include <vector>

#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/sqlite.hpp"

namespace fingerbench::bench {
namespace {

std::vector<std::string> columns_of(const Database& db, const std::string& table) {
  std::vector<std::string> columns;
  Statement q(db, "SELECT name FROM pragma_table_info(?) ORDER BY cid");
  q.bind(1, std::string_view(table));
  while (q.step()) columns.push_back(q.text(0));
  return columns;
}

// INSERT OR IGNORE every row of src.TABLE into main.TABLE, adding `offset` to `shifted_column`.
void copy_table(Database& db, const std::string& table, const std::string& shifted_column,
                std::int64_t offset) {
  std::string list;
  std::string select;
  for (const auto& c : columns_of(db, table)) {
    const std::string sep = list.empty() ? "" : ", ";
    list += sep + "\"" + c + "\"";
    select +=
        sep + (c == shifted_column ? "\"" + c + "\" + " + std::to_string(offset) : "\"" + c + "\"");
  }
  db.exec("INSERT OR IGNORE INTO main." + table + " (" + list + ") SELECT " + select +
          " FROM src." + table);
}

std::int64_t scalar(const Database& db, const std::string& sql) {
  Statement q(db, sql);
  q.step();
  return q.int64(0);
}

}  // namespace

MergeStats merge_databases(const std::filesystem::path& out,
                           std::span<const std::filesystem::path> inputs) {
  if (inputs.empty()) throw std::invalid_argument("merge: no input databases");
  if (std::filesystem::exists(out)) throw std::invalid_argument(out.string() + ": already exists");
  std::vector<PlanIdentity> identities;
  for (const auto& in : inputs) identities.push_back(ResultsStore::open(in).identity());
  for (std::size_t i = 1; i < inputs.size(); ++i) {
    if (identities[i].plan_hash != identities[0].plan_hash) {
      throw std::invalid_argument(
          "merge: " + inputs[i].string() + " holds sweep '" + identities[i].name + "' (plan " +
          identities[i].plan_hash + ") but " + inputs[0].string() + " holds '" +
          identities[0].name + "' (plan " + identities[0].plan_hash + "): not shards of one sweep");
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
      for (const auto& in : inputs) {
        {
          Statement attach(db, "ATTACH DATABASE ? AS src");
          attach.bind(1, std::string_view(in.string()));
          attach.run();
        }
        Transaction tx(db);
        const auto conflicts =
            scalar(db,
                   "SELECT count(*) FROM src.trials s JOIN main.trials m "
                   "ON m.trial_index = s.trial_index AND m.trial_id <> s.trial_id");
        if (conflicts > 0) {
          throw std::invalid_argument("merge: " + in.string() + ": " + std::to_string(conflicts) +
                                      " trials disagree with earlier inputs");
        }
        stats.duplicates += static_cast<std::size_t>(
            scalar(db, "SELECT count(*) FROM src.trials s JOIN main.trials m USING (trial_index)"));
        const auto offset = scalar(db, "SELECT coalesce(max(id), 0) FROM main.experiments");
        copy_table(db, "experiments", "id", offset);
        copy_table(db, "trials", "experiment_id", offset);
        for (const char* t : {"trial_params", "trial_series", "trial_events"}) {
          copy_table(db, t, "", 0);
        }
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
