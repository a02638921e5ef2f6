// Sweeps end to end with the fake trial and its stop evaluation: --jobs independence, resume after
// an interruption or a kill -9, shard + merge, CSV export, and nothing written on bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "fingerbench/bench/export_csv.hpp"
#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/merge.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/sweep_runner.hpp"
#include "test_dir.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;
using fingerbench::sim::TrialRequest;
using fingerbench::sim::TrialResult;

namespace {

constexpr const char* kSweep = R"(name: run-test
scenario: paper-cylinder
seed: 5
seeds: 3
record_series: true
base:
  object.mass: 0.3
axes:
  - grid:
      policy: [paper, open-loop]
      object.friction: [0.3, 0.6, 0.9]
  - random:
      samples: 2
      params:
        sensor.noise_std_kpa: {uniform: [0.0, 2.0]}
)";
constexpr std::size_t kTrials = 2 * 3 * 2 * 3;

class SweepRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fingerbench::testing::fresh_test_dir("test-bench-tmp");
    sweep_ = write("sweep.yaml", kSweep);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  fb::SweepJob job(const std::string& out, int jobs = 1) const {
    fb::SweepJob j;
    j.sweep_file = sweep_;
    j.out = dir_ / out;
    j.run.jobs = jobs;
    j.run.stop_evaluator = fb::fake_stop_quality;
    return j;
  }

  static fb::SweepJobResult run(const fb::SweepJob& j, const fb::TrialFunction& f = fake) {
    return fb::execute_sweep(j, f, {});
  }

  static TrialResult fake(const TrialRequest& r) { return fb::fake_trial(r); }

  fs::path dir_;
  fs::path sweep_;
};

// Every stored result except what legitimately differs between runs (wall times, which run of
// the experiments table wrote the row).
std::string contents(const fs::path& db_path) {
  fb::Database db(db_path, fb::Database::Mode::ReadOnly);
  std::ostringstream out;
  const char* queries[] = {
      "SELECT trial_index, trial_id, scenario, object, policy, seed, outcome, stop_finger, "
      "goal_error_mm, slip_mm, contact_breaks_f1, contact_breaks_f2, contact_breaks_f3, "
      "readjustments_f1, readjustments_f2, readjustments_f3, min_pressure_kpa_f1, "
      "min_pressure_kpa_f2, min_pressure_kpa_f3, max_pressure_kpa_f1, max_pressure_kpa_f2, "
      "max_pressure_kpa_f3, sim_time_s, params_json, error, stop_evaluated, stop_justified, "
      "stop_rule, counterfactual_policy, counterfactual_outcome, counterfactual_slip_mm, "
      "counterfactual_contact_breaks, stop_note FROM trials ORDER BY trial_index",
      "SELECT * FROM trial_params ORDER BY trial_index, key",
      "SELECT * FROM trial_series ORDER BY trial_index, sample",
      "SELECT * FROM trial_events ORDER BY trial_index, event",
      "SELECT * FROM meta ORDER BY key",
      "SELECT * FROM swept_keys ORDER BY position",
  };
  for (const char* sql : queries) {
    fb::Statement q(db, sql);
    while (q.step()) {
      for (int c = 0; c < q.column_count(); ++c) out << q.text(c) << '|';
      out << '\n';
    }
    out << "--\n";
  }
  return out.str();
}

std::int64_t count(const fs::path& db_path, const std::string& sql) {
  fb::Database db(db_path, fb::Database::Mode::ReadOnly);
  fb::Statement q(db, sql);
  q.step();
  return q.int64(0);
}

}  // namespace

