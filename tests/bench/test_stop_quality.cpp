// Stop quality in sweeps and reports: every stop evaluated by its counterfactual continuation,
// stored with the trial, the same for any --jobs, switchable off, tabulated in the report; the
// schema upgrade from version 1; and the report's Figure-6 plots of chosen trials.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fingerbench/bench/export_csv.hpp"
#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/merge.hpp"
#include "fingerbench/bench/report.hpp"
#include "fingerbench/bench/report_figures.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/sweep_runner.hpp"
#include "fingerbench/io/config.hpp"
#include "fingerbench/sim/stop_quality.hpp"
#include "fingerbench/sim/trial.hpp"
#include "schema_v1.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;
namespace sim = fingerbench::sim;

namespace {

class StopQuality : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(FINGERBENCH_BINARY_DIR) / "test-bench-tmp" /
           (std::string("StopQuality-") + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

  fb::SweepJob job(const fs::path& sweep, const std::string& out, int jobs) const {
    fb::SweepJob j;
    j.sweep_file = sweep;
    j.out = dir_ / out;
    j.run.jobs = jobs;
    j.run.stop_evaluator = fb::fake_stop_quality;
    return j;
  }

  static fb::SweepJobResult run_fake(const fb::SweepJob& j) {
    return fb::execute_sweep(j, [](const sim::TrialRequest& r) { return fb::fake_trial(r); }, {});
  }

  std::int64_t count(const std::string& db, const std::string& sql) const {
    fb::Database d(dir_ / db, fb::Database::Mode::ReadOnly);
    fb::Statement q(d, sql);
    q.step();
    return q.int64(0);
  }

  static std::string read(const fs::path& p) {
    std::stringstream s;
    s << std::ifstream(p).rdbuf();
    return s.str();
  }

  fs::path dir_;
};

// The stop columns of every trial except the evaluation's wall time.
std::string stop_columns(const fs::path& db_path) {
  fb::Database db(db_path, fb::Database::Mode::ReadOnly);
  fb::Statement q(db,
                  "SELECT trial_index, outcome, slip_mm, stop_evaluated, stop_justified, "
                  "stop_rule, counterfactual_policy, counterfactual_outcome, "
                  "counterfactual_slip_mm, counterfactual_contact_breaks, stop_note FROM trials "
                  "ORDER BY trial_index");
  std::string out;
  while (q.step()) {
    for (int c = 0; c < q.column_count(); ++c) out += (q.is_null(c) ? "NULL" : q.text(c)) + "|";
    out += "\n";
  }
  return out;
}

// The paper cylinder with a change threshold so low that the paper policy stops early in the
// task (pressure_change_stop); its stop-free counterfactual then runs the whole task, on a path
// shortened to keep the test quick.
constexpr const char* kRealSweep = R"(name: stop-quality-real
scenario: paper-cylinder
seeds: [0, 1]
base:
  sensor.noise_std_kpa: 0.3
  thresholds.F1.change_kpa: 1
  thresholds.F2.change_kpa: 1
  thresholds.F3.change_kpa: 1
  path.translate_m: [0, -0.01, 0]
  path.steps: 150
axes:
  - grid: {policy: [paper]}
)";

// Policies with a stop-free variant (paper), without one (rebaseline), and one that never stops
// in the fake (open-loop).
constexpr const char* kFakeSweep = R"(name: stop-quality-fake
scenario: default
seed: 3
seeds: 4
axes:
  - grid:
      policy: [paper, rebaseline, open-loop]
      object.friction: [0.3, 0.5]
  - zip: {object: [tin, mug], object.mass: [0.2, 0.4]}
)";

}  // namespace

