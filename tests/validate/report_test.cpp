// The validation report: the JSON carries every check's verdict and numbers, the table and the
// Markdown show failures with their numbers, and the files are written whole.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "fingerbench/validate/report.hpp"

namespace fingerbench::validate {
namespace {

ValidationRun sample_run() {
  ValidationRun run;
  run.quick = true;
  run.jobs = 2;
  run.command = "fingerbench validate --quick --out X";
  run.provenance.git_revision = "abc123";
  CheckResult pass;
  pass.name = "determinism";
  pass.passed = true;
  pass.measured = 0;
  pass.goal = 0;
  pass.tolerance = 0;
  pass.measured_text = "0 of 5 differ";
  pass.goal_text = "0";
  CheckResult fail;
  fail.name = "coulomb";
  fail.passed = false;
  fail.measured = 1.83;
  fail.goal = 1.0;
  fail.tolerance = 0.1;
  fail.measured_text = "worst 1.83 x (soda-can mu 0.3)";
  fail.goal_text = "1.00 +- 0.10 x";
  fail.failures = {"soda-can mu 0.30: 1.83 x Coulomb"};
  fail.figure.kind = "points";
  fail.figure.categories = {"soda-can"};
  fail.figure.series.push_back({"mu 0.3", {0.0}, {1.83}, {}, {}});
  fail.figure.goal_band = {{0.9, 1.1}};
  run.checks = {pass, fail};
  return run;
}

TEST(ValidationReport, JsonHasEveryFieldOfEveryCheck) {
  const nlohmann::json j = validation_json(sample_run());
  EXPECT_EQ(j["revision"], "abc123");
  EXPECT_FALSE(j["all_passed"].get<bool>());
  ASSERT_EQ(j["checks"].size(), 2u);
  for (const char* key : {"name", "passed", "measured", "goal", "tolerance", "details"})
    EXPECT_TRUE(j["checks"][1].contains(key)) << key;
  EXPECT_EQ(j["checks"][1]["measured"].get<double>(), 1.83);
  EXPECT_EQ(j["checks"][1]["figure"]["series"][0]["y"][0].get<double>(), 1.83);
}

TEST(ValidationReport, TableAndMarkdownShowTheFailureWithItsNumber) {
  const ValidationRun run = sample_run();
  EXPECT_FALSE(run.all_passed());
  const std::string table = validation_table(run);
  EXPECT_NE(table.find("coulomb"), std::string::npos);
  EXPECT_NE(table.find("FAIL"), std::string::npos);
  EXPECT_NE(table.find("1 of 2 checks pass"), std::string::npos);
  const std::string md = validation_markdown(run, {"", "figures/coulomb.png"});
  EXPECT_NE(md.find("soda-can mu 0.30: 1.83 x Coulomb"), std::string::npos);
  EXPECT_NE(md.find("![coulomb](figures/coulomb.png)"), std::string::npos);
  const std::string html = validation_html(run, {"", ""});
  EXPECT_NE(html.find("<span class=\"FAIL\">FAIL</span>"), std::string::npos);
}

TEST(ValidationReport, WritesTheFilesAndAFigurePerCheck) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fb-validation-report-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const ReportFiles files = write_validation_report(dir, sample_run());
  for (const char* f : {"validation.json", "validation.md", "validation.html"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / f)) << f;
  std::ifstream in(dir / "validation.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["checks"].size(), 2u);
  // Debian's python3-matplotlib is a dependency (scripts/install-deps.sh): both figures exist.
  EXPECT_TRUE(files.warning.empty()) << files.warning;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "figures/coulomb.png"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "figures/determinism.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fingerbench::validate
