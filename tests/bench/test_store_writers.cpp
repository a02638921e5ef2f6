// One writer per results database: the OS lock (refusals name the holder, kill -9 frees it), a
// race of two fingerbench processes on one --out, fake and real trials kept apart, merges of
// disagreeing trials refused, and nothing touched by a refused writer.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/merge.hpp"
#include "fingerbench/bench/provenance.hpp"
#include "fingerbench/bench/results_store.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/subprocess.hpp"
#include "fingerbench/bench/sweep_runner.hpp"
#include "fingerbench/bench/writer_lock.hpp"
#include "schema_v1.hpp"
#include "test_dir.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;
using fingerbench::sim::TrialRequest;
using fingerbench::sim::TrialResult;

namespace {

const fs::path kBinary = fs::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";

constexpr const char* kSweep = R"(name: writers
scenario: paper-cylinder
seed: 2
seeds: 2
axes:
  - grid:
      policy: [paper, open-loop]
      object.friction: [0.3, 0.6, 0.9]
)";
constexpr std::int64_t kTrials = 2 * 3 * 2;

std::string host() { return fb::host_name(); }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string scalar_text(const fs::path& db_path, const std::string& sql) {
  fb::Database db(db_path, fb::Database::Mode::ReadOnly);
  fb::Statement q(db, sql);
  return q.step() ? q.text(0) : std::string("<no row>");
}

std::int64_t count(const fs::path& db_path, const std::string& sql) {
  return std::stoll(scalar_text(db_path, sql));
}

// Every row of every table: "nothing touched" compares these.
std::string dump(const fs::path& db_path) {
  fb::Database db(db_path, fb::Database::Mode::ReadOnly);
  std::ostringstream out;
  fb::Statement tables(db, "SELECT name, sql FROM sqlite_master ORDER BY name");
  std::vector<std::string> names;
  while (tables.step()) {
    out << tables.text(0) << ": " << tables.text(1) << "\n";
    if (tables.text(1).rfind("CREATE TABLE", 0) == 0) names.push_back(tables.text(0));
  }
  for (const auto& t : names) {
    fb::Statement q(db, "SELECT * FROM \"" + t + "\"");
    while (q.step()) {
      for (int c = 0; c < q.column_count(); ++c) out << q.text(c) << '|';
      out << '\n';
    }
  }
  return out.str();
}

class StoreWriters : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fingerbench::testing::fresh_test_dir("test-bench-tmp");
    sweep_ = dir_ / "sweep.yaml";
    std::ofstream(sweep_) << kSweep;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fb::SweepJob job(const std::string& out, bool fake = true) const {
    fb::SweepJob j;
    j.sweep_file = sweep_;
    j.out = dir_ / out;
    j.fake_trials = fake;
    j.run.stop_evaluator = fb::fake_stop_quality;
    return j;
  }
  static fb::SweepJobResult run(
      const fb::SweepJob& j,
      const fb::TrialFunction& f = [](const TrialRequest& r) { return fb::fake_trial(r); }) {
    return fb::execute_sweep(j, f, {});
  }
  // The files of the test folder other than the sweep file, sorted.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path() != sweep_) names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
  fs::path sweep_;
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_F(StoreWriters, ASecondWriterIsRefusedNamingTheHolderAndTheLockDiesWithIt) {
  const auto db = dir_ / "x.sqlite";
  {
    const auto lock = fb::WriterLock::acquire(db, "sweep");
    EXPECT_TRUE(fs::exists(fb::lock_path_of(db)));
    const auto e = message_of([&] { fb::WriterLock::acquire(db, "merge"); });
    EXPECT_NE(e.find("pid " + std::to_string(getpid()) + " on host " + host()), std::string::npos)
        << e;
    EXPECT_THROW(fb::WriterLock::acquire(db, "merge"), fb::DatabaseBusy);
  }
  EXPECT_FALSE(fs::exists(fb::lock_path_of(db)));  // a clean release leaves nothing
  EXPECT_NO_THROW(fb::WriterLock::acquire(db, "sweep"));

  // A holder killed with -9 leaves its lock file, but not the lock.
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const auto lock = fb::WriterLock::acquire(db, "sweep");
    const char c = 'x';
    (void)!write(ready[1], &c, 1);
    pause();
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  const auto e = message_of([&] { fb::WriterLock::acquire(db, "sweep"); });
  EXPECT_NE(e.find("pid " + std::to_string(child) + " on host"), std::string::npos) << e;
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_TRUE(fs::exists(fb::lock_path_of(db)));
  EXPECT_NO_THROW(fb::WriterLock::acquire(db, "sweep"));
  close(ready[0]);
  close(ready[1]);
}

