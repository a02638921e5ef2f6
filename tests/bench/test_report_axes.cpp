// The report's first figure and its table: rates per policy against the swept planner error and
// path length, on a store of hand-chosen outcomes whose counts and Wilson bounds are worked out
// below; the skip when a sweep has neither axis; a level that is not a number.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerbench/bench/report.hpp"
#include "fingerbench/bench/report_axes.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/sweep_runner.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;
namespace sim = fingerbench::sim;

namespace {

std::string override_of(const sim::TrialRequest& r, const std::string& key) {
  for (const auto& [k, v] : r.overrides) {
    if (k == key) return v;
  }
  return "";
}

// Outcomes chosen by hand from the cell, the same for every seed:
//   open-loop: completes at zero bias on the 2 mm path, drops otherwise;
//   paper: completes at zero bias; at bias -20 stops on the 2 mm path and throws (an error
//   trial) on the 10 mm path.
sim::TrialResult chosen_outcome(const sim::TrialRequest& r) {
  sim::TrialResult result;
  result.scenario = r.scenario;
  result.object = "tin";
  result.policy = override_of(r, "policy");
  result.seed = r.seed;
  const bool zero_bias = override_of(r, "planner.bias_counts") == "0";
  const bool short_path = override_of(r, "path.translate_m") == "[0, -0.002, 0]";
  if (result.policy == "open-loop") {
    result.outcome =
        zero_bias && short_path ? sim::TrialOutcome::Completed : sim::TrialOutcome::Dropped;
  } else if (zero_bias) {
    result.outcome = sim::TrialOutcome::Completed;
  } else if (short_path) {
    result.outcome = sim::TrialOutcome::WeakContactStop;
  } else {
    throw std::runtime_error("the planner could not reach the object");
  }
  return result;
}

class ReportAxes : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(FINGERBENCH_BINARY_DIR) / "test-bench-tmp" /
           (std::string("ReportAxes-") + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path sweep(const std::string& axes) {
    std::ofstream(dir_ / "s.yaml") << "name: axes\nscenario: default\nseed: 4\nseeds: 3\naxes:\n"
                                   << axes;
    fb::SweepJob job;
    job.sweep_file = dir_ / "s.yaml";
    job.out = dir_ / "r.sqlite";
    fb::execute_sweep(job, chosen_outcome, {});
    return job.out;
  }

  static fb::OutcomeAxes rates(const fs::path& db_path) {
    fb::Database db(db_path, fb::Database::Mode::ReadOnly);
    return fb::outcome_rates_by_axis(db, fb::compute_report(db_path).identity.swept_keys);
  }

  static std::string text(const fs::path& file) {
    std::stringstream s;
    s << std::ifstream(file).rdbuf();
    return s.str();
  }

  fs::path dir_;
};

constexpr const char* kErrorAndLength = R"(  - grid:
      policy: [open-loop, paper]
      planner.bias_counts: [0, -20]
      path.translate_m: [[0, -0.002, 0], [0, -0.01, 0]]
)";

// 95 % Wilson bounds (z = 1.959964), worked out from (p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) /
// (1 + z²/n): 3 of 6 -> [0.187616, 0.812384]; 0 of 6 -> [0, 0.390334]; 6 of 6 -> [0.609666, 1];
// 3 of 3 -> [0.438503, 1].
constexpr double kTolerance = 1e-6;

void expect_rate(const fb::Proportion& p, int count, int of, double low, double high) {
  EXPECT_EQ(p.successes, count);
  EXPECT_EQ(p.trials, of);
  EXPECT_NEAR(p.low, low, kTolerance);
  EXPECT_NEAR(p.high, high, kTolerance);
}

}  // namespace

