#pragma once
// The tactile sensor itself, applied to an ideal (noiseless, continuous) pressure map: seeded white
// noise, a per-tactel offset drift (random walk), dead tactels, then the sensor's clamp (0-140 kPa)
// and quantisation (0.7 kPa). Sampling at 30 Hz is the caller's job; each call is one frame.
// Deterministic: the same seed and the same sequence of calls give bit-identical frames (our own
// Box-Muller on std::mt19937_64, no std:: distributions whose output varies across libstdc++).
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "fingerbench/core/tactile.hpp"

namespace fingerbench::sim {

struct SensorModelConfig {
  core::SensorRange range{};          // clamp and quantisation
  double noise_std_kpa = 0.0;         // white Gaussian noise per tactel per frame
  double drift_kpa_per_sqrt_s = 0.0;  // random-walk offset: std grows as this * sqrt(t)
  double dead_fraction = 0.0;         // fraction of tactels that always read 0 (fixed per seed)
  std::uint64_t seed = 0;
};

// Standard normal deviates from a seeded mt19937_64 through the (trigonometric) Box-Muller
// transform; both deviates of each pair are used.
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}
  double next();
  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  // Uniform integer in [0, bound), unbiased (rejection), bound > 0.
  std::uint64_t below(std::uint64_t bound);

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Derives independent stream seeds from one user seed (splitmix64 finaliser).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

class SensorModel {
 public:
  SensorModel(std::size_t tactels, const SensorModelConfig& config);

  // One frame: reads = quantise(clamp(ideal + offset + noise)), dead tactels 0. The drift offsets
  // advance by the time since the previous frame (none before the first frame). ideal and out
  // must both have tactel_count() entries (checked); they may alias.
  void apply(std::span<const double> ideal_kpa, double time_s, std::span<double> out_kpa);

  std::size_t tactel_count() const { return dead_.size(); }
  bool dead(std::size_t tactel) const { return dead_[tactel] != 0; }
  std::span<const double> offsets_kpa() const { return offsets_kpa_; }
  const SensorModelConfig& config() const { return config_; }

 private:
  SensorModelConfig config_;
  std::vector<unsigned char> dead_;  // not vector<bool>: plain bytes, cheap to index
  std::vector<double> offsets_kpa_;
  GaussianSource noise_;
  GaussianSource drift_;
  double last_time_s_ = 0.0;
  bool started_ = false;
};

}  // namespace fingerbench::sim