TEST_F(StoreWriters, RefusedSweepResumeAndMergeTouchNothing) {
  run(job("a.sqlite"));
  const auto db = dir_ / "a.sqlite";
  const auto before = dump(db);
  const auto holder = fb::WriterLock::acquire(db, "sweep");
  auto resume = job("a.sqlite");
  resume.resume = true;
  EXPECT_THROW(run(resume), fb::DatabaseBusy);
  EXPECT_THROW(run(job("a.sqlite")), fb::DatabaseBusy);
  const fs::path inputs[] = {db};
  EXPECT_THROW(fb::merge_databases(dir_ / "m.sqlite", inputs), fb::DatabaseBusy);  // an input
  EXPECT_EQ(dump(db), before);  // no 'killed' row, no deleted error trials, no new experiment
  auto names = files();  // dump()'s own reading opens the WAL files: not the refused writers'
  std::erase_if(names,
                [](const std::string& n) { return n.ends_with("-wal") || n.ends_with("-shm"); });
  const std::vector<std::string> expected = {"a.sqlite", "a.sqlite.lock"};
  EXPECT_EQ(names, expected);
  // A new database is refused as well while someone holds its lock, and not created.
  const auto other = fb::WriterLock::acquire(dir_ / "b.sqlite", "merge");
  EXPECT_THROW(run(job("b.sqlite")), fb::DatabaseBusy);
  EXPECT_THROW(fb::merge_databases(dir_ / "b.sqlite", inputs), fb::DatabaseBusy);
  EXPECT_FALSE(fs::exists(dir_ / "b.sqlite"));
}

// Two fingerbench processes started together on one --out, 24 times: a sweep against a sweep,
// a sweep against a --resume, two --resumes, and a sweep against a merge into the same file.
TEST_F(StoreWriters, TwoProcessesRacingForOneDatabaseNeverCorruptIt) {
  const auto whole = dir_ / "whole.sqlite";
  ASSERT_EQ(fb::run_program({kBinary.string(), "sweep", sweep_.string(), "--fake-trials", "--jobs",
                             "1", "--out", whole.string()},
                            {dir_ / "whole.log", {}}),
            0)
      << read(dir_ / "whole.log");
  const std::vector<std::string> sweep = {
      kBinary.string(), "sweep", sweep_.string(), "--fake-trials", "--jobs", "1", "--out"};
  int anomalies = 0;
  int refusals = 0;
  for (int round = 0; round < 24; ++round) {
    const auto out = dir_ / ("race-" + std::to_string(round) + ".sqlite");
    std::array<std::vector<std::string>, 2> commands;
    for (auto& c : commands) {
      c = sweep;
      c.push_back(out.string());
    }
    switch (round % 4) {
      case 1:
        commands[1].push_back("--resume");
        break;
      case 2:
        commands[0].push_back("--resume");
        commands[1].push_back("--resume");
        break;
      case 3:
        commands[1] = {kBinary.string(), "merge", out.string(), whole.string()};
        break;
    }
    std::array<int, 2> status{};
    std::array<fs::path, 2> logs;
    {
      std::vector<std::thread> threads;
      for (int i = 0; i < 2; ++i) {
        logs[i] = dir_ / ("race-" + std::to_string(round) + "-" + std::to_string(i) + ".log");
        threads.emplace_back([&, i] { status[i] = fb::run_program(commands[i], {logs[i], {}}); });
      }
      for (auto& t : threads) t.join();
    }
    const auto why =
        "round " + std::to_string(round) + ": " + read(logs[0]) + " / " + read(logs[1]);
    bool ok = (status[0] == 0 || status[1] == 0);
    for (int i = 0; i < 2; ++i) {
      if (status[i] == 0) continue;
      const auto log = read(logs[i]);
      const bool busy = log.find("another writer has it open (pid ") != std::string::npos &&
                        log.find(" on host " + host()) != std::string::npos;
      const bool exists = log.find("already exists") != std::string::npos;
      ok = ok && status[i] == 1 && (busy || exists);
      refusals += busy ? 1 : 0;
    }
    ok = ok && scalar_text(out, "PRAGMA integrity_check") == "ok";
    ok = ok && count(out, "SELECT count(*) FROM trials") == kTrials;
    ok = ok && count(out, "SELECT count(*) FROM experiments WHERE status <> 'completed'") == 0;
    ok = ok && dump(out).find("fake") != std::string::npos;
    if (!ok) {
      ++anomalies;
      ADD_FAILURE() << why;
    }
  }
  EXPECT_EQ(anomalies, 0);
  // At least some rounds overlapped (the rest found the other's finished database).
  RecordProperty("busy_refusals", refusals);
  std::cout << "race: " << refusals << " of 24 rounds refused a live writer\n";
}

