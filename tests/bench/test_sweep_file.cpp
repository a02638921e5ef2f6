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

TEST(SweepFile, NameMustNotLeadOutOfResults) {
  for (const char* name : {"../../x", "a/b", ".hidden", "/etc/x"}) {
    const auto e = error_of(std::string("name: '") + name + "'\nscenario: paper-cylinder\n");
    EXPECT_NE(e.find("sweep.yaml:1:"), std::string::npos) << e;
    EXPECT_NE(e.find("is not a plain file name"), std::string::npos) << e;
  }
  EXPECT_EQ(error_of("name: policies-friction_2.v3\nscenario: paper-cylinder\n"), "");
}

TEST(SweepFile, DuplicateKeysAreRefusedNamingBothLines) {
  const auto e = error_of(
      "name: a\nscenario: paper-cylinder\nbase:\n  object.mass: 0.44\n  object.mass: -1\n");
  EXPECT_NE(e.find("sweep.yaml:5:3: key 'base.object.mass' appears twice in one mapping, at "
                   "lines 4 and 5"),
            std::string::npos)
      << e;
}

// A grid of 10^8 points (four lists of 100) is refused from the lists' lengths, at the axis's
// line, before anything is expanded (expanding it took 14 GB).
TEST(SweepFile, OversizedGridIsRefusedBeforeExpansionWithItsLine) {
  std::string values = "[";
  for (int i = 0; i < 100; ++i) values += (i > 0 ? ", " : "") + std::to_string(0.1 + i * 1e-3);
  values += "]";
  const std::string text = "name: a\nscenario: paper-cylinder\naxes:\n  - grid:\n" +
                           std::string("      object.friction: ") + values + "\n" +
                           "      object.mass: " + values + "\n" +
                           "      sensor.noise_std_kpa: " + values + "\n" +
                           "      planner.bias_counts: " + values + "\n";
  const auto e = error_of(text);
  EXPECT_NE(e.find("sweep.yaml:5:"), std::string::npos) << e;  // the grid's mapping
  EXPECT_NE(e.find("too many trials: this axis's 100000000 points"), std::string::npos) << e;
  // Within the limit per axis, but not with the seeds: located at `seeds`.
  const auto s = error_of(
      "name: a\nscenario: paper-cylinder\nseeds: 1000000\naxes:\n  - grid:\n"
      "      object.friction: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]\n");
  EXPECT_NE(s.find("sweep.yaml:3:"), std::string::npos) << s;
  EXPECT_NE(s.find("11 combinations x 1000000 seeds"), std::string::npos) << s;
}

// The old check stopped after 20 000 combinations; a bad value first combined at combination
// 30 000 (the first axis varies slowest) is found and located.
TEST(SweepFile, EveryCombinationIsValidatedWithoutACap) {
  std::string frictions = "[";
  for (int i = 0; i < 150; ++i) frictions += std::to_string(0.2 + i * 1e-3) + ", ";
  frictions += "heavy]";
  std::string noises = "[";
  for (int i = 0; i < 200; ++i) noises += (i > 0 ? ", " : "") + std::to_string(i * 1e-3);
  noises += "]";
  std::size_t calls = 0;
  const fb::RequestValidator counting = [&](const fingerbench::sim::TrialRequest& r) {
    ++calls;
    fake_validate(r);
  };
  const std::string text =
      "name: a\nscenario: paper-cylinder\naxes:\n  - grid: {object.friction: " + frictions +
      "}\n  - grid: {sensor.noise_std_kpa: " + noises + "}\n";
  try {
    fb::load_sweep_string(text, "sweep.yaml", {}, counting);
    FAIL() << "the bad value passed";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.yaml:4:"), std::string::npos) << e.what();
    // The column of the bad value in its line: 'heavy' alone is not a number.
    const std::string line = "  - grid: {object.friction: " + frictions + "}";
    EXPECT_NE(std::string(e.what()).find("sweep.yaml:4:" + std::to_string(line.find("heavy") + 1) +
                                         ": key 'object.friction'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_GT(calls, 30000u);
  // All valid: every one of the 150 x 200 combinations is checked (plus scenario and base).
  calls = 0;
  frictions.replace(frictions.find("heavy"), 5, "0.9");
  const std::string good =
      "name: a\nscenario: paper-cylinder\naxes:\n  - grid: {object.friction: " + frictions +
      "}\n  - grid: {sensor.noise_std_kpa: " + noises + "}\n";
  EXPECT_EQ(fb::load_sweep_string(good, "sweep.yaml", {}, counting).plan.trials.size(), 30200u);
  EXPECT_EQ(calls, 2u + 30200u);
}
