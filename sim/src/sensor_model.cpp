#include "fingerbench/sim/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace fingerbench::sim {

namespace {

// Stream ids, so that changing e.g. the noise level never changes which tactels are dead.
constexpr std::uint64_t kDeadStream = 1;
constexpr std::uint64_t kNoiseStream = 2;
constexpr std::uint64_t kDriftStream = 3;

void check_config(const SensorModelConfig& c) {
  const auto fail = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument("sensor model: " + field + " " + why);
  };
  if (!(c.noise_std_kpa >= 0.0) || !std::isfinite(c.noise_std_kpa))
    fail("noise_std_kpa", "must be finite and >= 0");
  if (!(c.drift_kpa_per_sqrt_s >= 0.0) || !std::isfinite(c.drift_kpa_per_sqrt_s))
    fail("drift_kpa_per_sqrt_s", "must be finite and >= 0");
  if (!(c.dead_fraction >= 0.0 && c.dead_fraction <= 1.0))
    fail("dead_fraction", "must be in [0, 1]");
  if (!(c.range.max_kpa > c.range.min_kpa)) fail("range", "max_kpa must exceed min_kpa");
  if (!(c.range.step_kpa >= 0.0)) fail("range.step_kpa", "must be >= 0");
}

}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double GaussianSource::uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

std::uint64_t GaussianSource::below(std::uint64_t bound) {
  if (bound == 0) throw std::invalid_argument("GaussianSource::below: bound must be > 0");
  // Reject the top partial block so every residue is equally likely.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return x % bound;
}

double GaussianSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(angle);
  has_spare_ = true;
  return r * std::cos(angle);
}

SensorModel::SensorModel(std::size_t tactels, const SensorModelConfig& config)
    : config_(config),
      dead_(tactels, 0),
      offsets_kpa_(tactels, 0.0),
      noise_(derive_seed(config.seed, kNoiseStream)),
      drift_(derive_seed(config.seed, kDriftStream)) {
  check_config(config_);
  // Exactly round(fraction * n) dead tactels, chosen by a seeded partial Fisher-Yates shuffle.
  const auto dead_count =
      static_cast<std::size_t>(std::llround(config_.dead_fraction * static_cast<double>(tactels)));
  std::vector<std::size_t> order(tactels);
  for (std::size_t i = 0; i < tactels; ++i) order[i] = i;
  GaussianSource pick(derive_seed(config_.seed, kDeadStream));
  for (std::size_t i = 0; i < dead_count; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(pick.below(tactels - i));
    std::swap(order[i], order[j]);
    dead_[order[i]] = 1;
  }
}

void SensorModel::apply(std::span<const double> ideal_kpa, double time_s,
                        std::span<double> out_kpa) {
  const std::size_t n = tactel_count();
  if (ideal_kpa.size() != n || out_kpa.size() != n)
    throw std::invalid_argument("sensor model: frame has " + std::to_string(ideal_kpa.size()) +
                                " ideal and " + std::to_string(out_kpa.size()) +
                                " output tactels, expected " + std::to_string(n));
  const double dt = started_ ? std::max(0.0, time_s - last_time_s_) : 0.0;
  started_ = true;
  last_time_s_ = time_s;
  const double drift_step = config_.drift_kpa_per_sqrt_s * std::sqrt(dt);
  const bool drifting = drift_step > 0.0;
  const bool noisy = config_.noise_std_kpa > 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    // Every tactel draws its deviates whether dead or not, so the streams do not depend on
    // which tactels are dead.
    if (drifting) offsets_kpa_[i] += drift_step * drift_.next();
    const double noise = noisy ? config_.noise_std_kpa * noise_.next() : 0.0;
    const double raw = ideal_kpa[i] + offsets_kpa_[i] + noise;
    out_kpa[i] = dead_[i] != 0 ? 0.0 : core::quantise_pressure(raw, config_.range);
  }
}

}  // namespace fingerbench::sim
