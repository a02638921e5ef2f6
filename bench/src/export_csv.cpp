#include "fingerbench/bench/export_csv.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <charconv>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/sqlite.hpp"

namespace fingerbench::bench {
namespace {

namespace fs = std::filesystem;

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string real_text(double v) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc{} ? std::string(buffer, end) : std::string("nan");
}

std::string cell(const Statement& q, int column) {
  switch (sqlite3_column_type(q.handle(), column)) {
    case SQLITE_NULL:
      return {};
    case SQLITE_INTEGER:
      return std::to_string(q.int64(column));
    case SQLITE_FLOAT:
      return real_text(q.real(column));
    default:
      return csv_field(q.text(column));
  }
}

// Where the CSV goes. A regular file is replaced atomically (a temporary renamed onto it); a
// FIFO, device or symbolic link is written in place: renaming onto it would replace the special
// file (or the link) itself, as `--csv /dev/stdout` once replaced /dev/stdout.
class CsvOutput {
 public:
  explicit CsvOutput(const fs::path& out) : out_(out) {
    if (out == "-") {
      to_stdout_ = true;
      return;
    }
    std::error_code ec;
    const auto link = fs::symlink_status(out, ec);
    const bool is_link = link.type() == fs::file_type::symlink;
    const auto target = fs::status(out, ec);
    if (is_link && !fs::exists(target)) {
      throw std::runtime_error(out.string() +
                               ": a symbolic link to nothing; give the file it should name");
    }
    if (fs::is_directory(target))
      throw std::runtime_error(out.string() +
                               ": is a folder; --csv takes a file (or - for stdout)");
    const bool special = fs::exists(target) && !fs::is_regular_file(target);
    if (is_link || special) {
      file_.open(out, std::ios::binary | std::ios::out);
      if (!file_) throw std::runtime_error(out.string() + ": cannot write");
      return;
    }
    temp_ = out.string() + ".tmp-" + std::to_string(getpid());
    file_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!file_) {
      throw std::runtime_error(out.string() + ": cannot write (" +
                               (out.has_parent_path()
                                    ? "is " + out.parent_path().string() + " a writable folder?"
                                    : std::string("is this folder writable?")) +
                               ")");
    }
  }
  ~CsvOutput() {
    if (!temp_.empty() && !done_) {
      file_.close();
      std::error_code ignored;
      fs::remove(temp_, ignored);
    }
  }
  CsvOutput(const CsvOutput&) = delete;
  CsvOutput& operator=(const CsvOutput&) = delete;

  std::ostream& stream() { return to_stdout_ ? std::cout : file_; }

  void finish() {
    if (to_stdout_) {
      std::cout.flush();
      if (!std::cout) throw std::runtime_error("standard output: write failed");
      return;
    }
    file_.close();
    if (!file_) throw std::runtime_error(out_.string() + ": write failed");
    if (!temp_.empty()) fs::rename(temp_, out_);
    done_ = true;
  }

 private:
  fs::path out_;
  fs::path temp_;  // empty: written in place (or to stdout)
  bool to_stdout_ = false;
  bool done_ = false;
  std::ofstream file_;
};

// params_json holds, besides the parameters in force, what the run did and with what: not
// parameters (the overrides are the param.* columns; the rest are results and provenance), and
// the trials columns policy, scenario and seed.
const std::set<std::string> kNotInForce = {"overrides", "plan",     "timeline", "versions",
                                           "policy",    "scenario", "seed"};

std::string leaf_text(const nlohmann::json& v) {
  if (v.is_null()) return {};
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) return real_text(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();  // a list
}

// The leaves of params_json as (dotted path, text), in document order.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (prefix.empty() && kNotInForce.count(it.key()) > 0) continue;
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, path, out);
    } else {
      out.emplace_back(path, leaf_text(*it));
    }
  }
}

std::vector<std::pair<std::string, std::string>> in_force(const std::string& params_json) {
  std::vector<std::pair<std::string, std::string>> leaves;
  const auto j = nlohmann::json::parse(params_json, nullptr, false);
  if (j.is_object()) flatten(j, "", leaves);
  return leaves;
}

// Columns in first-seen order with their positions.
struct ColumnSet {
  std::vector<std::string> names;
  std::map<std::string, std::size_t> index;
  void add(const std::string& name) {
    if (index.emplace(name, names.size()).second) names.push_back(name);
  }
};

