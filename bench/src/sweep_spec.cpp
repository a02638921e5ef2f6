#include "fingerbench/bench/sweep_spec.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <system_error>

#include "fingerbench/bench/hashing.hpp"

namespace fingerbench::bench {
namespace {

// Random streams of derive_seed: one per axis, and one for the trial seeds.
constexpr std::uint64_t kSeedStream = 0x5eed5eedULL;
constexpr std::uint64_t kAxisStreamBase = 0xa715ULL << 32U;

[[noreturn]] void fail(const SourceLocation& where, const std::string& what) {
  throw std::invalid_argument(where.str() + ": " + what);
}

std::string format_real(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value,
                                       std::chars_format::general, kRandomSignificantDigits);
  if (ec != std::errc{}) throw std::logic_error("format_real: buffer too small");
  return {buffer, end};
}

// A uniform real in [0, 1) from the top 53 bits: exact, and the same on every platform (unlike
// std::uniform_real_distribution, whose algorithm the standard leaves open).
double unit_interval(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11U) * 0x1.0p-53; }

std::uint64_t below(std::mt19937_64& rng, std::uint64_t n) { return rng() % n; }

Assignment draw(const RandomParameter& p, std::mt19937_64& rng) {
  Assignment a{p.key, {}, p.where};
  switch (p.distribution) {
    case Distribution::Uniform:
      a.value = format_real(p.low + unit_interval(rng) * (p.high - p.low));
      break;
    case Distribution::LogUniform: {
      const double lo = std::log(p.low);
      a.value = format_real(std::exp(lo + unit_interval(rng) * (std::log(p.high) - lo)));
      break;
    }
    case Distribution::UniformInt: {
      const auto lo = static_cast<long long>(p.low);
      const auto span = static_cast<std::uint64_t>(static_cast<long long>(p.high) - lo) + 1U;
      a.value = std::to_string(lo + static_cast<long long>(below(rng, span)));
      break;
    }
    case Distribution::Choice: {
      const auto& c = p.choices[below(rng, p.choices.size())];
      a.value = c.value;
      a.where = c.where;
      break;
    }
  }
  return a;
}

void check_random(const RandomAxis& axis) {
  if (axis.samples <= 0) fail(axis.where, "random axis: samples must be >= 1");
  if (axis.parameters.empty()) fail(axis.where, "random axis: no parameters");
  for (const auto& p : axis.parameters) {
    const bool real = p.distribution != Distribution::Choice;
    if (real && !(p.low <= p.high)) fail(p.where, p.key + ": low must be <= high");
    if (p.distribution == Distribution::LogUniform && !(p.low > 0.0)) {
      fail(p.where, p.key + ": log_uniform needs low > 0");
    }
    if (p.distribution == Distribution::Choice && p.choices.empty()) {
      fail(p.where, p.key + ": choice needs at least one value");
    }
  }
}

std::vector<AxisPoint> grid_points(const GridAxis& axis) {
  if (axis.columns.empty()) fail(axis.where, "grid axis: no keys");
  std::vector<AxisPoint> points{AxisPoint{}};
  for (const auto& column : axis.columns) {
    if (column.values.empty()) fail(column.where, column.key + ": empty value list");
    std::vector<AxisPoint> next;
    next.reserve(points.size() * column.values.size());
    for (const auto& prefix : points) {
      for (const auto& value : column.values) {
        next.push_back(prefix);
        next.back().push_back(value);
      }
    }
    points = std::move(next);
  }
  return points;
}

std::vector<AxisPoint> zip_points(const ZipAxis& axis) {
  if (axis.columns.empty()) fail(axis.where, "zip axis: no keys");
  const auto length = axis.columns.front().values.size();
  for (const auto& column : axis.columns) {
    if (column.values.empty()) fail(column.where, column.key + ": empty value list");
    if (column.values.size() != length) {
      fail(column.where, "zip axis: " + column.key + " has " +
                             std::to_string(column.values.size()) + " values but " +
                             axis.columns.front().key + " has " + std::to_string(length));
    }
  }
  std::vector<AxisPoint> points(length);
  for (std::size_t i = 0; i < length; ++i) {
    for (const auto& column : axis.columns) points[i].push_back(column.values[i]);
  }
  return points;
}

