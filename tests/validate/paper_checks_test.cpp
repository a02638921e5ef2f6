// The paper checks (paper-outcomes, paper-magnitudes) can fail: each is fed a deliberately broken
// configuration through CheckContext::extra and must report the failure with its numbers.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <unistd.h>

#include "fingerbench/validate/check.hpp"
#include "run_check.hpp"

namespace fingerbench::validate {
namespace {

using test_support::any_failure_mentions;

CheckResult run_tiny(std::string_view name, Overrides extra, const std::string& scratch) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fb-paper-checks-" + scratch + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  CheckResult r = test_support::run_scoped(name, std::move(extra), Scope::Tiny, dir);
  std::filesystem::remove_all(dir);
  return r;
}

// Open loop never readjusts and never stops on a pressure change: no run of the box is the
// paper's, under either libm variant, and the failures say which experiment.
TEST(PaperChecks, PaperOutcomesFailsOpenLoopAndNamesTheExperiment) {
  const CheckResult r = run_tiny("paper-outcomes", {{"policy", "open-loop"}}, "outcomes");
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.measured, 0.0) << r.measured_text;
  ASSERT_EQ(r.failures.size(), 2u);  // the box, under each libm variant
  EXPECT_TRUE(any_failure_mentions(r, "paper-box, default libm: 0/1")) << r.failures[0];
  EXPECT_TRUE(any_failure_mentions(r, "paper-box, SSE2 libm: 0/1")) << r.failures[1];
  EXPECT_TRUE(any_failure_mentions(r, "early-f1-f2 0/1")) << r.failures[0];
  EXPECT_TRUE(any_failure_mentions(r, "change-stop 0/1")) << r.failures[0];
  // Both variants ran and were judged on every criterion.
  const auto& variants = r.details.at("experiments").at(0).at("variants");
  for (const char* v : {"default", "sse2"}) {
    const auto& run = variants.at(v).at("runs_detail").at(0);
    EXPECT_EQ(run.at("readjustments"), nlohmann::json({0, 0, 0})) << v;
    EXPECT_EQ(run.at("criteria").size(), 4u) << v;
  }
}

// A grasp torque of 0.05 N*m squeezes the tin far less than the paper's closing did.
TEST(PaperChecks, PaperMagnitudesFailsOnAWeakGrasp) {
  const CheckResult r = run_tiny("paper-magnitudes", {{"hand.grasp_torque_nm", "0.05"}}, "mag");
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.passed);
  EXPECT_LT(r.measured, 0.7) << r.measured_text;
  EXPECT_TRUE(any_failure_mentions(r, "F3: ")) << r.measured_text;
  EXPECT_TRUE(any_failure_mentions(r, "x the paper's 39 kPa (allowed 27.3-50.7)"))
      << r.measured_text;
  EXPECT_EQ(r.details.at("fingers").size(), 3u);
}

}  // namespace
}  // namespace fingerbench::validate