TEST_F(SweepRun, OneAndTwoJobsGiveIdenticalDatabases) {
  const auto one = run(job("one.sqlite", 1));
  const auto two = run(job("two.sqlite", 2));
  EXPECT_EQ(one.status, "completed");
  EXPECT_EQ(one.stats.ran, kTrials);
  EXPECT_EQ(two.stats.ran, kTrials);
  const auto a = contents(dir_ / "one.sqlite");
  EXPECT_EQ(a, contents(dir_ / "two.sqlite"));
  EXPECT_EQ(count(dir_ / "one.sqlite", "SELECT count(*) FROM trials"),
            static_cast<std::int64_t>(kTrials));
  EXPECT_EQ(count(dir_ / "one.sqlite", "SELECT count(*) FROM trial_series"),
            static_cast<std::int64_t>(kTrials * 30));
  // Rows are keyed by plan index (the rowid), whatever the completion order.
  EXPECT_EQ(count(dir_ / "two.sqlite", "SELECT count(*) FROM trials WHERE rowid = trial_index"),
            static_cast<std::int64_t>(kTrials));
  EXPECT_EQ(count(dir_ / "two.sqlite", "SELECT max(trial_index) FROM trials"),
            static_cast<std::int64_t>(kTrials) - 1);
  // The fake paper policy stops in some trials, and every stop was evaluated (the comparison
  // above then covers the stop columns too); open-loop never stops.
  EXPECT_GT(count(dir_ / "one.sqlite", "SELECT count(*) FROM trials WHERE stop_evaluated = 1"), 0);
  EXPECT_EQ(count(dir_ / "one.sqlite",
                  "SELECT count(*) FROM trials WHERE outcome LIKE '%_stop' AND "
                  "(stop_evaluated IS NOT 1 OR counterfactual_wall_s IS NULL)"),
            0);
  EXPECT_EQ(count(dir_ / "one.sqlite",
                  "SELECT count(*) FROM trials WHERE outcome NOT LIKE '%_stop' AND "
                  "stop_evaluated IS NOT NULL"),
            0);
}

TEST_F(SweepRun, ExperimentRowRecordsProvenance) {
  run(job("p.sqlite"));
  fb::Database db(dir_ / "p.sqlite", fb::Database::Mode::ReadOnly);
  fb::Statement q(db,
                  "SELECT sweep_text, status, finished_at, compiler, bullet_version, "
                  "cpu_model, git_revision FROM experiments");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text(0), kSweep);
  EXPECT_EQ(q.text(1), "completed");
  EXPECT_FALSE(q.is_null(2));
  EXPECT_FALSE(q.text(3).empty());
  EXPECT_NE(q.text(4).find("3."), std::string::npos);
  EXPECT_FALSE(q.text(5).empty());
  EXPECT_FALSE(q.text(6).empty());
}

TEST_F(SweepRun, ResumeSaysWhenTheStoredTrialsCameFromOtherCodeOrAnotherCpu) {
  run(job("r.sqlite"));
  auto again = job("r.sqlite");
  again.resume = true;
  EXPECT_TRUE(run(again).provenance_differences.empty());  // same code, same machine
  {
    fb::Database db(dir_ / "r.sqlite", fb::Database::Mode::ReadWrite);
    db.exec("UPDATE experiments SET git_revision = 'abc123', cpu_model = 'Other CPU' WHERE id = 1");
  }
  std::ostringstream progress;
  again.run.progress = &progress;
  const auto resumed = run(again);
  ASSERT_EQ(resumed.provenance_differences.size(), 2u);
  EXPECT_EQ(resumed.provenance_differences[0].rfind("git revision abc123 (this run: ", 0), 0u)
      << resumed.provenance_differences[0];
  EXPECT_EQ(resumed.provenance_differences[1].rfind("cpu model Other CPU (this run: ", 0), 0u)
      << resumed.provenance_differences[1];
  EXPECT_NE(progress.str().find("sweep: warning: resuming trials made with another git revision"),
            std::string::npos)
      << progress.str();
}

TEST_F(SweepRun, ResumeAfterInterruptionRunsOnlyTheMissingTrials) {
  run(job("full.sqlite", 2));
  // Interrupted: the cancel flag rises after 7 trials have run.
  std::atomic<bool> cancel{false};
  std::atomic<int> calls{0};
  auto interrupted = job("part.sqlite", 2);
  interrupted.run.cancel = &cancel;
  const auto first = run(interrupted, [&](const TrialRequest& r) {
    if (++calls >= 7) cancel = true;
    return fb::fake_trial(r);
  });
  EXPECT_EQ(first.status, "interrupted");
  const auto stored = count(dir_ / "part.sqlite", "SELECT count(*) FROM trials");
  EXPECT_GE(stored, 7);
  EXPECT_LT(stored, static_cast<std::int64_t>(kTrials));

  std::set<std::string> rerun;
  std::mutex mutex;
  auto resume = job("part.sqlite", 2);
  resume.resume = true;
  const auto second = run(resume, [&](const TrialRequest& r) {
    const std::lock_guard lock(mutex);
    EXPECT_TRUE(rerun.insert(fb::trial_id(r)).second);
    return fb::fake_trial(r);
  });
  EXPECT_EQ(second.status, "completed");
  EXPECT_EQ(second.stats.already_stored, static_cast<std::size_t>(stored));
  EXPECT_EQ(rerun.size() + static_cast<std::size_t>(stored), kTrials);
  EXPECT_EQ(contents(dir_ / "part.sqlite"), contents(dir_ / "full.sqlite"));
  EXPECT_EQ(count(dir_ / "part.sqlite", "SELECT count(*) FROM experiments"), 2);
}

