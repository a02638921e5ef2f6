// The sensor model: clamp, quantisation, noise statistics, drift, dead tactels, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "fingerbench/sim/sensor_model.hpp"

namespace fb = fingerbench;
using fb::sim::SensorModel;
using fb::sim::SensorModelConfig;

namespace {

struct Moments {
  double mean = 0.0;
  double std = 0.0;
};

Moments moments(const std::vector<double>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

}  // namespace

TEST(TactileSensor, ZeroPressureAndNoNoiseReadsZero) {
  SensorModel sensor(162, SensorModelConfig{});
  const std::vector<double> ideal(162, 0.0);
  std::vector<double> out(162, -1.0);
  sensor.apply(ideal, 0.0, out);
  for (double p : out) EXPECT_EQ(p, 0.0);
}

TEST(TactileSensor, QuantisesToStepsAndClampsToRange) {
  SensorModel sensor(301, SensorModelConfig{});
  std::vector<double> ideal(301);
  for (std::size_t i = 0; i < ideal.size(); ++i) ideal[i] = -5.0 + 0.5113 * static_cast<double>(i);
  std::vector<double> out(ideal.size());
  sensor.apply(ideal, 0.0, out);
  for (std::size_t i = 0; i < ideal.size(); ++i) {
    const double steps = out[i] / 0.7;
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << "tactel " << i << " reads " << out[i];
    EXPECT_GE(out[i], 0.0);
    EXPECT_LE(out[i], 140.0);
    if (ideal[i] >= 140.0) {
      EXPECT_DOUBLE_EQ(out[i], 140.0);
    } else if (ideal[i] <= 0.0) {
      EXPECT_EQ(out[i], 0.0);
    } else {
      EXPECT_LE(std::abs(out[i] - ideal[i]), 0.35 + 1e-9);
    }
  }
}

TEST(TactileSensor, NoiseHasTheConfiguredStd) {
  SensorModelConfig config;
  config.noise_std_kpa = 2.0;
  config.range.step_kpa = 0.0;  // no quantisation: measure the noise alone
  config.seed = 7;
  constexpr std::size_t kTactels = 1000;
  SensorModel sensor(kTactels, config);
  const std::vector<double> ideal(kTactels, 70.0);
  std::vector<double> out(kTactels);
  std::vector<double> errors;
  for (int frame = 0; frame < 40; ++frame) {
    sensor.apply(ideal, frame / 30.0, out);
    for (double p : out) errors.push_back(p - 70.0);
  }
  const Moments m = moments(errors);
  // 40 000 samples: the std of the sample std is ~0.35 %, of the mean ~0.01 kPa.
  EXPECT_NEAR(m.std, 2.0, 0.04);
  EXPECT_NEAR(m.mean, 0.0, 0.05);
  // Gaussian tails: about 4.55 % beyond 2 sigma.
  const auto beyond =
      std::count_if(errors.begin(), errors.end(), [](double e) { return std::abs(e) > 4.0; });
  EXPECT_NEAR(static_cast<double>(beyond) / static_cast<double>(errors.size()), 0.0455, 0.005);
}

TEST(TactileSensor, NoiseSurvivesQuantisation) {
  SensorModelConfig config;
  config.noise_std_kpa = 3.0;
  config.seed = 11;
  SensorModel sensor(2000, config);
  const std::vector<double> ideal(2000, 50.0);
  std::vector<double> out(2000);
  std::vector<double> errors;
  for (int frame = 0; frame < 10; ++frame) {
    sensor.apply(ideal, frame / 30.0, out);
    for (double p : out) errors.push_back(p - 50.0);
  }
  // Quantisation adds 0.7^2/12 of variance: sqrt(9 + 0.041) = 3.007.
  EXPECT_NEAR(moments(errors).std, 3.0, 0.1);
}

TEST(TactileSensor, DriftIsARandomWalk) {
  SensorModelConfig config;
  config.drift_kpa_per_sqrt_s = 1.5;
  config.range.step_kpa = 0.0;
  config.seed = 3;
  constexpr std::size_t kTactels = 4000;
  SensorModel sensor(kTactels, config);
  const std::vector<double> ideal(kTactels, 70.0);
  std::vector<double> out(kTactels);
  sensor.apply(ideal, 0.0, out);
  for (double p : out) EXPECT_EQ(p, 70.0);  // no drift before time passes
  const auto offset_std = [&] {
    return moments({sensor.offsets_kpa().begin(), sensor.offsets_kpa().end()}).std;
  };
  for (int frame = 1; frame <= 30; ++frame) sensor.apply(ideal, frame / 30.0, out);
  const double std_1s = offset_std();
  EXPECT_NEAR(std_1s, 1.5, 0.06);
  for (int frame = 31; frame <= 120; ++frame) sensor.apply(ideal, frame / 30.0, out);
  EXPECT_NEAR(offset_std(), 1.5 * 2.0, 0.12);  // 4 s: std grows as sqrt(t)
  // Without noise, the reading is the ideal plus the offset.
  for (std::size_t i = 0; i < kTactels; ++i)
    EXPECT_DOUBLE_EQ(out[i], std::clamp(70.0 + sensor.offsets_kpa()[i], 0.0, 140.0));
}

TEST(TactileSensor, DeadTactelsReadZeroAndAreFixedPerSeed) {
  SensorModelConfig config;
  config.dead_fraction = 0.1;
  config.noise_std_kpa = 1.0;
  config.seed = 42;
  SensorModel a(162, config);
  SensorModel b(162, config);
  config.seed = 43;
  SensorModel c(162, config);
  const std::vector<double> ideal(162, 50.0);
  std::vector<double> out(162);
  a.apply(ideal, 0.0, out);
  int dead = 0;
  bool same_as_b = true;
  bool same_as_c = true;
  for (std::size_t i = 0; i < 162; ++i) {
    if (a.dead(i)) {
      ++dead;
      EXPECT_EQ(out[i], 0.0);
    } else {
      EXPECT_GT(out[i], 40.0);
    }
    same_as_b = same_as_b && a.dead(i) == b.dead(i);
    same_as_c = same_as_c && a.dead(i) == c.dead(i);
  }
  EXPECT_EQ(dead, 16);  // round(0.1 * 162)
  EXPECT_TRUE(same_as_b);
  EXPECT_FALSE(same_as_c);
}

TEST(TactileSensor, SameSeedSameFramesDifferentSeedDifferent) {
  SensorModelConfig config;
  config.noise_std_kpa = 1.5;
  config.drift_kpa_per_sqrt_s = 0.5;
  config.dead_fraction = 0.05;
  config.seed = 2024;
  auto run = [&](std::uint64_t seed) {
    SensorModelConfig c = config;
    c.seed = seed;
    SensorModel sensor(162, c);
    std::vector<double> ideal(162);
    for (std::size_t i = 0; i < ideal.size(); ++i) ideal[i] = static_cast<double>(i % 40);
    std::vector<double> frames;
    std::vector<double> out(162);
    for (int f = 0; f < 5; ++f) {
      sensor.apply(ideal, f / 30.0, out);
      frames.insert(frames.end(), out.begin(), out.end());
    }
    return frames;
  };
  EXPECT_EQ(run(2024), run(2024));
  EXPECT_NE(run(2024), run(2025));
}

TEST(TactileSensor, RejectsInvalidConfigAndFrameSize) {
  SensorModelConfig bad;
  bad.noise_std_kpa = -1.0;
  EXPECT_THROW(SensorModel(10, bad), std::invalid_argument);
  bad = {};
  bad.dead_fraction = 1.5;
  EXPECT_THROW(SensorModel(10, bad), std::invalid_argument);
  SensorModel sensor(10, {});
  std::vector<double> ideal(9, 0.0);
  std::vector<double> out(10);
  EXPECT_THROW(sensor.apply(ideal, 0.0, out), std::invalid_argument);
}

TEST(TactileSensor, GaussianSourceIsStandardNormal) {
  fb::sim::GaussianSource g(99);
  std::vector<double> x(100000);
  for (double& v : x) v = g.next();
  const Moments m = moments(x);
  EXPECT_NEAR(m.mean, 0.0, 0.015);
  EXPECT_NEAR(m.std, 1.0, 0.01);
  fb::sim::GaussianSource u(5);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[static_cast<std::size_t>(u.below(7))];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}
