// Policies by name: every catalogued name builds a policy of that name; unknown names are refused.
#include "fingerbench/core/policy_registry.hpp"

#include <gtest/gtest.h>

#include <string>

namespace fingerbench::core {
namespace {

Thresholds band() {
  Thresholds t;
  for (FingerThresholds& f : t.finger) f = {20.0, 10.0, 15.0};
  return t;
}

TEST(PolicyRegistry, EveryCataloguedNameBuildsThatPolicy) {
  ASSERT_FALSE(policy_catalogue().empty());
  for (const PolicyInfo& info : policy_catalogue()) {
    const auto policy = make_policy(info.name, band());
    ASSERT_NE(policy, nullptr) << info.name;
    EXPECT_EQ(policy->name(), info.name);
    EXPECT_FALSE(info.summary.empty()) << info.name;
  }
}

TEST(PolicyRegistry, ThePaperAndItsAblationsAreRegistered) {
  for (const char* name : {"paper", "paper-no-change", "paper-no-safety", "open-loop"}) {
    EXPECT_EQ(make_policy(name, band())->name(), name);
  }
}

TEST(PolicyRegistry, UnknownNameListsTheKnownOnes) {
  try {
    make_policy("papr", band());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("papr"), std::string::npos) << what;
    EXPECT_NE(what.find("open-loop"), std::string::npos) << what;
    EXPECT_NE(what.find("paper-no-safety"), std::string::npos) << what;
  }
}

TEST(PolicyRegistry, InvalidThresholdsAreRefusedByThePaperPolicy) {
  Thresholds t = band();
  t.finger[1].safety_kpa = 40.0;
  EXPECT_THROW(make_policy("paper", t), InvalidThresholds);
}

}  // namespace
}  // namespace fingerbench::core
