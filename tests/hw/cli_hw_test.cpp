// `fingerbench hw run --emulate --log` and `fingerbench hw replay` end to end: the replay of the
// run's log ends as the run did; log errors name FILE:LINE:COLUMN; a directory is refused; a
// trajectory too fast for the pucks and an unconfirmed --no-home are refused before anything
// moves.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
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

class CliHw : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fb_hw_replay_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliResult run(const std::string& args) const {
    return fingerbench::testing::run_fingerbench(args, dir_ / "io");
  }
  std::string thresholds() const {
    return " --thresholds '" + (kExamples / "thresholds-cylinder.yaml").string() + "'";
  }
  std::string path(const char* name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(CliHw, TheReplayOfAnEmulatedRunEndsAsTheRun) {
  const std::string log = path("run.log");
  const CliResult live = run("hw run --emulate --no-rt --trajectory '" +
                             (kExamples / "trajectory-cylinder.csv").string() + "'" + thresholds() +
                             " --log '" + log + "'");
  ASSERT_EQ(live.exit_code, 0) << live.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(live.out, m,
                                std::regex("outcome: (\\S+) at ([0-9.]+) s; ticks (\\d+), "
                                           "waypoints (\\d+)")))
      << live.out;

  const CliResult text = run("hw replay '" + log + "'" + thresholds());
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("exact: the host's marks"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("time_s    seq    wp finger action"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("outcome: " + m[1].str() + " at " + m[2].str() + " s"), std::string::npos)
      << text.out;

  const CliResult json = run("hw replay '" + log + "' --json" + thresholds());
  ASSERT_EQ(json.exit_code, 0) << json.err;
  std::istringstream lines(json.out);
  std::string line;
  std::size_t events = 0;
  nlohmann::json outcome, hw;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.contains("event")) ++events;
    if (j.contains("outcome")) outcome = j["outcome"];
    if (j.contains("hw")) hw = j["hw"];
  }
  EXPECT_GT(events, 0u);
  EXPECT_EQ(outcome.at("ticks").get<std::uint64_t>(), std::stoull(m[3].str()));
  EXPECT_EQ(outcome.at("waypoints_done").get<std::size_t>(), std::stoul(m[4].str()));
  EXPECT_EQ(hw.at("incomplete_cycles").get<std::size_t>(), 0u);
  // The emulated static hand holds its targets: the positions decoded are the last waypoint's.
  EXPECT_GT(hw.at("final_positions").at(0).get<int>(), 0);
}

TEST_F(CliHw, ADirectoryAsLogSaysSo) {
  const CliResult r = run("hw replay '" + dir_.string() + "'" + thresholds());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(dir_.string() + ": is a directory"), std::string::npos) << r.err;
}

TEST_F(CliHw, ABadLineIsNamedWithFileLineAndColumn) {
  const std::string log = path("bad.log");
  std::ofstream(log) << "# a comment\n(1.000000) can0 405#30\n(1.000100) can0 405#3G\n";
  const CliResult r = run("hw replay '" + log + "'" + thresholds());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(log + ":3:22: data is not hex"), std::string::npos) << r.err;
}

TEST_F(CliHw, ATrajectoryTooFastForThePucksIsRefusedBeforeAnythingMoves) {
  const std::string trajectory = path("fast.csv"), log = path("fast.log");
  // 30 Hz and MCV 200 counts/ms: at most 6666 counts closer per cycle.
  std::ofstream(trajectory) << "F1,F2,F3,SPREAD\n1000,1000,1000,0\n7666,1000,1000,0\n"
                               "7666,1000,1000,0\n14333,1000,1000,0\n";
  const CliResult r = run("hw run --emulate --no-rt --trajectory '" + trajectory + "'" +
                          thresholds() + " --log '" + log + "'");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find(trajectory + ": waypoint 4 (line 5): F1 steps +6667 counts in one cycle"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(log)) << "the bus was opened";
  EXPECT_FALSE(fs::exists(log + ".tmp")) << "the bus was opened";
}

TEST_F(CliHw, NoHomeOnARealBusNeedsConfirmation) {
  const CliResult r = run("hw run --can fb-no-such-can0 --no-home --trajectory '" +
                          (kExamples / "trajectory-cylinder.csv").string() + "'" + thresholds());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--confirm-homed"), std::string::npos) << r.err;
}

TEST_F(CliHw, MaxMtAboveThePackedRangeIsAUsageError) {
  const CliResult r = run("hw loop-timing --emulate --no-rt --cycles 1 --max-mt 9000");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-mt must be 1..8191"), std::string::npos) << r.err;
  EXPECT_EQ(run("hw loop-timing --emulate --no-rt --cycles 1 --max-mt 1500").exit_code, 0);
}

}  // namespace
