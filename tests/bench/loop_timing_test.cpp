// End-to-end tests of `fingerbench loop-timing`. They need the fingerbench binary, which
// test_bench does not depend on: when it has not been built, the tests are skipped. No timing
// is asserted (the machine may be loaded), only the structure and consistency of the report.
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

using fingerbench::testing::CliResult;
using fingerbench::testing::slurp;

CliResult run(const std::string& args) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return fingerbench::testing::run_fingerbench(
      args, fingerbench::testing::test_scratch("loop_timing", test));
}

#define REQUIRE_BINARY() \
  if (!fs::exists(kBinary)) GTEST_SKIP() << kBinary << " is not built (target fingerbench)"

TEST(LoopTimingCli, SimJsonReportIsConsistent) {
  REQUIRE_BINARY();
  const CliResult r =
      run("loop-timing --backend sim --scenario paper-cylinder --seconds 1 "
          "--no-rt --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("backend"), "sim");
  EXPECT_EQ(j.at("scenario"), "paper-cylinder");
  EXPECT_DOUBLE_EQ(j.at("rate_hz").get<double>(), 30.0);
  const auto cycles = j.at("cycles").get<std::size_t>();
  // One second at 30 Hz: 30 cycles unless the task ended first or periods were skipped.
  EXPECT_GE(cycles, 1u);
  EXPECT_LE(cycles, 30u);
  // Each cycle steps the physics to its period counted from the trial's first wake-up (more after
  // a miss): a trial of n cycles covers at least n - 1 periods, one fewer when that first
  // wake-up itself came more than half a period late (a loaded machine), which shifts the count.
  const auto trials = j.at("trials").get<std::size_t>();
  EXPECT_GE(trials, 1u);
  EXPECT_GE(j.at("sim_time_s").get<double>(),
            (static_cast<double>(cycles) - 2.0 * static_cast<double>(trials)) / 30.0 - 1e-9);
  for (const char* row : {"period_jitter_us", "wake_latency_us", "physics_us", "read_us",
                          "decide_us", "command_us", "compute_us", "cycle_us", "slack_us"}) {
    SCOPED_TRACE(row);
    const nlohmann::json& p = j.at("timing").at(row);
    EXPECT_LE(p.at("p50").get<double>(), p.at("p99").get<double>());
    EXPECT_LE(p.at("p99").get<double>(), p.at("p99.9").get<double>());
    EXPECT_LE(p.at("p99.9").get<double>(), p.at("max").get<double>());
    const auto n = p.at("n").get<std::size_t>();
    EXPECT_EQ(n, std::string(row) == "period_jitter_us" ? cycles - 1 : cycles);
  }
  // compute = read + decide + command per cycle, so its maximum bounds each phase's maximum.
  const nlohmann::json& t = j.at("timing");
  for (const char* phase : {"read_us", "decide_us", "command_us"})
    EXPECT_LE(t.at(phase).at("max").get<double>(), t.at("compute_us").at("max").get<double>());
  EXPECT_LE(t.at("compute_us").at("max").get<double>(), t.at("cycle_us").at("max").get<double>());
}

TEST(LoopTimingCli, SimTextTableHasEveryRow) {
  REQUIRE_BINARY();
  const CliResult r = run("loop-timing --scenario default --seconds 0.5 --no-rt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* row :
       {"period_jitter", "physics", "read", "decide", "command", "compute", "deadline misses"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << " missing in\n" << r.out;
}

TEST(LoopTimingCli, HwBackendForwardsToHwLoopTiming) {
  REQUIRE_BINARY();
  const CliResult r = run("loop-timing --backend hw --emulate --seconds 0.5 --no-rt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The hardware loop's own table, with its bus-load line.
  EXPECT_NE(r.out.find("period jitter"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cycles 15 at 30.0 Hz"), std::string::npos) << r.out;
}

TEST(LoopTimingCli, BadOptionsAreUsageErrors) {
  REQUIRE_BINARY();
  EXPECT_EQ(run("loop-timing --backend nope").exit_code, 2);
  EXPECT_EQ(run("loop-timing --backend hw --emulate --json").exit_code, 2);
  EXPECT_EQ(run("loop-timing --backend sim --can vcan0").exit_code, 2);
  EXPECT_EQ(run("loop-timing --seconds 0").exit_code, 2);
  const CliResult unknown = run("loop-timing --scenario no-such-scenario --seconds 0.1 --no-rt");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("no-such-scenario"), std::string::npos) << unknown.err;
}

}  // namespace
