#include "fingerbench/bench/sweep_plan.hpp"

#include <algorithm>
#include <charconv>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "fingerbench/bench/hashing.hpp"

namespace fingerbench::bench {
namespace {

constexpr const char* kSeedKey = "seed";

[[noreturn]] void fail(const SourceLocation& where, const std::string& what) {
  throw std::invalid_argument(where.str() + ": " + what);
}

std::uint64_t parse_seed(const Assignment& a) {
  std::uint64_t seed = 0;
  const auto* first = a.value.data();
  const auto* last = first + a.value.size();
  const auto [end, ec] = std::from_chars(first, last, seed);
  if (ec != std::errc{} || end != last || seed > 0x7fffffffffffffffULL) {
    fail(a.where, "seed: '" + a.value + "' is not an integer in [0, 2^63)");
  }
  return seed;
}

const SourceLocation& axis_where(const Axis& axis) {
  return std::visit([](const auto& a) -> const SourceLocation& { return a.where; }, axis);
}

// Every key an axis sets, in order, with the location of its declaration.
std::vector<std::pair<std::string, SourceLocation>> axis_keys(const Axis& axis) {
  std::vector<std::pair<std::string, SourceLocation>> keys;
  if (const auto* r = std::get_if<RandomAxis>(&axis)) {
    for (const auto& p : r->parameters) keys.emplace_back(p.key, p.where);
  } else {
    const auto& columns = std::holds_alternative<GridAxis>(axis) ? std::get<GridAxis>(axis).columns
                                                                 : std::get<ZipAxis>(axis).columns;
    for (const auto& c : columns) keys.emplace_back(c.key, c.where);
  }
  return keys;
}

std::vector<std::string> check_swept_keys(const SweepSpec& spec) {
  std::map<std::string, SourceLocation> first_seen;
  std::vector<std::string> swept;
  for (const auto& axis : spec.axes) {
    for (const auto& [key, where] : axis_keys(axis)) {
      const auto [it, inserted] = first_seen.emplace(key, where);
      if (!inserted) fail(where, key + ": already swept at " + it->second.str());
      swept.push_back(key);
    }
  }
  const bool seed_swept = first_seen.count(kSeedKey) > 0;
  const auto base_seed = std::find_if(spec.base.begin(), spec.base.end(),
                                      [](const Assignment& a) { return a.key == kSeedKey; });
  if (!spec.seeds.empty() && seed_swept) {
    fail(first_seen.at(kSeedKey), "seed: swept by an axis and also given as seeds");
  }
  if (!spec.seeds.empty() && base_seed != spec.base.end()) {
    fail(base_seed->where, "seed: set in the base and also given as seeds");
  }
  return swept;
}

}  // namespace

void check_plan_size(const SweepSpec& spec) {
  std::size_t combinations = 1;
  for (const auto& axis : spec.axes) {
    const std::size_t n = axis_size(axis);
    if (n != 0 && combinations > kMaxTrials / n) {
      fail(axis_where(axis),
           "sweep has too many trials: this axis's " +
               (n == std::numeric_limits<std::size_t>::max() ? std::string("2^64 or more")
                                                             : std::to_string(n)) +
               " points make more than " + std::to_string(kMaxTrials) +
               " combinations with the axes before it");
    }
    combinations *= n;
  }
  const std::size_t seeds = std::max<std::size_t>(spec.seeds.size(), 1);
  if (combinations > kMaxTrials / seeds) {
    fail(spec.seeds.empty() ? spec.scenario_where : spec.seeds_where,
         "sweep has too many trials: " + std::to_string(combinations) + " combinations x " +
             std::to_string(seeds) + " seeds is more than " + std::to_string(kMaxTrials));
  }
}

namespace {

std::size_t depth(const std::string& key) {
  return static_cast<std::size_t>(std::count(key.begin(), key.end(), '.'));
}

}  // namespace

sim::TrialRequest compose_request(const SweepSpec& spec, std::span<const AxisPoint* const> points,
                                  std::uint64_t default_seed) {
  sim::TrialRequest request;
  request.scenario = spec.scenario;
  request.seed = default_seed;
  request.record_series = spec.record_series;
  auto assign = [&request](const Assignment& a) {
    if (a.key == kSeedKey) {
      request.seed = parse_seed(a);
      return;
    }
    auto& overrides = request.overrides;
    const auto it = std::find_if(overrides.begin(), overrides.end(),
                                 [&a](const auto& kv) { return kv.first == a.key; });
    if (it != overrides.end()) {
      it->second = a.value;
    } else {
      overrides.emplace_back(a.key, a.value);
    }
  };
  for (const auto& a : spec.base) assign(a);
  for (const auto* axis_point : points) {
    for (const auto& a : *axis_point) assign(a);
  }
  std::stable_sort(request.overrides.begin(), request.overrides.end(),
                   [](const auto& x, const auto& y) { return depth(x.first) < depth(y.first); });
  return request;
}

namespace {

std::string describe(const sim::TrialRequest& r) {
  std::string s = "seed=" + std::to_string(r.seed);
  for (const auto& [key, value] : r.overrides) s += " " + key + "=" + value;
  return s;
}

}  // namespace

std::string trial_id(const sim::TrialRequest& request) {
  // Length-prefixed fields, so that no two different requests serialise alike.
  auto field = [](std::uint64_t h, const std::string& text) {
    return fnv1a64(text, fnv1a64(std::to_string(text.size()) + ":", h));
  };
  std::uint64_t h = field(kFnvOffsetBasis, "fingerbench-trial-v1");
  h = field(h, request.scenario);
  for (const auto& [key, value] : request.overrides) h = field(field(h, key), value);
  h = field(h, std::to_string(request.seed));
  return to_hex(h);
}

SweepPlan expand(const SweepSpec& spec) {
  SweepPlan plan;
  plan.name = spec.name;
  plan.swept_keys = check_swept_keys(spec);

  check_plan_size(spec);
  std::vector<std::vector<AxisPoint>> points;
  std::size_t combinations = 1;
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    points.push_back(axis_points(spec.axes[i], spec.seed, i));
    combinations *= points.back().size();
  }
  const auto seeds = spec.seeds.empty() ? derived_seeds(spec.seed, 1) : spec.seeds;

