#pragma once
// Policies by name, so that the CLI, sweeps and the hardware runner build them the same way.
#include <memory>
#include <span>
#include <string_view>

#include "fingerbench/core/baseline_policies.hpp"
#include "fingerbench/core/policy.hpp"
#include "fingerbench/core/thresholds.hpp"

namespace fingerbench::core {

struct PolicyInfo {
  std::string_view name;
  std::string_view summary;
};

// Every registered policy with a one-line description.
std::span<const PolicyInfo> policy_catalogue();
// Throws std::invalid_argument naming the unknown policy and listing the known ones.
std::unique_ptr<Policy> make_policy(std::string_view name, const Thresholds& thresholds,
                                    const PolicyParams& params = {});

}  // namespace fingerbench::core
