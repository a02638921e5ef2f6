// End-to-end tests of `fingerbench replay`. They need the fingerbench binary, which test_io does
// not depend on (tests/CMakeLists.txt links each test folder to its module only): when it has not
// been built, the tests are skipped with the reason.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kBinary = fingerbench::testing::fingerbench_binary();
const fs::path kExamples = fs::path(FINGERBENCH_SOURCE_DIR) / "examples";

using fingerbench::testing::CliResult;
using fingerbench::testing::slurp;

// Runs the binary with `args` (already shell-quoted where needed), capturing stdout and stderr.
CliResult run(const std::string& args) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return fingerbench::testing::run_fingerbench(args,
                                               fingerbench::testing::test_scratch("cli", test));
}

std::string example(const char* name) { return "'" + (kExamples / name).string() + "'"; }

class CliReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kBinary))
      GTEST_SKIP() << kBinary << " is not built (build the `fingerbench` target first)";
  }
};

TEST_F(CliReplay, HelpListsSubcommandsAndOptions) {
  const CliResult top = run("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("replay"), std::string::npos);
  const CliResult sub = run("replay --help");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("usage: fingerbench replay"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("--thresholds FILE"), std::string::npos);
}

TEST_F(CliReplay, UsageErrorsExitTwo) {
  const CliResult unknown = run("replay " + example("cylinder-weak-contact.csv") + " --bogus");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown option '--bogus'"), std::string::npos) << unknown.err;
  const CliResult missing = run("replay " + example("cylinder-weak-contact.csv"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--thresholds"), std::string::npos) << missing.err;
  EXPECT_EQ(run("no-such-subcommand").exit_code, 2);
}

TEST_F(CliReplay, ReplaysTheExampleToAWeakContactStop) {
  const CliResult r = run("replay " + example("cylinder-weak-contact.csv") + " --thresholds " +
                          example("thresholds-cylinder.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("readjust"), std::string::npos);
  EXPECT_NE(r.out.find("outcome: weak_contact_stop (finger F1)"), std::string::npos) << r.out;
}

TEST_F(CliReplay, JsonOutputIsOneObjectPerLine) {
  const CliResult r = run("replay " + example("cylinder-weak-contact.csv") + " --thresholds " +
                          example("thresholds-cylinder.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::size_t events = 0;
  nlohmann::json last;
  while (std::getline(lines, line)) {
    last = nlohmann::json::parse(line);  // throws (fails the test) on a malformed line
    if (last.contains("event")) ++events;
  }
  EXPECT_GT(events, 0u);
  ASSERT_TRUE(last.contains("outcome"));
  EXPECT_EQ(last["outcome"]["end"], "weak_contact_stop");
  EXPECT_EQ(last["outcome"]["finger"], 1);
}

TEST_F(CliReplay, OverridesAndTrajectoryFileChangeTheRun) {
  // Without a safety threshold above the final pressure the task does not stop on F1.
  const CliResult r =
      run("replay " + example("cylinder-weak-contact.csv") + " --thresholds " +
          example("thresholds-cylinder.yaml") + " --policy paper-no-safety --trajectory " +
          example("trajectory-cylinder.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("weak_contact_stop"), std::string::npos) << r.out;
}

TEST_F(CliReplay, FileErrorsAreOneLineAndExitOne) {
  const fs::path bad = fs::temp_directory_path() / "fb_cli_bad_thresholds.yaml";
  std::ofstream(bad) << "fingers:\n  F1: {readjust_kpa: 10, safety_kpa: 50, change_kpa: 15}\n";
  const CliResult r = run("replay " + example("cylinder-weak-contact.csv") + " --thresholds '" +
                          bad.string() + "'");
  fs::remove(bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(bad.string() + ":2:"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // exactly one line
}

}  // namespace