TEST_F(StopQuality, RealStopsAreEvaluatedAndStoredIdenticallyForOneAndTwoJobs) {
  const auto sweep = write("real.yaml", kRealSweep);
  const fb::StopEvaluator evaluate = [](const sim::TrialRequest& request,
                                        const sim::TrialResult& result,
                                        const sim::StopQualityOptions& options) {
    return sim::evaluate_stop(request, result, options);
  };
  for (const auto& [name, jobs] : {std::pair{"one.sqlite", 1}, std::pair{"two.sqlite", 2}}) {
    auto j = job(sweep, name, jobs);
    j.run.stop_evaluator = evaluate;
    const auto r = fb::execute_sweep(j, sim::run_trial, {});
    EXPECT_EQ(r.stats.ran, 2u);
    EXPECT_EQ(r.stats.errors, 0u) << r.stats.first_error;
  }
  const std::string stops = "SELECT count(*) FROM trials WHERE outcome LIKE '%_stop'";
  ASSERT_GT(count("one.sqlite", stops), 0) << stop_columns(dir_ / "one.sqlite");
  EXPECT_EQ(stop_columns(dir_ / "one.sqlite"), stop_columns(dir_ / "two.sqlite"));
  // Every stop has a verdict, from the stop-free variant, consistent with the default rule.
  EXPECT_EQ(count("one.sqlite",
                  stops + " AND stop_evaluated = 1 AND counterfactual_policy = 'paper-no-stops' "
                          "AND counterfactual_outcome IN ('completed', 'dropped', 'timeout') "
                          "AND stop_rule = 'dropped or slip > 2 mm' AND stop_justified = "
                          "(counterfactual_outcome = 'dropped' OR counterfactual_slip_mm > 2.0)"),
            count("one.sqlite", stops));

  // The stored counterfactual is what the stop-free policy does from the same request.
  fb::Database db(dir_ / "one.sqlite", fb::Database::Mode::ReadOnly);
  fb::Statement q(db,
                  "SELECT trial_index, counterfactual_outcome, counterfactual_slip_mm FROM trials "
                  "WHERE stop_evaluated = 1 ORDER BY trial_index LIMIT 1");
  ASSERT_TRUE(q.step());
  auto request = fb::stored_request(db, q.int64(0));
  request.overrides.emplace_back("policy", "paper-no-stops");
  const auto counterfactual = sim::run_trial(request);
  EXPECT_EQ(sim::to_string(counterfactual.outcome), q.text(1));
  EXPECT_EQ(counterfactual.metrics.slip_mm, q.real(2));

  // The report tabulates it, and draws the first stop, re-run bit-identically.
  fb::ReportOptions options;
  options.figures.max_trials = 1;
  const auto data = fb::write_report(dir_ / "one.sqlite", dir_ / "report", options);
  ASSERT_EQ(data.stops_by_policy.size(), 1u);
  const auto& paper = data.stops_by_policy[0];
  EXPECT_EQ(paper.stops, count("one.sqlite", stops));
  EXPECT_EQ(paper.evaluated, paper.stops);
  EXPECT_EQ(paper.justified.successes, count("one.sqlite", stops + " AND stop_justified = 1"));
  EXPECT_EQ(paper.unjustified, count("one.sqlite", stops + " AND stop_justified = 0"));
  const auto md = read(dir_ / "report" / "report.md");
  EXPECT_NE(md.find("## Stop quality"), std::string::npos);
  EXPECT_NE(md.find("| paper | tin | " + std::to_string(paper.stops) + " | " +
                    std::to_string(paper.evaluated) + " | "),
            std::string::npos)
      << md;
  EXPECT_TRUE(options.figure_warning.empty()) << options.figure_warning;
  EXPECT_NE(md.find("reproduced the stored outcome and slip exactly"), std::string::npos) << md;
  fb::Statement first(db, "SELECT min(trial_index) FROM trials WHERE outcome LIKE '%_stop'");
  ASSERT_TRUE(first.step());
  const auto folder = dir_ / "report" / "figures" / ("trial-" + first.text(0));
  EXPECT_TRUE(fs::exists(folder / "figure.png")) << folder;
  EXPECT_NE(read(folder / "series.csv").find("stop:pressure_change:"), std::string::npos);
  EXPECT_NE(md.find("figures/trial-" + first.text(0) + "/figure.png"), std::string::npos);
}