std::size_t write_trials(const Database& db, bool all_params, std::ostream& csv) {
  std::set<std::string> trial_columns;
  {
    Statement q(db, "SELECT name FROM pragma_table_info('trials')");
    while (q.step()) trial_columns.insert(q.text(0));
  }
  ColumnSet keys;  // override keys in first-seen order of (trial, key), minus trials columns
  {
    Statement q(db, "SELECT key FROM trial_params GROUP BY key ORDER BY min(trial_index), key");
    while (q.step()) {
      if (trial_columns.count(q.text(0)) == 0) keys.add(q.text(0));
    }
  }
  ColumnSet force;
  if (all_params) {
    Statement q(db, "SELECT params_json FROM trials ORDER BY trial_index");
    while (q.step()) {
      for (const auto& [path, value] : in_force(q.text(0))) force.add(path);
    }
  }

  Statement trials(db,
                   "SELECT t.*, max(max_pressure_kpa_f1, max_pressure_kpa_f2, max_pressure_kpa_f3)"
                   " AS peak_pressure_kpa, readjustments_f1 + readjustments_f2 + readjustments_f3"
                   " AS readjustments_total, contact_breaks_f1 + contact_breaks_f2 + "
                   "contact_breaks_f3 AS contact_breaks_total FROM trials t ORDER BY trial_index");
  Statement params(db, "SELECT trial_index, key, value FROM trial_params ORDER BY trial_index");
  std::vector<int> columns;
  int params_json = -1;
  std::string header;
  for (int c = 0; c < trials.column_count(); ++c) {
    if (trials.column_name(c) == "params_json") {
      params_json = c;
      continue;
    }
    columns.push_back(c);
    header += (header.empty() ? "" : ",") + csv_field(trials.column_name(c));
  }
  for (const auto& k : keys.names) header += "," + csv_field("param." + k);
  for (const auto& k : force.names) header += "," + csv_field("in_force." + k);
  csv << header << "\r\n";

  std::size_t rows = 0;
  bool have_param = params.step();
  std::vector<std::string> values(keys.names.size());
  std::vector<std::string> forced(force.names.size());
  while (trials.step()) {
    const auto index = trials.int64(0);
    std::fill(values.begin(), values.end(), std::string());
    while (have_param && params.int64(0) < index) have_param = params.step();
    while (have_param && params.int64(0) == index) {
      if (const auto k = keys.index.find(params.text(1)); k != keys.index.end())
        values[k->second] = csv_field(params.text(2));
      have_param = params.step();
    }
    std::fill(forced.begin(), forced.end(), std::string());
    if (all_params) {
      for (const auto& [path, value] : in_force(trials.text(params_json)))
        forced[force.index.at(path)] = csv_field(value);
    }
    std::string line;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i > 0) line += ',';
      line += cell(trials, columns[i]);
    }
    for (const auto& v : values) line += "," + v;
    for (const auto& v : forced) line += "," + v;
    csv << line << "\r\n";
    ++rows;
  }
  return rows;
}

// One row per row of `table` (trial_events or trial_series), led by the trial's identity.
std::size_t write_long(const Database& db, const std::string& table, const std::string& order,
                       std::ostream& csv) {
  std::string select =
      "SELECT t.trial_index, t.trial_id, t.scenario, t.object, t.policy, t.seed, t.outcome";
  {
    Statement q(db, "SELECT name FROM pragma_table_info(?) ORDER BY cid");
    q.bind(1, std::string_view(table));
    while (q.step()) {
      if (q.text(0) != "trial_index") select += ", r.\"" + q.text(0) + "\"";
    }
  }
  Statement rows(db, select + " FROM " + table + " r JOIN trials t USING (trial_index) ORDER BY " +
                         "r.trial_index, r." + order);
  std::string header;
  for (int c = 0; c < rows.column_count(); ++c)
    header += (c > 0 ? "," : "") + csv_field(rows.column_name(c));
  csv << header << "\r\n";
  std::size_t n = 0;
  while (rows.step()) {
    std::string line;
    for (int c = 0; c < rows.column_count(); ++c) {
      if (c > 0) line += ',';
      line += cell(rows, c);
    }
    csv << line << "\r\n";
    ++n;
  }
  return n;
}

}  // namespace

std::size_t export_csv(const std::filesystem::path& db_path, const std::filesystem::path& out,
                       const ExportOptions& options) {
  auto store = ResultsStore::open(db_path);  // validates that it is a results database
  const Database& db = store.database();
  CsvOutput output(out);
  std::size_t rows = 0;
  switch (options.table) {
    case ExportTable::Trials:
      rows = write_trials(db, options.all_params, output.stream());
      break;
    case ExportTable::Events:
      rows = write_long(db, "trial_events", "event", output.stream());
      break;
    case ExportTable::Series:
      rows = write_long(db, "trial_series", "sample", output.stream());
      break;
  }
  output.finish();
  return rows;
}

}  // namespace fingerbench::bench