TEST_F(StoreWriters, FakeTrialsAreRecordedAndNeverMixedWithRealOnes) {
  run(job("fake.sqlite", true));
  const auto db = dir_ / "fake.sqlite";
  EXPECT_EQ(scalar_text(db, "SELECT value FROM meta WHERE key = 'trials'"), "fake");
  EXPECT_EQ(count(db, "SELECT count(*) FROM experiments WHERE fake_trials = 1"), 1);
  const auto before = dump(db);
  auto real = job("fake.sqlite", false);
  real.resume = true;
  const auto e = message_of([&] { run(real); });
  EXPECT_NE(e.find("holds fake trials, and this run would add real ones"), std::string::npos) << e;
  EXPECT_EQ(dump(db), before);

  // A real database (trials from another function, stored as real) does not merge with it.
  run(job("real.sqlite", false));
  EXPECT_EQ(scalar_text(dir_ / "real.sqlite", "SELECT value FROM meta WHERE key = 'trials'"),
            "real");
  EXPECT_EQ(count(dir_ / "real.sqlite", "SELECT count(*) FROM experiments WHERE fake_trials = 0"),
            1);
  const fs::path inputs[] = {dir_ / "real.sqlite", db};
  const auto m = message_of([&] { fb::merge_databases(dir_ / "m.sqlite", inputs); });
  EXPECT_NE(m.find("fake.sqlite holds fake trials but"), std::string::npos) << m;
  EXPECT_NE(m.find("real.sqlite holds real ones"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir_ / "m.sqlite"));
}

TEST_F(StoreWriters, MergeRefusesTrialsThatDisagreeNamingBothFilesAndTheTrial) {
  auto shard1 = job("s1.sqlite");
  shard1.run.shard = fb::parse_shard("1/2");
  run(shard1);
  // The same plan run with other results (as another code revision would give).
  run(job("other.sqlite"), [](const TrialRequest& r) {
    auto result = fb::fake_trial(r);
    result.metrics.slip_mm += 1.0;
    return result;
  });
  const fs::path inputs[] = {dir_ / "s1.sqlite", dir_ / "other.sqlite"};
  const auto e = message_of([&] { fb::merge_databases(dir_ / "m.sqlite", inputs); });
  EXPECT_NE(e.find("merge: trial 0 differs between " + (dir_ / "s1.sqlite").string() + " and " +
                   (dir_ / "other.sqlite").string()),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("slip_mm"), std::string::npos) << e;
  EXPECT_NE(e.find(std::to_string(kTrials / 2 - 1) + " more trials differ"), std::string::npos)
      << e;
  EXPECT_FALSE(fs::exists(dir_ / "m.sqlite"));
  // Identical copies (wall times aside) merge, each trial once.
  run(job("copy.sqlite"));
  const fs::path agreeing[] = {dir_ / "s1.sqlite", dir_ / "copy.sqlite"};
  const auto stats = fb::merge_databases(dir_ / "m.sqlite", agreeing);
  EXPECT_EQ(stats.trials, static_cast<std::size_t>(kTrials));
  EXPECT_EQ(stats.duplicates, static_cast<std::size_t>(kTrials / 2));
}

