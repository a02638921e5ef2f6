#pragma once
// A sweep expanded into its ordered list of trial requests, each with a stable id, and the
// deterministic 1/N shards a cluster job array runs.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fingerbench/bench/sweep_spec.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fingerbench::bench {

struct PlannedTrial {
  std::size_t index = 0;  // position in the full (unsharded) plan
  std::string id;         // trial_id(request)
  sim::TrialRequest request;
};

struct SweepPlan {
  std::string name;
  std::vector<PlannedTrial> trials;
  std::vector<std::string> swept_keys;  // keys set by an axis, in axis order ("seed" included)
  std::string plan_hash;                // identity of the whole plan (hash of the ordered ids)
};

// Beyond this a sweep file is surely a mistake (and its plan would not fit in memory).
inline constexpr std::size_t kMaxTrials = 10'000'000;

// Refuses a plan of more than kMaxTrials trials from the axes' sizes alone, before anything is
// expanded: std::invalid_argument naming the axis (file:line) that crosses the limit.
void check_plan_size(const SweepSpec& spec);

// 16 hex digits hashing everything that decides a trial's outcome: scenario, the overrides in
// order, the seed. Not record_series: recording does not change the physics.
std::string trial_id(const sim::TrialRequest& request);

// Expands a spec: cartesian product of the axes' points, seeds innermost. In each request the
// base assignments come first and an axis value replaces a base value of the same key; overrides
// are then ordered parents first (`object` before `object.mass`), so selecting an object never
// undoes a setting of it. Throws std::invalid_argument (naming file:line and key) on an empty
// axis, a key swept by two axes, a non-numeric seed, or two identical trials.
SweepPlan expand(const SweepSpec& spec);

// One request: the spec's scenario and base assignments, then the points' assignments (later
// values replacing earlier ones of the same key), overrides ordered parents first. A "seed"
// assignment sets the request's seed, else `seed` is used.
sim::TrialRequest compose_request(const SweepSpec& spec, std::span<const AxisPoint* const> points,
                                  std::uint64_t seed);

// "K/N" with 1 <= K <= N.
struct Shard {
  int index = 1;
  int count = 1;
  bool is_whole() const { return count == 1; }
  std::string str() const;
};
// Throws std::invalid_argument on anything other than "K/N" with 1 <= K <= N.
Shard parse_shard(const std::string& text);
// Trials whose index % N == K - 1: deterministic, balanced, and independent of run order.
bool in_shard(const PlannedTrial& trial, const Shard& shard);

}  // namespace fingerbench::bench
