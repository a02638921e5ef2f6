#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "fingerbench/bench/sweep_file.hpp"
#include "fingerbench/core/policy_registry.hpp"
#include "fingerbench/io/config.hpp"

namespace fb = fingerbench::bench;

namespace {

// Stands in for the scenario loader: knows a few keys, checks numbers and policy names.
void fake_validate(const fingerbench::sim::TrialRequest& r) {
  static const std::set<std::string> kKeys = {
      "object", "object.friction",      "object.mass",
      "policy", "sensor.noise_std_kpa", "planner.bias_counts"};
  if (r.scenario != "paper-cylinder") throw std::invalid_argument("unknown scenario " + r.scenario);
  for (const auto& [key, value] : r.overrides) {
    if (kKeys.count(key) == 0) throw std::invalid_argument("unknown key '" + key + "'");
    if (key == "policy") {
      bool known = false;
      for (const auto& p : fingerbench::core::policy_catalogue()) known |= p.name == value;
      if (!known) throw std::invalid_argument("unknown policy '" + value + "'");
    } else if (key.starts_with("object.") || key.starts_with("sensor.")) {
      std::size_t used = 0;
      (void)std::stod(value, &used);  // throws std::invalid_argument on a non-number
      if (used != value.size()) throw std::invalid_argument("not a number: " + value);
    }
  }
}

fb::LoadedSweep load(const std::string& text) {
  return fb::load_sweep_string(text, "sweep.yaml", {}, fake_validate);
}

// The message of the exception `text` raises on loading ("" if none).
std::string error_of(const std::string& text) {
  try {
    load(text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kGood = R"(name: demo
scenario: paper-cylinder
seed: 3
seeds: 2
base:
  object.mass: 0.3
axes:
  - grid:
      policy: [paper, pi]
      object.friction: [0.4, 0.8]
  - zip:
      object: [soda-can, tin]
      object.mass: [0.35, 0.5]
  - random:
      samples: 3
      params:
        sensor.noise_std_kpa: {log_uniform: [0.1, 2.0]}
)";

}  // namespace

TEST(SweepFile, ParsesAllAxisKindsAndCounts) {
  const auto s = load(kGood);
  EXPECT_EQ(s.spec.name, "demo");
  EXPECT_EQ(s.spec.seeds.size(), 2u);
  EXPECT_EQ(s.plan.trials.size(), 4u * 2u * 3u * 2u);
  EXPECT_EQ(s.text, kGood);
  // The zip's mass replaces the base mass.
  const auto& o = s.plan.trials.front().request.overrides;
  EXPECT_NE(
      std::find(o.begin(), o.end(), std::pair<std::string, std::string>{"object.mass", "0.35"}),
      o.end());
  EXPECT_EQ(load(kGood).plan.plan_hash, s.plan.plan_hash);
}

TEST(SweepFile, ExplicitSeedListAndCommandLineSets) {
  const std::string text = "name: a\nscenario: paper-cylinder\nseeds: [7, 9]\n";
  const std::string sets[] = {"policy=pi", "object.friction=0.5"};
  const auto s = fb::load_sweep_string(text, "a.yaml", sets, fake_validate);
  ASSERT_EQ(s.plan.trials.size(), 2u);
  EXPECT_EQ(s.plan.trials[1].request.seed, 9u);
  EXPECT_EQ(s.plan.trials[0].request.overrides.size(), 2u);
}

TEST(SweepFile, UnknownSweepKeyNamesFileLineAndKey) {
  const auto e = error_of("name: a\nscenario: paper-cylinder\naxis: []\n");
  EXPECT_NE(e.find("sweep.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("axis"), std::string::npos) << e;
}

TEST(SweepFile, UnknownOverrideKeyNamesItsLine) {
  const auto e =
      error_of("name: a\nscenario: paper-cylinder\naxes:\n  - grid:\n      object.colour: [red]\n");
  EXPECT_NE(e.find("sweep.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("object.colour"), std::string::npos) << e;
}

TEST(SweepFile, WrongTypesAreRejectedWithTheirLocation) {
  auto e = error_of("name: a\nscenario: paper-cylinder\nseeds: many\n");
  EXPECT_NE(e.find("sweep.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("seeds"), std::string::npos) << e;
  e = error_of(
      "name: a\nscenario: paper-cylinder\naxes:\n  - grid:\n      object.mass: [0.2, heavy]\n");
  EXPECT_NE(e.find("sweep.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'object.mass'"), std::string::npos) << e;
  e = error_of("name: a\nscenario: paper-cylinder\naxes:\n  - grid:\n      policy: paper\n");
  EXPECT_NE(e.find("expected a list"), std::string::npos) << e;
  e = error_of(
      "name: a\nscenario: paper-cylinder\naxes:\n  - random:\n      samples: 2\n      params:\n"
      "        object.mass: {uniform: [0.5]}\n");
  EXPECT_NE(e.find("sweep.yaml:7:"), std::string::npos) << e;
}

TEST(SweepFile, EmptyAxisIsRejected) {
  auto e = error_of("name: a\nscenario: paper-cylinder\naxes:\n  - grid:\n      policy: []\n");
  EXPECT_NE(e.find("sweep.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
  e = error_of("name: a\nscenario: paper-cylinder\naxes:\n  - zip: {}\n");
  EXPECT_NE(e.find("sweep.yaml:4:"), std::string::npos) << e;
}

TEST(SweepFile, UnknownPolicyNamesItsLineAndKey) {
  const auto e = error_of(
      "name: a\nscenario: paper-cylinder\naxes:\n  - grid:\n      object.mass: [0.3]\n"
      "      policy: [paper, telepathy]\n");
  EXPECT_NE(e.find("sweep.yaml:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'policy'"), std::string::npos) << e;
  EXPECT_NE(e.find("telepathy"), std::string::npos) << e;
}

TEST(SweepFile, UnknownScenarioAndBaseKeyAreLocated) {
  auto e = error_of("name: a\nscenario: nowhere\n");
  EXPECT_NE(e.find("sweep.yaml:2:"), std::string::npos) << e;
  e = error_of("name: a\nscenario: paper-cylinder\nbase:\n  gravity: 3\n");
  EXPECT_NE(e.find("sweep.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("gravity"), std::string::npos) << e;
}

TEST(SweepFile, ZipListsOfDifferentLengthAreRejected) {
  const auto e = error_of(
      "name: a\nscenario: paper-cylinder\naxes:\n  - zip:\n      object: [tin, mug]\n"
      "      object.mass: [0.3]\n");
  EXPECT_NE(e.find("sweep.yaml:6:"), std::string::npos) << e;
}

TEST(SweepFile, MissingFileIsAnError) {
  EXPECT_THROW(fb::load_sweep("/nonexistent/sweep.yaml", {}, fake_validate),
               fingerbench::io::ConfigError);
}
