#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fingerbench/bench/stats.hpp"

namespace fb = fingerbench::bench;

// Reference values: Newcombe (1998), "Two-sided confidence intervals for the single proportion",
// Statistics in Medicine 17:857-872, Table I, method 3 (Wilson score, no continuity correction).
struct WilsonCase {
  int successes;
  int trials;
  double low;
  double high;
};

class WilsonReference : public ::testing::TestWithParam<WilsonCase> {};

TEST_P(WilsonReference, MatchesPublishedInterval) {
  const auto c = GetParam();
  const auto p = fb::wilson_interval(c.successes, c.trials);
  EXPECT_NEAR(p.low, c.low, 5e-5);
  EXPECT_NEAR(p.high, c.high, 5e-5);
  EXPECT_DOUBLE_EQ(p.estimate, static_cast<double>(c.successes) / c.trials);
}

INSTANTIATE_TEST_SUITE_P(Newcombe1998, WilsonReference,
                         ::testing::Values(WilsonCase{81, 263, 0.2553, 0.3662},
                                           WilsonCase{15, 148, 0.0624, 0.1605},
                                           WilsonCase{0, 20, 0.0, 0.1611},
                                           WilsonCase{1, 29, 0.0061, 0.1718}));

TEST(Wilson, SymmetricUnderComplement) {
  const auto a = fb::wilson_interval(3, 17);
  const auto b = fb::wilson_interval(14, 17);
  EXPECT_NEAR(a.low, 1.0 - b.high, 1e-12);
  EXPECT_NEAR(a.high, 1.0 - b.low, 1e-12);
}

TEST(Wilson, AllSuccessesReachesOneAndNarrowsWithN) {
  const auto small = fb::wilson_interval(10, 10);
  const auto large = fb::wilson_interval(1000, 1000);
  EXPECT_EQ(small.high, 1.0);
  EXPECT_EQ(large.high, 1.0);
  EXPECT_LT(small.low, large.low);
  EXPECT_NEAR(small.low, 0.7225, 5e-5);  // 10/10: the rule-of-three-like lower bound
}

TEST(Wilson, EmptyIsUninformativeAndBadInputThrows) {
  const auto p = fb::wilson_interval(0, 0);
  EXPECT_EQ(p.low, 0.0);
  EXPECT_EQ(p.high, 1.0);
  EXPECT_THROW(fb::wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(fb::wilson_interval(-1, 2), std::invalid_argument);
}

TEST(Median, OddEvenAndEmpty) {
  EXPECT_EQ(fb::median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(fb::median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(fb::median({})));
}
