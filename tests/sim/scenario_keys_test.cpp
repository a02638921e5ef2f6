// `fingerbench list keys` must not advertise a key the scenario loader refuses, and must cover
// every section of the parameters a trial reports.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "fingerbench/sim/scenario.hpp"
#include "fingerbench/sim/scenario_keys.hpp"

namespace fs = fingerbench::sim;

TEST(ScenarioKeys, EveryListedKeyIsAcceptedWithItsExample) {
  std::set<std::string> seen;
  for (const fs::ScenarioKey& k : fs::scenario_keys()) {
    SCOPED_TRACE(std::string(k.key));
    EXPECT_TRUE(seen.insert(std::string(k.key)).second) << "listed twice";
    EXPECT_FALSE(k.meaning.empty());
    const std::vector<std::string> sets{std::string(k.key) + "=" + std::string(k.example)};
    EXPECT_NO_THROW(fs::load_scenario("default", sets));
  }
}

TEST(ScenarioKeys, AMistypedKeyIsRefusedSoTheTestAboveCanFail) {
  const std::vector<std::string> sets{"thresholds.F3.safety_kp=8"};
  EXPECT_THROW(fs::load_scenario("default", sets), std::exception);
}

TEST(ScenarioKeys, EverySectionOfTheReportedParametersHasAListedKey) {
  const nlohmann::json params = fs::scenario_params_json(fs::load_scenario("default"));
  std::set<std::string> sections;
  for (const fs::ScenarioKey& k : fs::scenario_keys())
    sections.insert(std::string(k.key.substr(0, k.key.find('.'))));
  for (const auto& [section, value] : params.items()) {
    if (!value.is_object() && !value.is_string()) continue;
    if (section == "scenario" || section == "scenario_source") continue;  // not --set keys
    EXPECT_TRUE(sections.contains(section)) << "no listed key of '" << section << "'";
  }
}
