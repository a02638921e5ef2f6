// The report's Figure-6 plots of chosen trials: which trials are chosen, drawn from stored series
// without re-running, re-run from the stored request otherwise (and flagged when the re-run
// differs), explicit choices, and switched off.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/report.hpp"
#include "fingerbench/bench/report_figures.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/sweep_runner.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;
namespace sim = fingerbench::sim;

namespace {

constexpr const char* kSweep = R"(name: figures
scenario: default
seed: 9
seeds: 3
axes:
  - grid:
      policy: [paper, open-loop]
      object.friction: [0.2, 0.7]
)";

class ReportFigures : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(FINGERBENCH_BINARY_DIR) / "test-bench-tmp" /
           (std::string("ReportFigures-") + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path sweep(bool series) {
    const auto db = dir_ / (series ? "series.sqlite" : "plain.sqlite");
    std::ofstream(dir_ / "s.yaml")
        << kSweep << "record_series: " << (series ? "true" : "false") << "\n";
    fb::SweepJob job;
    job.sweep_file = dir_ / "s.yaml";
    job.out = db;
    fb::execute_sweep(job, [](const sim::TrialRequest& r) { return fb::fake_trial(r); }, {});
    return db;
  }

  std::int64_t first(const fs::path& db, const std::string& where) const {
    fb::Database d(db, fb::Database::Mode::ReadOnly);
    fb::Statement q(d, "SELECT coalesce(min(trial_index), -1) FROM trials WHERE " + where);
    q.step();
    return q.int64(0);
  }

  fs::path dir_;
};

}  // namespace

TEST_F(ReportFigures, ChoosesTheFirstStopThenTheFirstCompletedTrialOfEachPolicy) {
  const auto db_path = sweep(false);
  fb::Database db(db_path, fb::Database::Mode::ReadOnly);
  std::vector<std::int64_t> expected;
  for (const char* kind :
       {"outcome LIKE '%_stop'", "outcome = 'completed'", "outcome = 'dropped'"}) {
    for (const char* policy : {"paper", "open-loop"}) {
      const auto i = first(db_path, std::string(kind) + " AND policy = '" + policy + "'");
      if (i >= 0) expected.push_back(i);
    }
  }
  ASSERT_GE(expected.size(), 3u);
  const auto all = fb::choose_figure_trials(db, 100);
  ASSERT_EQ(all.size(), expected.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].trial_index, expected[i]) << i;
  EXPECT_NE(all[0].why.find("first stop of policy paper"), std::string::npos) << all[0].why;
  const auto two = fb::choose_figure_trials(db, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].trial_index, expected[1]);
}