TEST_F(StopQuality, SweepFileAndJobSwitchItOff) {
  const auto on = write("on.yaml", kFakeSweep);
  const auto off = write("off.yaml", std::string(kFakeSweep) + "stop_quality: false\n");
  run_fake(job(on, "on.sqlite", 2));
  run_fake(job(off, "off.sqlite", 2));
  auto cli_off = job(on, "cli-off.sqlite", 2);
  cli_off.stop_quality = false;  // --no-stop-quality
  run_fake(cli_off);
  const std::string evaluated = "SELECT count(*) FROM trials WHERE stop_evaluated IS NOT NULL";
  const std::string stops = "SELECT count(*) FROM trials WHERE outcome LIKE '%_stop'";
  ASSERT_GT(count("on.sqlite", stops), 0);
  EXPECT_EQ(count("on.sqlite", evaluated), count("on.sqlite", stops));
  EXPECT_EQ(count("off.sqlite", evaluated), 0);
  EXPECT_EQ(count("cli-off.sqlite", evaluated), 0);
  // The plan, and so the trials, are the same either way.
  EXPECT_EQ(count("off.sqlite", stops), count("on.sqlite", stops));
  const auto d = fb::compute_report(dir_ / "off.sqlite");
  int not_asked = 0;
  for (const auto& g : d.stops_by_policy) {
    EXPECT_EQ(g.evaluated, 0);
    not_asked += g.not_asked;
  }
  EXPECT_EQ(not_asked, count("off.sqlite", stops));
}