TEST_F(StoreWriters, ARefusedResumeLeavesAnOldSchemaAlone) {
  run(job("v1.sqlite"));
  const auto db = dir_ / "v1.sqlite";
  {  // back to schema version 1
    fb::Database d(db, fb::Database::Mode::ReadWrite);
    fingerbench::testing::downgrade_to_schema_1(d);
  }
  const auto before = dump(db);
  auto other = job("v1.sqlite");
  std::ofstream(dir_ / "other.yaml") << "name: other\nscenario: paper-cylinder\nseeds: 2\n";
  other.sweep_file = dir_ / "other.yaml";
  other.resume = true;
  EXPECT_THROW(run(other), fb::SqliteError);  // another plan
  auto fake_into_real = job("v1.sqlite");     // no meta 'trials': real trials
  fake_into_real.resume = true;
  EXPECT_THROW(run(fake_into_real), fb::SqliteError);
  EXPECT_EQ(dump(db), before);
  auto real = job("v1.sqlite", false);
  real.resume = true;
  EXPECT_EQ(run(real).stats.already_stored, static_cast<std::size_t>(kTrials));
  EXPECT_EQ(scalar_text(db, "SELECT value FROM meta WHERE key = 'schema_version'"), "4");
}

TEST_F(StoreWriters, WhatAKilledWriterLeftIsRemovedByTheNextOne) {
  run(job("a.sqlite"));
  // As kill -9 of a merge into m.sqlite (pid 99999) leaves them: its temporary database, WAL,
  // shared memory, the temporary's lock and the unlocked lock file of m.sqlite.
  for (const char* f : {"m.sqlite.tmp-99999", "m.sqlite.tmp-99999-wal", "m.sqlite.tmp-99999-shm",
                        "m.sqlite.tmp-99999.lock", "m.sqlite.lock"})
    std::ofstream(dir_ / f) << "left behind";
  const fs::path inputs[] = {dir_ / "a.sqlite"};
  fb::merge_databases(dir_ / "m.sqlite", inputs);
  const std::vector<std::string> after = {"a.sqlite", "m.sqlite"};
  EXPECT_EQ(files(), after);
  // The same for a sweep's own temporary.
  std::ofstream(dir_ / "b.sqlite.tmp-99999") << "left behind";
  run(job("b.sqlite"));
  const std::vector<std::string> swept = {"a.sqlite", "b.sqlite", "m.sqlite"};
  EXPECT_EQ(files(), swept);
}

