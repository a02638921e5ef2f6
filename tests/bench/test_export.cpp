// `fingerbench export`: standard output, special files written in place (never replaced), the
// parameters in force, the events and series as long tables, integer flags.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fingerbench/bench/export_csv.hpp"
#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/sweep_runner.hpp"
#include "test_dir.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;

namespace {

const fs::path kBinary = fs::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";

constexpr const char* kSweep = R"(name: export-test
scenario: paper-cylinder
seeds: 3
record_series: true
base:
  object.mass: 0.3
axes:
  - grid:
      policy: [paper, open-loop]
      object: [tin, soda-can]
      object.friction: [0.3, 0.9]
)";
constexpr std::size_t kTrials = 2 * 2 * 2 * 3;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? std::string::npos : static_cast<std::size_t>(it - header.begin());
}

class Export : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fingerbench::testing::fresh_test_dir("test-bench-tmp");
    std::ofstream(dir_ / "sweep.yaml") << kSweep;
    fb::SweepJob job;
    job.sweep_file = dir_ / "sweep.yaml";
    job.out = db_ = dir_ / "e.sqlite";
    job.fake_trials = true;
    job.run.stop_evaluator = fb::fake_stop_quality;
    fb::execute_sweep(job, [](const auto& r) { return fb::fake_trial(r); }, {});
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
  fs::path db_;
};

}  // namespace

TEST_F(Export, DashWritesToStandardOutput) {
  fb::export_csv(db_, dir_ / "file.csv");
  const std::string command = kBinary.string() + " export " + db_.string() + " --csv - 2>/dev/null";
  const std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe);
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe.get())) > 0;) out.append(buffer, n);
  EXPECT_EQ(out, read(dir_ / "file.csv"));
  EXPECT_EQ(parse_csv(out).size(), kTrials + 1);
  EXPECT_FALSE(fs::exists("-"));
}

TEST_F(Export, FifosAndLinksAreWrittenInPlaceNeverReplaced) {
  fb::export_csv(db_, dir_ / "file.csv");
  const auto expected = read(dir_ / "file.csv");
  // A FIFO: read on the other side while the export writes into it.
  const auto fifo = dir_ / "fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string through_fifo;
  std::thread reader([&] { through_fifo = read(fifo); });
  EXPECT_EQ(fb::export_csv(db_, fifo), kTrials);
  reader.join();
  EXPECT_EQ(through_fifo, expected);
  EXPECT_EQ(fs::symlink_status(fifo).type(), fs::file_type::fifo);
  // A symbolic link to a file: the file is written, the link stays.
  std::ofstream(dir_ / "target.csv") << "old";
  fs::create_symlink(dir_ / "target.csv", dir_ / "link.csv");
  fb::export_csv(db_, dir_ / "link.csv");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(read(dir_ / "target.csv"), expected);
  // A link to a device (as /dev/stdout is): written through, the link and device unchanged.
  fs::create_symlink("/dev/null", dir_ / "null.csv");
  EXPECT_EQ(fb::export_csv(db_, dir_ / "null.csv"), kTrials);
  EXPECT_TRUE(fs::is_symlink(dir_ / "null.csv"));
  EXPECT_EQ(fs::status("/dev/null").type(), fs::file_type::character);
  // No temporary left beside any of them; a folder or a dangling link is refused.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  EXPECT_THROW(fb::export_csv(db_, dir_), std::runtime_error);
  fs::create_symlink(dir_ / "nowhere.csv", dir_ / "dangling.csv");
  EXPECT_THROW(fb::export_csv(db_, dir_ / "dangling.csv"), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "nowhere.csv"));
}

TEST_F(Export, OverridesAreNotRepeatedAndFlagsAreIntegers) {
  fb::export_csv(db_, dir_ / "t.csv");
  const auto rows = parse_csv(read(dir_ / "t.csv"));
  ASSERT_EQ(rows.size(), kTrials + 1);
  const auto& header = rows[0];
  EXPECT_NE(column(header, "object"), std::string::npos);
  EXPECT_NE(column(header, "policy"), std::string::npos);
  EXPECT_EQ(column(header, "param.object"), std::string::npos);
  EXPECT_EQ(column(header, "param.policy"), std::string::npos);
  EXPECT_NE(column(header, "param.object.friction"), std::string::npos);
  EXPECT_NE(column(header, "param.object.mass"), std::string::npos);  // base, not swept
  std::size_t flags = 0;
  for (const char* name : {"stop_evaluated", "stop_justified"}) {
    const auto c = column(header, name);
    ASSERT_NE(c, std::string::npos) << name;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const auto& v = rows[r][c];
      EXPECT_TRUE(v.empty() || v == "0" || v == "1") << name << " row " << r << ": " << v;
      flags += v.empty() ? 0 : 1;
    }
  }
  EXPECT_GT(flags, 0u);
}