TEST_F(StopQuality, SweepFileSetsTheToleranceAndRejectsBadValues) {
  const auto strict =
      write("strict.yaml", std::string(kFakeSweep) + "stop_quality: {slip_tolerance_mm: 1000}\n");
  run_fake(job(strict, "strict.sqlite", 1));
  EXPECT_GT(count("strict.sqlite", "SELECT count(*) FROM trials WHERE stop_evaluated = 1"), 0);
  EXPECT_EQ(count("strict.sqlite",
                  "SELECT count(*) FROM trials WHERE stop_evaluated = 1 AND (stop_rule <> "
                  "'dropped or slip > 1000 mm' OR stop_justified <> (counterfactual_outcome = "
                  "'dropped'))"),
            0);
  for (const char* bad : {"stop_quality: maybe\n", "stop_quality: {slip_tolerance: 2}\n",
                          "stop_quality: {slip_tolerance_mm: -1}\n"}) {
    const auto path = write("bad.yaml", std::string(kFakeSweep) + bad);
    try {
      run_fake(job(path, "bad.sqlite", 1));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const fingerbench::io::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml:10:"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir_ / "bad.sqlite")) << bad;
  }
}

TEST_F(StopQuality, ReportCountsJustifiedAndUnjustifiedStopsPerPolicyAndObject) {
  run_fake(job(write("s.yaml", kFakeSweep), "r.sqlite", 2));
  const auto d = fb::compute_report(dir_ / "r.sqlite");
  ASSERT_EQ(d.stops_by_policy.size(), 3u);
  for (const auto& g : d.stops_by_policy) {
    const std::string where = "policy = '" + g.policy + "' AND outcome LIKE '%_stop'";
    const std::string sql = "SELECT count(*) FROM trials WHERE " + where;
    EXPECT_EQ(g.stops, count("r.sqlite", sql)) << g.policy;
    EXPECT_EQ(g.evaluated, count("r.sqlite", sql + " AND stop_evaluated = 1")) << g.policy;
    EXPECT_EQ(g.not_evaluated, count("r.sqlite", sql + " AND stop_evaluated = 0")) << g.policy;
    EXPECT_EQ(g.justified.successes, count("r.sqlite", sql + " AND stop_justified = 1"));
    EXPECT_EQ(g.unjustified, count("r.sqlite", sql + " AND stop_justified = 0"));
    EXPECT_EQ(g.justified.trials, g.evaluated);
    if (g.evaluated > 0) {
      EXPECT_LE(g.justified.low, g.justified.estimate);
      EXPECT_GE(g.justified.high, g.justified.estimate);
    }
  }
  // rebaseline has no stop-free variant: its stops are not evaluated, and the report says why.
  EXPECT_EQ(d.stops_by_policy[1].policy, "rebaseline");
  EXPECT_GT(d.stops_by_policy[1].not_evaluated, 0);
  EXPECT_EQ(d.stops_by_policy[1].evaluated, 0);
  ASSERT_FALSE(d.stop_notes.empty());
  EXPECT_NE(d.stop_notes[0].first.find("no stop-free variant"), std::string::npos);
  int by_object = 0;
  for (const auto& g : d.stops_by_policy_object) {
    by_object += g.policy == "paper" ? g.stops : 0;
    EXPECT_GT(g.stops, 0);
  }
  EXPECT_EQ(by_object, d.stops_by_policy[0].stops);
  const auto md = fb::report_markdown(d, {});
  EXPECT_NE(md.find("| rebaseline | " + std::to_string(d.stops_by_policy[1].stops) + " | 0 | – |"),
            std::string::npos)
      << md;
  EXPECT_NE(fb::report_html(d, {}).find("<h2 id=\"stop-quality\">Stop quality</h2>"),
            std::string::npos);
}

TEST_F(StopQuality, Version1DatabaseIsUpgradedAndResumesMergesAndReruns) {
  const auto sweep =
      write("s.yaml", std::string(kFakeSweep) + "base: {sensor.noise_std_kpa: 0.2}\n");
  auto first = job(sweep, "v1.sqlite", 1);
  first.run.shard = fb::parse_shard("1/2");
  run_fake(first);
  {  // Turn it into a version-1 database.
    fb::Database db(dir_ / "v1.sqlite", fb::Database::Mode::ReadWrite);
    fingerbench::testing::downgrade_to_schema_1(db);
  }
  // Resume the other half into it: the open upgrades it, the new rows have their evaluation.
  auto resume = job(sweep, "v1.sqlite", 2);
  resume.resume = true;
  const auto r = run_fake(resume);
  EXPECT_EQ(r.stats.already_stored, r.stats.ran);  // shard 1/2 was stored, 2/2 runs now
  EXPECT_EQ(count("v1.sqlite", "SELECT value FROM meta WHERE key = 'schema_version'"), 4);
  EXPECT_EQ(count("v1.sqlite",
                  "SELECT count(*) FROM trials WHERE trial_index % 2 = 0 AND stop_evaluated IS "
                  "NOT NULL"),
            0);  // old rows: not asked
  EXPECT_GT(count("v1.sqlite",
                  "SELECT count(*) FROM trials WHERE trial_index % 2 = 1 AND stop_evaluated = 1"),
            0);
  // An old row's request is rebuilt without the override order; stored_request checks it
  // against the stored trial id.
  fb::Database db(dir_ / "v1.sqlite", fb::Database::Mode::ReadOnly);
  EXPECT_NO_THROW(fb::stored_request(db, 0));
  EXPECT_NO_THROW(fb::stored_request(db, 1));
  const fs::path inputs[] = {dir_ / "v1.sqlite"};
  EXPECT_EQ(fb::merge_databases(dir_ / "merged.sqlite", inputs).trials,
            static_cast<std::size_t>(count("v1.sqlite", "SELECT count(*) FROM trials")));
  EXPECT_EQ(stop_columns(dir_ / "merged.sqlite"), stop_columns(dir_ / "v1.sqlite"));
  EXPECT_GT(fb::export_csv(dir_ / "v1.sqlite", dir_ / "v1.csv"), 0u);
  EXPECT_NE(read(dir_ / "v1.csv").find(",stop_evaluated,"), std::string::npos);
}
