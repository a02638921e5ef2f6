#pragma once
// Small statistics for reports: binomial proportions with Wilson score intervals, medians.
#include <vector>

namespace fingerbench::bench {

// z for a two-sided 95 % interval (the 0.975 quantile of the standard normal).
inline constexpr double kZ95 = 1.959963984540054;

struct Proportion {
  int successes = 0;
  int trials = 0;
  double estimate = 0.0;  // successes / trials (0 when trials == 0)
  double low = 0.0;       // Wilson score interval bounds, clamped to [0, 1]
  double high = 0.0;
};

// Wilson score interval: better than the normal approximation near 0 and 1 and for small n
// (Wilson 1927; Brown, Cai & DasGupta 2001). trials == 0 gives the uninformative [0, 1].
// Throws std::invalid_argument when successes < 0, trials < 0 or successes > trials.
Proportion wilson_interval(int successes, int trials, double z = kZ95);

// Median of the values (mean of the two middle ones for an even count); NaN when empty.
double median(std::vector<double> values);

}  // namespace fingerbench::bench