TEST_F(Export, AllParamsGivesEveryParameterInForceForEveryTrial) {
  {  // params_json as the simulator writes it (nested; the fake trial writes only the overrides)
    fb::Database db(db_, fb::Database::Mode::ReadWrite);
    db.exec(
        "UPDATE trials SET params_json = json_object('scenario', scenario, 'policy', policy, "
        "'seed', seed, 'object', json_object('name', object, 'mass_kg', 0.3 + trial_index, "
        "'hollow', json('true'), 'com_m', json('[0, 0, 0.01]')), 'thresholds', "
        "json_object('F1', json_object('readjust_kpa', 12.5)), 'overrides', json('[\"x=1\"]'), "
        "'versions', json_object('fingerbench', '1'))");
    db.exec("UPDATE trials SET params_json = '{}', outcome = 'error' WHERE trial_index = 5");
  }
  fb::ExportOptions options;
  options.all_params = true;
  EXPECT_EQ(fb::export_csv(db_, dir_ / "all.csv", options), kTrials);
  const auto rows = parse_csv(read(dir_ / "all.csv"));
  const auto& header = rows[0];
  const auto mass = column(header, "in_force.object.mass_kg");
  const auto hollow = column(header, "in_force.object.hollow");
  const auto com = column(header, "in_force.object.com_m");
  const auto readjust = column(header, "in_force.thresholds.F1.readjust_kpa");
  ASSERT_NE(mass, std::string::npos);
  ASSERT_NE(hollow, std::string::npos);
  ASSERT_NE(com, std::string::npos);
  ASSERT_NE(readjust, std::string::npos);
  for (const char* absent : {"in_force.overrides", "in_force.versions.fingerbench",
                             "in_force.policy", "in_force.seed", "in_force.scenario"})
    EXPECT_EQ(column(header, absent), std::string::npos) << absent;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), header.size());
    if (r == 6) {  // trial 5: threw, nothing in force is known
      EXPECT_EQ(rows[r][mass], "");
      continue;
    }
    EXPECT_DOUBLE_EQ(std::stod(rows[r][mass]), 0.3 + static_cast<double>(r - 1));
    EXPECT_EQ(rows[r][hollow], "1");
    EXPECT_EQ(rows[r][com], "[0,0,0.01]");
    EXPECT_EQ(rows[r][readjust], "12.5");
  }
}

TEST_F(Export, EventsAndSeriesAreLongTablesLedByTheTrial) {
  fb::ExportOptions events;
  events.table = fb::ExportTable::Events;
  fb::ExportOptions series;
  series.table = fb::ExportTable::Series;
  fb::Database db(db_, fb::Database::Mode::ReadOnly);
  auto count = [&](const char* sql) {
    fb::Statement q(db, sql);
    q.step();
    return static_cast<std::size_t>(q.int64(0));
  };
  EXPECT_EQ(fb::export_csv(db_, dir_ / "events.csv", events),
            count("SELECT count(*) FROM trial_events"));
  EXPECT_EQ(fb::export_csv(db_, dir_ / "series.csv", series), kTrials * 30);
  const auto e = parse_csv(read(dir_ / "events.csv"));
  const auto s = parse_csv(read(dir_ / "series.csv"));
  const std::vector<std::string> lead = {"trial_index", "trial_id", "scenario", "object",
                                         "policy",      "seed",     "outcome"};
  EXPECT_TRUE(std::equal(lead.begin(), lead.end(), e[0].begin())) << e[0][0];
  EXPECT_TRUE(std::equal(lead.begin(), lead.end(), s[0].begin())) << s[0][0];
  for (const char* c : {"event", "time_s", "action", "reason", "finger"})
    EXPECT_NE(column(e[0], c), std::string::npos) << c;
  for (const char* c : {"sample", "time_s", "phase", "counts_f1", "z_m"})
    EXPECT_NE(column(s[0], c), std::string::npos) << c;
  // Rows of one trial together, in order, each naming its trial's policy.
  const auto policy = column(s[0], "policy");
  const auto sample = column(s[0], "sample");
  EXPECT_EQ(s[1][0], "0");
  EXPECT_EQ(s[1][sample], "0");
  EXPECT_EQ(s[30][sample], "29");
  EXPECT_EQ(s[31][0], "1");
  EXPECT_EQ(s[1][policy], "paper");
  EXPECT_EQ(s.back()[policy], "open-loop");
}
