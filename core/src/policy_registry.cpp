#include "fingerbench/core/policy_registry.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "fingerbench/core/paper_policy.hpp"

namespace fingerbench::core {
namespace {

constexpr std::array kCatalogue{
    PolicyInfo{"open-loop", "executes the waypoints one per frame; never readjusts, never stops"},
    PolicyInfo{"paper", "the finger readjustment algorithm (paper section 4)"},
    PolicyInfo{"paper-no-change", "paper without the pressure-change stop (ablation)"},
    PolicyInfo{"paper-no-safety", "paper without the weak-contact stop (ablation)"},
    PolicyInfo{"paper-no-stops", "paper that never stops (counterfactual continuations)"},
    PolicyInfo{"squeeze", "a high constant torque limit from the start, then open-loop"},
    PolicyInfo{"pi", "PI regulator keeping each finger mid-band between its thresholds"},
    PolicyInfo{"rebaseline",
               "paper, but a centre-of-mass change re-establishes thresholds and continues"},
};

}  // namespace

std::span<const PolicyInfo> policy_catalogue() { return kCatalogue; }

std::unique_ptr<Policy> make_policy(std::string_view name, const Thresholds& thresholds,
                                    const PolicyParams& params) {
  if (name == "open-loop") return std::make_unique<OpenLoopPolicy>();
  if (name == "paper") return std::make_unique<PaperPolicy>(thresholds);
  if (name == "paper-no-change")
    return std::make_unique<PaperPolicy>(thresholds, PaperOptions{.change_stop = false});
  if (name == "paper-no-safety")
    return std::make_unique<PaperPolicy>(thresholds, PaperOptions{.safety_stop = false});
  if (name == "paper-no-stops")
    return std::make_unique<PaperPolicy>(thresholds,
                                         PaperOptions{.change_stop = false, .safety_stop = false});
  if (name == "squeeze") return std::make_unique<SqueezePolicy>(params);
  if (name == "pi") return std::make_unique<PiPolicy>(thresholds, params);
  if (name == "rebaseline") return std::make_unique<RebaselinePolicy>(thresholds, params);
  std::string known;
  for (const PolicyInfo& p : kCatalogue) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw std::invalid_argument("unknown policy '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace fingerbench::core
