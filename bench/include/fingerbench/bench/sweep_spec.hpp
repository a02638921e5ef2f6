#pragma once
// A sweep as data: a base scenario with overrides, and axes whose values are `--set` assignments.
// Axes combine as a cartesian product (first axis slowest); within an axis:
//   grid   - the cartesian product of its keys' value lists (last key fastest),
//   zip    - the value lists taken in parallel (all of the same length),
//   random - `samples` points, each drawing every parameter from its distribution with a
//            generator seeded from the sweep seed and the axis index (so adding an axis never
//            changes the samples of another).
// Trial seeds vary fastest, innermost: every parameter combination runs on the same seeds, so
// policies are compared on identical noise (common random numbers).
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "fingerbench/sim/stop_quality.hpp"

namespace fingerbench::bench {

// Where a value came from, for error messages: "sweeps/x.yaml:12:7" or "--set a.b=v".
struct SourceLocation {
  std::string text;
  std::string str() const { return text.empty() ? std::string("<input>") : text; }
};

// One `--set KEY=VALUE` assignment. The key "seed" sets the trial seed instead of an override.
struct Assignment {
  std::string key;
  std::string value;
  SourceLocation where;
};

// A point of an axis: the assignments it makes together.
using AxisPoint = std::vector<Assignment>;

// One key with its list of values (grid and zip columns).
struct AxisColumn {
  std::string key;
  std::vector<Assignment> values;
  SourceLocation where;
};

struct GridAxis {
  std::vector<AxisColumn> columns;
  SourceLocation where;
};

struct ZipAxis {
  std::vector<AxisColumn> columns;
  SourceLocation where;
};

enum class Distribution {
  Uniform,     // real in [low, high)
  LogUniform,  // exp of a uniform in [ln low, ln high); low > 0
  UniformInt,  // integer in [low, high], both ends included
  Choice,      // one of `choices`, equally likely
};

struct RandomParameter {
  std::string key;
  Distribution distribution = Distribution::Uniform;
  double low = 0.0;
  double high = 0.0;
  std::vector<Assignment> choices;  // Choice only
  SourceLocation where;
};

struct RandomAxis {
  int samples = 0;
  std::vector<RandomParameter> parameters;
  SourceLocation where;
};

using Axis = std::variant<GridAxis, ZipAxis, RandomAxis>;

// Significant digits kept for randomly drawn reals: readable, and robust to last-ulp differences
// of libm's exp/log between platforms.
inline constexpr int kRandomSignificantDigits = 6;

struct SweepSpec {
  std::string name;
  std::string scenario;  // scenario name (scenarios/NAME.yaml) or path
  SourceLocation scenario_where;
  std::uint64_t seed = 0;  // the sweep seed: random axes and derived trial seeds
  std::vector<Assignment> base;
  std::vector<Axis> axes;
  std::vector<std::uint64_t> seeds;  // trial seeds (< 2^63); empty = one derived from `seed`
  SourceLocation seeds_where;        // of the `seeds` key, when given
  bool record_series = false;
  // Evaluate every stop by its counterfactual continuation (sim::evaluate_stop): one more trial
  // per stop. Does not change the plan (the trials and their ids), only what is stored.
  bool stop_quality = true;
  sim::StopQualityOptions stop_quality_options;
};

// The points of one axis, in order. `axis_index` seeds a random axis. Throws on an empty axis or
// unequal zip columns.
std::vector<AxisPoint> axis_points(const Axis& axis, std::uint64_t sweep_seed,
                                   std::size_t axis_index);

// How many points an axis has, computed without making them (a grid's is the product of its
// lists' lengths); SIZE_MAX when that overflows.
std::size_t axis_size(const Axis& axis);

// An axis's points one at a time, without materialising a grid's cartesian product (a random
// axis draws its samples once, at construction: they come from one generator in order).
class AxisPointSource {
 public:
  AxisPointSource(const Axis& axis, std::uint64_t sweep_seed, std::size_t axis_index);
  std::size_t size() const { return size_; }
  // Point `i` (< size()), as axis_points(...)[i].
  const AxisPoint& at(std::size_t i);

 private:
  const Axis* axis_;
  std::size_t size_ = 0;
  std::vector<AxisPoint> drawn_;  // random axes only
  AxisPoint current_;
};

// `count` trial seeds derived from a sweep seed, each below 2^31.
std::vector<std::uint64_t> derived_seeds(std::uint64_t sweep_seed, std::size_t count);

}  // namespace fingerbench::bench