TEST_F(StoreWriters, OutAsAFolderOrInAReadOnlyFolderSaysSo) {
  fs::create_directories(dir_ / "folder");
  auto j = job("folder");
  auto e = message_of([&] { run(j); });
  EXPECT_NE(e.find("folder: is a folder; a results database is a file"), std::string::npos) << e;
  j.resume = true;
  e = message_of([&] { run(j); });
  EXPECT_NE(e.find("is a folder"), std::string::npos) << e;
  // Root writes anywhere but in sysfs.
  fs::path read_only = "/sys";
  if (geteuid() != 0) {
    read_only = dir_ / "read-only";
    fs::create_directories(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
  }
  j = job("unused");
  j.out = read_only / "r.sqlite";
  e = message_of([&] { run(j); });
  EXPECT_NE(e.find("cannot create its lock file " + (read_only / "r.sqlite.lock").string()),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("the folder must be writable"), std::string::npos) << e;
  if (geteuid() != 0) fs::permissions(read_only, fs::perms::owner_all);
}

// Through the CLI: what is wrong with --report or the sweep's name is said before any trial
// runs, with exit 1 and no database.
TEST_F(StoreWriters, CommandLineChecksReportFolderAndNameBeforeTheSweep) {
  std::ofstream(dir_ / "a-file") << "x";
  const auto db = dir_ / "r.sqlite";
  const auto log = dir_ / "r.log";
  const std::vector<std::string> sweep = {kBinary.string(), "sweep", sweep_.string(),
                                          "--fake-trials",  "--out", db.string()};
  auto with = [&](std::vector<std::string> extra) {
    auto c = sweep;
    c.insert(c.end(), extra.begin(), extra.end());
    return fb::run_program(c, {log, {}});
  };
  EXPECT_EQ(with({"--report", (dir_ / "a-file").string()}), 1);
  EXPECT_NE(
      read(log).find("--report " + (dir_ / "a-file").string() + ": exists and is not a folder"),
      std::string::npos)
      << read(log);
  EXPECT_EQ(with({"--report", (dir_ / "a-file" / "sub").string()}), 1);
  EXPECT_NE(read(log).find("is not a folder"), std::string::npos) << read(log);
  EXPECT_FALSE(fs::exists(db));
  if (geteuid() == 0) {  // root writes anywhere but in sysfs
    EXPECT_EQ(with({"--report", "/sys/fingerbench-report"}), 1);
    EXPECT_NE(read(log).find("cannot write in /sys"), std::string::npos) << read(log);
  }
  EXPECT_FALSE(fs::exists(db));

  // The default --out is results/NAME.sqlite: a name with a path is refused at its line.
  std::ofstream(dir_ / "escape.yaml") << "name: ../../x\nscenario: paper-cylinder\n";
  EXPECT_EQ(
      fb::run_program({kBinary.string(), "sweep", (dir_ / "escape.yaml").string(), "--fake-trials"},
                      {log, {}}),
      1);
  EXPECT_NE(read(log).find("escape.yaml:1:7: key 'name': '../../x' is not a plain file name"),
            std::string::npos)
      << read(log);
  // --out a folder.
  EXPECT_EQ(fb::run_program({kBinary.string(), "sweep", sweep_.string(), "--fake-trials", "--out",
                             dir_.string()},
                            {log, {}}),
            1);
  EXPECT_NE(read(log).find("is a folder; a results database is a file"), std::string::npos)
      << read(log);
}

// kill -9 of a real `fingerbench merge` part-way: whatever it left beside OUT (its temporary
// database and WAL, the lock file) is gone after the next merge into OUT, which succeeds.
TEST_F(StoreWriters, KilledMergeLeavesNothingAfterTheNextOne) {
  std::ofstream(dir_ / "big.yaml")
      << "name: big\nscenario: paper-cylinder\nseeds: 400\nrecord_series: true\naxes:\n"
         "  - grid: {policy: [paper, open-loop], object.friction: [0.3, 0.6, 0.9]}\n";
  auto big = job("big.sqlite");
  big.sweep_file = dir_ / "big.yaml";
  run(big);
  const auto out = dir_ / "merged.sqlite";
  bool left_something = false;
  for (int delay_ms = 40; delay_ms <= 640 && !left_something; delay_ms *= 2) {
    fs::remove(out);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      execl(kBinary.c_str(), kBinary.c_str(), "merge", out.c_str(), (dir_ / "big.sqlite").c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    for (const auto& name : files())
      left_something |= name.starts_with("merged.sqlite.tmp-") || name == "merged.sqlite.lock";
  }
  fs::remove(out);  // if the last attempt finished before its kill
  const fs::path inputs[] = {dir_ / "big.sqlite"};
  EXPECT_EQ(fb::merge_databases(out, inputs).trials, 2400u);
  EXPECT_EQ(scalar_text(out, "PRAGMA integrity_check"), "ok");
  auto names = files();
  std::erase_if(names,
                [](const std::string& n) { return n.ends_with("-wal") || n.ends_with("-shm"); });
  const std::vector<std::string> expected = {"big.sqlite", "big.yaml", "merged.sqlite"};
  EXPECT_EQ(names, expected);
  RecordProperty("killed_merge_left_files", left_something ? 1 : 0);
}