TEST_F(ReportAxes, RatesPerPolicyAgainstErrorAndLength) {
  const auto axes = rates(sweep(kErrorAndLength));
  EXPECT_TRUE(axes.skip_reason.empty()) << axes.skip_reason;
  EXPECT_TRUE(axes.notes.empty());
  ASSERT_EQ(axes.axes.size(), 2u);

  const auto& error = axes.axes[0];
  EXPECT_EQ(error.role, "planner error");
  EXPECT_EQ(error.key, "planner.bias_counts");
  EXPECT_EQ(error.levels, (std::vector<double>{0.0, -20.0}));  // the error grows
  ASSERT_EQ(error.rates.size(), 4u);  // open-loop at 0, -20; paper at 0, -20
  // open-loop, bias 0: both lengths x 3 seeds, completed on the 2 mm path only.
  EXPECT_EQ(error.rates[0].policy, "open-loop");
  EXPECT_EQ(error.rates[0].trials, 6);
  expect_rate(error.rates[0].success, 3, 6, 0.187616, 0.812384);
  expect_rate(error.rates[0].stop, 0, 6, 0.0, 0.390334);
  expect_rate(error.rates[0].drop, 3, 6, 0.187616, 0.812384);
  // open-loop, bias -20: all 6 dropped.
  EXPECT_EQ(error.rates[1].level, "-20");
  expect_rate(error.rates[1].drop, 6, 6, 0.609666, 1.0);
  expect_rate(error.rates[1].success, 0, 6, 0.0, 0.390334);
  // paper, bias 0: all 6 completed; bias -20: 3 stops, the 3 errors out of n.
  EXPECT_EQ(error.rates[2].policy, "paper");
  expect_rate(error.rates[2].success, 6, 6, 0.609666, 1.0);
  EXPECT_EQ(error.rates[3].trials, 3);
  EXPECT_EQ(error.rates[3].errors, 3);
  expect_rate(error.rates[3].stop, 3, 3, 0.438503, 1.0);

  const auto& length = axes.axes[1];
  EXPECT_EQ(length.role, "path length");
  EXPECT_EQ(length.unit, "mm");
  ASSERT_EQ(length.levels.size(), 2u);
  EXPECT_DOUBLE_EQ(length.levels[0], 2.0);
  EXPECT_DOUBLE_EQ(length.levels[1], 10.0);
  ASSERT_EQ(length.rates.size(), 4u);
  // open-loop: 2 mm -> 3 of 6 completed (bias 0), 3 dropped; 10 mm -> 6 of 6 dropped.
  expect_rate(length.rates[0].success, 3, 6, 0.187616, 0.812384);
  expect_rate(length.rates[1].drop, 6, 6, 0.609666, 1.0);
  // paper: 2 mm -> 3 completed and 3 stops of 6; 10 mm -> 3 completed of 3, 3 errors.
  expect_rate(length.rates[2].success, 3, 6, 0.187616, 0.812384);
  expect_rate(length.rates[2].stop, 3, 6, 0.187616, 0.812384);
  EXPECT_EQ(length.rates[3].errors, 3);
  expect_rate(length.rates[3].success, 3, 3, 0.438503, 1.0);

  // Zero bias on the 2 mm path: both policies complete all 3 seeds.
  ASSERT_EQ(axes.baseline.size(), 2u);
  for (const auto& b : axes.baseline) {
    EXPECT_EQ(b.level, "planner.bias_counts = 0, path length 2 mm");
    expect_rate(b.success, 3, 3, 0.438503, 1.0);
  }
}

TEST_F(ReportAxes, TheFiguresComeFirstThenTheirTablesAndTheJson) {
  const auto db = sweep(kErrorAndLength);
  fb::ReportOptions options;
  options.figures.enabled = false;  // chosen_outcome has no series to draw
  fb::write_report(db, dir_ / "out", options);
  EXPECT_TRUE(options.plot_warning.empty()) << options.plot_warning;
  const auto md = text(dir_ / "out" / "report.md");
  const auto section = md.find("## Outcomes against planner error and path length");
  ASSERT_NE(section, std::string::npos) << md;
  const std::string link = "](plots/outcome_rates_by_axis.png)";
  const auto image = md.find(link);
  ASSERT_NE(image, std::string::npos) << md;
  EXPECT_LT(section, image);
  EXPECT_EQ(md.find("outcome_rates_by_axis.png", image + link.size()), std::string::npos);  // once
  EXPECT_TRUE(fs::exists(dir_ / "out" / "plots" / "outcome_rates_by_axis.png"));
  // Every figure before the first table.
  const auto last_image = md.rfind("](plots/");
  const auto first_table = md.find("\n| policy |");
  ASSERT_NE(first_table, std::string::npos) << md;
  EXPECT_LT(last_image, first_table) << md;
  const auto tables = md.find("## Rates against planner error and path length");
  ASSERT_NE(tables, std::string::npos) << md;
  EXPECT_LT(last_image, tables);
  EXPECT_LT(tables, md.find("## By policy"));
  EXPECT_NE(md.find("| open-loop | 0 | 6 | 50.0 [18.8–81.2] | 0.0 [0.0–39.0] | 50.0 [18.8–81.2] | "
                    "0 |",
                    tables),
            std::string::npos)
      << md;
  const auto baseline = md.find("### At planner.bias_counts = 0, path length 2 mm");
  ASSERT_NE(baseline, std::string::npos) << md;
  EXPECT_NE(
      md.find("| paper | 3 | 100.0 [43.9–100.0] | 0.0 [0.0–56.1] | 0.0 [0.0–56.1] | 0 |", baseline),
      std::string::npos)
      << md;

  const auto j = nlohmann::json::parse(text(dir_ / "out" / "outcome_axes.json"));
  ASSERT_EQ(j["axes"].size(), 2u);
  EXPECT_EQ(j["axes"][1]["key"], "path.translate_m");
  EXPECT_EQ(j["axes"][0]["rates"][3]["errors"], 3);
  EXPECT_EQ(j["baseline"][0]["success"]["count"], 3);
}