TEST_F(SweepRun, FailingTrialIsStoredAsAnErrorAndRetriedOnResume) {
  run(job("full.sqlite"));
  auto flaky = [](const TrialRequest& r) {
    for (const auto& [k, v] : r.overrides) {
      if (k == "object.friction" && v == "0.6") throw std::runtime_error("planner: unreachable");
    }
    return fb::fake_trial(r);
  };
  const auto first = run(job("part.sqlite", 2), flaky);
  EXPECT_EQ(first.status, "completed");
  EXPECT_EQ(first.stats.ran, kTrials);
  EXPECT_EQ(first.stats.errors, kTrials / 3);
  EXPECT_NE(first.stats.first_error.find("planner: unreachable"), std::string::npos);
  EXPECT_EQ(count(dir_ / "part.sqlite",
                  "SELECT count(*) FROM trials WHERE outcome = 'error' AND error LIKE 'planner:%' "
                  "AND slip_mm IS NULL"),
            static_cast<std::int64_t>(kTrials / 3));
  // Their parameters are kept, so the failing configurations can be found.
  EXPECT_EQ(count(dir_ / "part.sqlite",
                  "SELECT count(*) FROM trial_params p JOIN trials t USING (trial_index) WHERE "
                  "t.outcome = 'error' AND p.key = 'object.friction' AND p.value = '0.6'"),
            static_cast<std::int64_t>(kTrials / 3));
  auto resume = job("part.sqlite", 2);
  resume.resume = true;
  const auto second = run(resume);
  EXPECT_EQ(second.stats.ran, kTrials / 3);
  EXPECT_EQ(second.stats.errors, 0u);
  EXPECT_EQ(contents(dir_ / "part.sqlite"), contents(dir_ / "full.sqlite"));
}

TEST_F(SweepRun, StopOnErrorKeepsFinishedTrialsAndResumeCompletes) {
  run(job("full.sqlite"));
  std::atomic<int> calls{0};
  auto strict = job("part.sqlite");
  strict.run.stop_on_error = true;
  EXPECT_THROW(run(strict,
                   [&](const TrialRequest& r) {
                     if (++calls == 5) throw std::runtime_error("physics exploded");
                     return fb::fake_trial(r);
                   }),
               std::runtime_error);
  EXPECT_EQ(count(dir_ / "part.sqlite", "SELECT count(*) FROM trials"), 4);
  EXPECT_EQ(count(dir_ / "part.sqlite", "SELECT count(*) FROM experiments WHERE status='failed'"),
            1);
  auto resume = job("part.sqlite");
  resume.resume = true;
  EXPECT_EQ(run(resume).stats.ran, kTrials - 4);
  EXPECT_EQ(contents(dir_ / "part.sqlite"), contents(dir_ / "full.sqlite"));
}

TEST_F(SweepRun, KilledProcessLosesNoCommittedTrial) {
  run(job("full.sqlite"));
  const auto out = dir_ / "killed.sqlite";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // a slow sweep, killed below
    auto j = job("killed.sqlite", 2);
    try {
      fb::execute_sweep(j,
                        [](const TrialRequest& r) {
                          std::this_thread::sleep_for(std::chrono::milliseconds(40));
                          return fb::fake_trial(r);
                        },
                        {});
    } catch (...) {
    }
    _exit(0);
  }
  // Wait until some trials are committed, then kill -9 mid-sweep.
  std::int64_t stored = 0;
  for (int i = 0; i < 500 && stored < 6; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (fs::exists(out)) {
      try {
        stored = count(out, "SELECT count(*) FROM trials");
      } catch (const fb::SqliteError&) {  // the schema may not be visible yet
      }
    }
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto survived = count(out, "SELECT count(*) FROM trials");
  EXPECT_GE(survived, stored);
  EXPECT_LT(survived, static_cast<std::int64_t>(kTrials));
  auto resume = job("killed.sqlite", 2);
  resume.resume = true;
  const auto r = run(resume);
  EXPECT_EQ(r.stats.already_stored, static_cast<std::size_t>(survived));
  EXPECT_EQ(contents(out), contents(dir_ / "full.sqlite"));
  EXPECT_EQ(count(out, "SELECT count(*) FROM experiments WHERE status = 'killed'"), 1);
  EXPECT_EQ(count(out, "SELECT count(*) FROM experiments WHERE status = 'completed'"), 1);
}

