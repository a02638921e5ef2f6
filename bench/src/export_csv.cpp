#include "fingerbench/bench/export_csv.hpp"

#include <unistd.h>

#include <charconv>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <sqlite3.h>

#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/sqlite.hpp"

namespace fingerbench::bench {
namespace {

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

}  // namespace

std::size_t export_csv(const std::filesystem::path& db_path, const std::filesystem::path& out) {
  auto store = ResultsStore::open(db_path);  // validates that it is a results database
  const Database& db = store.database();

  std::vector<std::string> keys;  // override keys in first-seen order of (trial, key)
  std::map<std::string, std::size_t> key_column;
  {
    Statement q(db, "SELECT key FROM trial_params GROUP BY key ORDER BY min(trial_index), key");
    while (q.step()) {
      key_column.emplace(q.text(0), keys.size());
      keys.push_back(q.text(0));
    }
  }

  const std::filesystem::path temp = out.string() + ".tmp-" + std::to_string(getpid());
  std::size_t rows = 0;
  try {
    std::ofstream csv(temp, std::ios::binary | std::ios::trunc);
    if (!csv) throw std::runtime_error(temp.string() + ": cannot write");
    Statement trials(
        db,
        "SELECT t.*, max(max_pressure_kpa_f1, max_pressure_kpa_f2, max_pressure_kpa_f3)"
        " AS peak_pressure_kpa, readjustments_f1 + readjustments_f2 + readjustments_f3"
        " AS readjustments_total, contact_breaks_f1 + contact_breaks_f2 + "
        "contact_breaks_f3 AS contact_breaks_total FROM trials t ORDER BY trial_index");
    Statement params(db, "SELECT trial_index, key, value FROM trial_params ORDER BY trial_index");
    std::vector<int> columns;
    std::string header;
    for (int c = 0; c < trials.column_count(); ++c) {
      if (trials.column_name(c) == "params_json") continue;
      columns.push_back(c);
      header += (header.empty() ? "" : ",") + csv_field(trials.column_name(c));
    }
    for (const auto& k : keys) header += "," + csv_field("param." + k);
    csv << header << "\r\n";

    bool have_param = params.step();
    std::vector<std::string> values(keys.size());
    while (trials.step()) {
      const auto index = trials.int64(0);
      std::fill(values.begin(), values.end(), std::string());
      while (have_param && params.int64(0) < index) have_param = params.step();
      while (have_param && params.int64(0) == index) {
        values[key_column.at(params.text(1))] = csv_field(params.text(2));
        have_param = params.step();
      }
      std::string line;
      for (std::size_t i = 0; i < columns.size(); ++i) {
        if (i > 0) line += ',';
        line += cell(trials, columns[i]);
      }
      for (const auto& v : values) line += "," + v;
      csv << line << "\r\n";
      ++rows;
    }
    csv.close();
    if (!csv) throw std::runtime_error(temp.string() + ": write failed");
    std::filesystem::rename(temp, out);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw;
  }
  return rows;
}

}  // namespace fingerbench::bench