  std::unordered_map<std::string, std::size_t> index_of_id;
  std::vector<std::size_t> odometer(points.size(), 0);
  std::vector<const AxisPoint*> point(points.size());
  for (std::size_t c = 0; c < combinations; ++c) {
    for (std::size_t a = 0; a < points.size(); ++a) point[a] = &points[a][odometer[a]];
    for (const auto seed : seeds) {
      PlannedTrial trial;
      trial.index = plan.trials.size();
      trial.request = compose_request(spec, point, seed);
      trial.id = trial_id(trial.request);
      const auto [it, inserted] = index_of_id.emplace(trial.id, trial.index);
      if (!inserted) {
        fail(spec.scenario_where, "trials " + std::to_string(it->second) + " and " +
                                      std::to_string(trial.index) + " are identical (" +
                                      describe(trial.request) + "): a repeated axis value?");
      }
      plan.trials.push_back(std::move(trial));
    }
    // Advance the odometer: the last axis varies fastest.
    for (std::size_t a = points.size(); a-- > 0;) {
      if (++odometer[a] < points[a].size()) break;
      odometer[a] = 0;
    }
  }

  std::uint64_t h = fnv1a64("fingerbench-plan-v1");
  for (const auto& t : plan.trials) h = fnv1a64(t.id, h);
  plan.plan_hash = to_hex(h);
  return plan;
}

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard parse_shard(const std::string& text) {
  Shard shard;
  const auto slash = text.find('/');
  auto parse = [&text](std::string_view part, int& out) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc{} && end == part.data() + part.size();
  };
  const std::string_view view(text);
  if (slash == std::string::npos || !parse(view.substr(0, slash), shard.index) ||
      !parse(view.substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 1 ||
      shard.index > shard.count) {
    throw std::invalid_argument("--shard: expected K/N with 1 <= K <= N, got '" + text + "'");
  }
  return shard;
}

bool in_shard(const PlannedTrial& trial, const Shard& shard) {
  return trial.index % static_cast<std::size_t>(shard.count) ==
         static_cast<std::size_t>(shard.index - 1);
}

}  // namespace fingerbench::bench