TEST_F(ReportAxes, HeatmapsArePolicyByEachSweptAxisWithoutItsZippedCompanions) {
  // path.steps is zipped with the path: one value per length, so no axis of its own.
  const auto db = sweep(
      "  - grid:\n      policy: [open-loop, paper]\n      planner.bias_counts: [0, -20]\n"
      "  - zip:\n      path.translate_m: [[0, -0.002, 0], [0, -0.01, 0]]\n"
      "      path.steps: [60, 300]\n");
  fb::ReportOptions options;
  options.figures.enabled = false;
  fb::write_report(db, dir_ / "out", options);
  ASSERT_TRUE(options.plot_warning.empty()) << options.plot_warning;
  const auto plots = nlohmann::json::parse(text(dir_ / "out" / "plots" / "plots.json"));
  std::vector<std::string> heatmaps;
  std::string path_caption;
  for (const auto& p : plots) {
    const std::string file = p["file"];
    if (file.starts_with("heatmap_")) heatmaps.push_back(file);
    if (file == "heatmap_policy__path_translate_m.png") path_caption = p["caption"];
  }
  EXPECT_EQ(heatmaps, (std::vector<std::string>{"heatmap_policy__planner_bias_counts.png",
                                                "heatmap_policy__path_translate_m.png"}));
  EXPECT_NE(path_caption.find("Zipped with it"), std::string::npos) << path_caption;
  EXPECT_NE(path_caption.find("path.steps"), std::string::npos) << path_caption;
  // paper's 10 mm cell lost its 3 error trials: the counts differ, so each cell shows its n.
  EXPECT_NE(path_caption.find("n per cell"), std::string::npos) << path_caption;
  for (const auto& h : heatmaps) EXPECT_TRUE(fs::exists(dir_ / "out" / "plots" / h)) << h;
  // In the report, under their own section, before the tables.
  const auto md = text(dir_ / "out" / "report.md");
  const auto section = md.find("## Outcomes per policy and swept axis");
  ASSERT_NE(section, std::string::npos) << md;
  EXPECT_LT(section, md.find("](plots/heatmap_policy__path_translate_m.png)"));
  EXPECT_LT(md.find("](plots/heatmap_policy__path_translate_m.png)"), md.find("## By policy"));
}

TEST_F(ReportAxes, WithoutErrorOrLengthAxesTheFigureIsSkippedWithTheReason) {
  // The bias has one level only: no axis either.
  const auto db = sweep(
      "  - grid:\n      policy: [open-loop, paper]\n      planner.bias_counts: [0]\n"
      "      object.friction: [0.3, 0.8]\n");
  const auto axes = rates(db);
  EXPECT_TRUE(axes.axes.empty());
  EXPECT_NE(axes.skip_reason.find("no path length is swept"), std::string::npos)
      << axes.skip_reason;
  EXPECT_NE(axes.skip_reason.find("planner.bias_counts"), std::string::npos) << axes.skip_reason;

  fb::ReportOptions options;
  options.figures.enabled = false;
  fb::write_report(db, dir_ / "out", options);
  const auto md = text(dir_ / "out" / "report.md");
  EXPECT_NE(md.find("No figure: " + axes.skip_reason), std::string::npos) << md;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "plots" / "outcome_rates_by_axis.png"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "plots" / "success_vs_friction.png"));  // the others stay
  const auto j = nlohmann::json::parse(text(dir_ / "out" / "outcome_axes.json"));
  EXPECT_EQ(j["skip_reason"], axes.skip_reason);
  EXPECT_TRUE(j["axes"].empty());
}

TEST_F(ReportAxes, OneAxisAloneIsDrawnAndTheOtherNamedAsMissing) {
  const auto axes =
      rates(sweep("  - grid:\n      policy: [paper]\n      planner.bias_counts: [0, -20]\n"));
  ASSERT_EQ(axes.axes.size(), 1u);
  EXPECT_TRUE(axes.skip_reason.empty());
  ASSERT_EQ(axes.notes.size(), 1u);
  EXPECT_NE(axes.notes[0].find("no path length"), std::string::npos);
  EXPECT_TRUE(axes.baseline.empty());  // needs both axes
}

TEST_F(ReportAxes, APathThatIsNoVectorIsLeftOutNamingTrialKeyAndValue) {
  const auto axes =
      rates(sweep("  - grid:\n      policy: [paper]\n      path.translate_m: [short, long]\n"));
  EXPECT_TRUE(axes.axes.empty());
  EXPECT_NE(axes.skip_reason.find("trial 0 has path.translate_m = 'short', not [x, y, z]"),
            std::string::npos)
      << axes.skip_reason;
}
