// `fingerbench validate` end to end: usage errors exit 2, a run exits 0 and writes its report
// whatever the verdicts, --require-pass exits 1 when a check fails (here on a deliberately
// broken setting given with --set).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const fs::path kBinary = fs::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";

class CliValidate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fb-cli-validate-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Exit code of `fingerbench validate ARGS`, its output kept in dir_/stdout and dir_/stderr.
  int validate(const std::string& args) const {
    const std::string cmd = "'" + kBinary.string() + "' validate " + args + " >'" +
                            (dir_ / "stdout").string() + "' 2>'" + (dir_ / "stderr").string() + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out_arg() const { return "--out '" + (dir_ / "report").string() + "'"; }

  fs::path dir_;
};

TEST_F(CliValidate, UnknownCheckAndMissingOutAreUsageErrors) {
  EXPECT_EQ(validate("--only no-such-check " + out_arg()), 2);
  EXPECT_EQ(validate("--only paper-magnitudes"), 2);
  EXPECT_EQ(validate("--jobs 0 " + out_arg()), 2);
  EXPECT_FALSE(fs::exists(dir_ / "report" / "validation.json"));
}

TEST_F(CliValidate, RunsWritesTheReportAndRequirePassFailsOnAFailingCheck) {
  // A grasp far too weak for the paper's pressures: paper-magnitudes must fail.
  const std::string broken = "--only paper-magnitudes --set hand.grasp_torque_nm=0.05 " + out_arg();
  EXPECT_EQ(validate(broken), 0);
  for (const char* f : {"validation.json", "validation.md", "validation.html"})
    EXPECT_TRUE(fs::is_regular_file(dir_ / "report" / f)) << f;
  std::ifstream in(dir_ / "report" / "validation.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["checks"].size(), 1u);
  EXPECT_EQ(j["checks"][0]["name"], "paper-magnitudes");
  EXPECT_FALSE(j["checks"][0]["passed"].get<bool>());
  EXPECT_NE(j["command"].get<std::string>().find("--set hand.grasp_torque_nm=0.05"),
            std::string::npos);
  EXPECT_EQ(validate("--require-pass " + broken), 1);
}

}  // namespace