TEST_F(SweepRun, ShardsMergedEqualTheUnshardedSweep) {
  run(job("all.sqlite"));
  auto s1 = job("s1.sqlite");
  s1.run.shard = fb::parse_shard("1/2");
  auto s2 = job("s2.sqlite", 2);
  s2.run.shard = fb::parse_shard("2/2");
  EXPECT_EQ(run(s1).stats.ran, kTrials / 2);
  EXPECT_EQ(run(s2).stats.ran, kTrials / 2);
  const fs::path inputs[] = {dir_ / "s2.sqlite", dir_ / "s1.sqlite"};
  const auto stats = fb::merge_databases(dir_ / "merged.sqlite", inputs);
  EXPECT_EQ(stats.trials, kTrials);
  EXPECT_EQ(stats.duplicates, 0u);
  EXPECT_EQ(contents(dir_ / "merged.sqlite"), contents(dir_ / "all.sqlite"));
  EXPECT_EQ(count(dir_ / "merged.sqlite", "SELECT count(*) FROM experiments"), 2);
  // Merging again into an existing file is refused.
  EXPECT_THROW(fb::merge_databases(dir_ / "merged.sqlite", inputs), std::invalid_argument);
}

TEST_F(SweepRun, MergeRefusesDatabasesOfDifferentSweeps) {
  run(job("a.sqlite"));
  auto other = job("b.sqlite");
  other.sweep_file = write("other.yaml", "name: other\nscenario: paper-cylinder\nseeds: 2\n");
  run(other);
  const fs::path inputs[] = {dir_ / "a.sqlite", dir_ / "b.sqlite"};
  try {
    fb::merge_databases(dir_ / "m.sqlite", inputs);
    FAIL() << "merge accepted different sweeps";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("b.sqlite"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "m.sqlite"));
}

TEST_F(SweepRun, ResumeRefusesADatabaseOfAnotherSweepAndCreateRefusesAnExistingOne) {
  run(job("a.sqlite"));
  const auto before = contents(dir_ / "a.sqlite");
  EXPECT_THROW(run(job("a.sqlite")), fb::SqliteError);  // no --resume: never overwrite
  auto other = job("a.sqlite");
  other.sweep_file = write("other.yaml", "name: other\nscenario: paper-cylinder\nseeds: 2\n");
  other.resume = true;
  EXPECT_THROW(run(other), fb::SqliteError);
  EXPECT_EQ(contents(dir_ / "a.sqlite"), before);
}

TEST_F(SweepRun, BadInputCreatesNoDatabase) {
  auto rejecting = [](const TrialRequest& r) {
    for (const auto& [k, v] : r.overrides) {
      if (k == "policy" && v == "telepathy") throw std::invalid_argument("unknown policy");
    }
  };
  const char* bad[] = {
      "name: x\nscenario: paper-cylinder\nsedes: 3\n",                       // unknown key
      "name: x\nscenario: paper-cylinder\nseeds: [1, two]\n",                // wrong type
      "name: x\nscenario: paper-cylinder\naxes:\n  - grid: {policy: []}\n",  // empty axis
      "name: x\nscenario: paper-cylinder\naxes:\n  - grid: {policy: [telepathy]}\n",
  };
  int n = 0;
  for (const char* text : bad) {
    auto j = job("bad.sqlite");
    j.sweep_file = write("bad" + std::to_string(n++) + ".yaml", text);
    EXPECT_THROW(fb::execute_sweep(j, fake, rejecting), std::exception) << text;
    EXPECT_FALSE(fs::exists(dir_ / "bad.sqlite")) << text;
  }
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().extension(), ".yaml") << entry.path();  // no temporary files either
  }
}

TEST_F(SweepRun, CsvExportHasOneRowPerTrialAndParamColumns) {
  run(job("e.sqlite"));
  EXPECT_EQ(fb::export_csv(dir_ / "e.sqlite", dir_ / "e.csv"), kTrials);
  std::ifstream in(dir_ / "e.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("trial_index,trial_id,", 0), 0u) << header;
  for (const char* column :
       {"outcome", "peak_pressure_kpa", ",policy,", "param.object.friction",
        "param.sensor.noise_std_kpa", "param.object.mass", "stop_evaluated", "stop_justified",
        "counterfactual_outcome", "counterfactual_slip_mm", "stop_note"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
  EXPECT_EQ(header.find("params_json"), std::string::npos);
  EXPECT_EQ(header.find("param.policy"), std::string::npos);  // the policy column says it
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','),
              std::count(header.begin(), header.end(), ','));
  }
  EXPECT_EQ(rows, kTrials);
}
