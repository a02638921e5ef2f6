#pragma once
// The `--set` keys of a scenario (and of its object), one line each, for `fingerbench list keys`
// and shell completion. scenarios/README.md and objects/README.md give the details.
#include <span>
#include <string_view>

namespace fingerbench::sim {

struct ScenarioKey {
  std::string_view key;      // as given to --set, e.g. "thresholds.F3.safety_kpa"
  std::string_view example;  // a value load_scenario accepts for it, e.g. "8"
  std::string_view meaning;  // one line
};

// Every documented key, in the order of scenarios/README.md's table, then the object's.
std::span<const ScenarioKey> scenario_keys();

}  // namespace fingerbench::sim