TEST_F(ReportFigures, StoredSeriesAreDrawnWithoutRerunning) {
  const auto db = sweep(true);
  std::atomic<int> reruns{0};
  fb::ReportOptions options;
  options.figures.max_trials = 2;
  options.figures.rerun = [&](const sim::TrialRequest& r) {
    ++reruns;
    return fb::fake_trial(r);
  };
  fb::write_report(db, dir_ / "out", options);
  EXPECT_EQ(reruns.load(), 0);
  EXPECT_TRUE(options.figure_warning.empty()) << options.figure_warning;
  const auto stop = first(db, "outcome LIKE '%_stop' AND policy = 'paper'");
  ASSERT_GE(stop, 0);
  const auto folder = dir_ / "out" / "figures" / ("trial-" + std::to_string(stop));
  EXPECT_TRUE(fs::exists(folder / "figure.png"));
  std::ifstream csv(folder / "series.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1u + 30u);  // header + the fake's 30 stored samples
  std::stringstream md;
  md << std::ifstream(dir_ / "out" / "report.md").rdbuf();
  EXPECT_NE(md.str().find("figures/trial-" + std::to_string(stop) + "/figure.png"),
            std::string::npos);
  EXPECT_NE(md.str().find("series as stored by the sweep"), std::string::npos);
}

TEST_F(ReportFigures, RerunsUseTheStoredRequestAndFlagADifferentResult) {
  const auto db_path = sweep(false);
  fb::Database db(db_path, fb::Database::Mode::ReadOnly);
  const auto stop = first(db_path, "outcome LIKE '%_stop'");
  const auto completed = first(db_path, "outcome = 'completed'");
  ASSERT_GE(stop, 0);
  ASSERT_GE(completed, 0);
  // The request is rebuilt exactly: a deterministic trial function reproduces the stored row.
  fb::FigureOptions options;
  options.trials = {stop, completed, 99999};
  options.rerun = [](const sim::TrialRequest& r) {
    EXPECT_TRUE(r.record_series);
    EXPECT_TRUE(r.record_replay);  // the 3-D replay page beside the figure
    return fb::fake_trial(r);
  };
  std::string warning;
  auto figures = fb::write_figures(db_path, dir_ / "same", options, warning);
  ASSERT_EQ(figures.size(), 2u);
  for (const auto& f : figures) EXPECT_TRUE(f.rerun_matches) << f.caption;
  EXPECT_NE(warning.find("trial 99999: not in the database"), std::string::npos) << warning;
  EXPECT_TRUE(fs::exists(dir_ / "same" / figures[0].file));

  // A simulator that ends differently is flagged, in the caption and the warning.
  options.trials = {stop};
  options.rerun = [](const sim::TrialRequest& r) {
    auto result = fb::fake_trial(r);
    result.outcome = sim::TrialOutcome::Completed;
    return result;
  };
  warning.clear();
  figures = fb::write_figures(db_path, dir_ / "other", options, warning);
  ASSERT_EQ(figures.size(), 1u);
  EXPECT_FALSE(figures[0].rerun_matches);
  EXPECT_NE(figures[0].caption.find("the re-run ended completed"), std::string::npos)
      << figures[0].caption;
  EXPECT_NE(warning.find("differs"), std::string::npos) << warning;
}

TEST_F(ReportFigures, SwitchedOffOrTablesOnlyMeansNoFigures) {
  const auto db = sweep(true);
  fb::ReportOptions options;
  options.figures.enabled = false;
  options.script = dir_ / "no-plots.py";  // plots.py's output is not what this test is about
  fb::write_report(db, dir_ / "off", options);
  EXPECT_FALSE(fs::exists(dir_ / "off" / "figures"));
  fb::ReportOptions tables;
  tables.plots = false;
  fb::write_report(db, dir_ / "tables", tables);
  EXPECT_FALSE(fs::exists(dir_ / "tables" / "figures"));
  EXPECT_TRUE(fs::exists(dir_ / "tables" / "report.md"));
}

TEST_F(ReportFigures, StoredSeriesKeepEachFingertipsPosition) {
  std::ofstream(dir_ / "s.yaml") << kSweep << "record_series: true\n";
  const auto tip = [](std::size_t sample, std::size_t finger, std::size_t axis) {
    return 0.001 * static_cast<double>(sample) - 0.25 * static_cast<double>(finger) +
           0.125 * static_cast<double>(axis);
  };
  fb::SweepJob job;
  job.sweep_file = dir_ / "s.yaml";
  job.out = dir_ / "tips.sqlite";
  fb::execute_sweep(job,
                    [&](const sim::TrialRequest& r) {
                      auto result = fb::fake_trial(r);
                      for (std::size_t i = 0; i < result.series.size(); ++i)
                        for (std::size_t f = 0; f < 3; ++f)
                          for (std::size_t k = 0; k < 3; ++k)
                            result.series[i].fingertip_m[f][k] = tip(i, f, k);
                      return result;
                    },
                    {});
  fb::Database db(job.out, fb::Database::Mode::ReadOnly);
  const auto stored = fb::stored_trial(db, 0);
  ASSERT_TRUE(stored.has_value());
  ASSERT_FALSE(stored->series.empty());
  for (std::size_t i = 0; i < stored->series.size(); ++i)
    for (std::size_t f = 0; f < 3; ++f)
      for (std::size_t k = 0; k < 3; ++k)
        EXPECT_EQ(stored->series[i].fingertip_m[f][k], tip(i, f, k)) << i << " " << f << " " << k;
}