std::vector<AxisPoint> random_points(const RandomAxis& axis, std::uint64_t sweep_seed,
                                     std::size_t axis_index) {
  check_random(axis);
  std::mt19937_64 rng(derive_seed(sweep_seed, kAxisStreamBase + axis_index, 0));
  std::vector<AxisPoint> points(static_cast<std::size_t>(axis.samples));
  for (auto& point : points) {
    for (const auto& p : axis.parameters) point.push_back(draw(p, rng));
  }
  return points;
}

}  // namespace

std::vector<AxisPoint> axis_points(const Axis& axis, std::uint64_t sweep_seed,
                                   std::size_t axis_index) {
  if (const auto* g = std::get_if<GridAxis>(&axis)) return grid_points(*g);
  if (const auto* z = std::get_if<ZipAxis>(&axis)) return zip_points(*z);
  return random_points(std::get<RandomAxis>(axis), sweep_seed, axis_index);
}

std::size_t axis_size(const Axis& axis) {
  if (const auto* r = std::get_if<RandomAxis>(&axis)) return static_cast<std::size_t>(r->samples);
  if (const auto* z = std::get_if<ZipAxis>(&axis))
    return z->columns.empty() ? 0 : z->columns.front().values.size();
  std::size_t n = 1;
  for (const auto& column : std::get<GridAxis>(axis).columns) {
    const std::size_t k = column.values.size();
    if (k != 0 && n > std::numeric_limits<std::size_t>::max() / k)
      return std::numeric_limits<std::size_t>::max();
    n *= k;
  }
  return std::get<GridAxis>(axis).columns.empty() ? 0 : n;
}

AxisPointSource::AxisPointSource(const Axis& axis, std::uint64_t sweep_seed, std::size_t axis_index)
    : axis_(&axis) {
  if (const auto* g = std::get_if<GridAxis>(&axis)) {
    if (g->columns.empty()) fail(g->where, "grid axis: no keys");
    for (const auto& column : g->columns) {
      if (column.values.empty()) fail(column.where, column.key + ": empty value list");
    }
    size_ = axis_size(axis);
  } else if (std::holds_alternative<ZipAxis>(axis)) {
    size_ = zip_points(std::get<ZipAxis>(axis)).size();  // a zip is as long as its lists
  } else {
    drawn_ = random_points(std::get<RandomAxis>(axis), sweep_seed, axis_index);
    size_ = drawn_.size();
  }
}

const AxisPoint& AxisPointSource::at(std::size_t i) {
  if (!drawn_.empty()) return drawn_[i];
  current_.clear();
  if (const auto* z = std::get_if<ZipAxis>(axis_)) {
    for (const auto& column : z->columns) current_.push_back(column.values[i]);
    return current_;
  }
  // Mixed radix, the last list fastest (as grid_points orders them).
  const auto& columns = std::get<GridAxis>(*axis_).columns;
  current_.resize(columns.size());
  for (std::size_t c = columns.size(); c-- > 0;) {
    const auto& values = columns[c].values;
    current_[c] = values[i % values.size()];
    i /= values.size();
  }
  return current_;
}

std::vector<std::uint64_t> derived_seeds(std::uint64_t sweep_seed, std::size_t count) {
  std::vector<std::uint64_t> seeds(count);
  // 31 bits: readable, and an integer in every consumer (SQLite, pandas, R's 32-bit integers).
  for (std::size_t i = 0; i < count; ++i) {
    seeds[i] = derive_seed(sweep_seed, kSeedStream, i) & 0x7fffffffULL;
  }
  return seeds;
}

}  // namespace fingerbench::bench
