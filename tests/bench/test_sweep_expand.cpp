#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

#include "fingerbench/bench/sweep_plan.hpp"

namespace fb = fingerbench::bench;

namespace {

fb::AxisColumn column(const std::string& key, std::initializer_list<const char*> values) {
  fb::AxisColumn c;
  c.key = key;
  c.where = {"test.yaml:1:1"};
  for (const char* v : values) c.values.push_back({key, v, {"test.yaml:1:1"}});
  return c;
}

fb::SweepSpec base_spec() {
  fb::SweepSpec s;
  s.name = "t";
  s.scenario = "paper-cylinder";
  s.seed = 11;
  return s;
}

std::string value_of(const fb::PlannedTrial& t, const std::string& key) {
  for (const auto& [k, v] : t.request.overrides) {
    if (k == key) return v;
  }
  return "<unset>";
}

fb::RandomAxis random_axis(int samples) {
  fb::RandomAxis r;
  r.samples = samples;
  r.parameters.push_back({"object.friction", fb::Distribution::Uniform, 0.2, 0.9, {}, {}});
  r.parameters.push_back({"sensor.noise_std_kpa", fb::Distribution::LogUniform, 0.1, 10.0, {}, {}});
  r.parameters.push_back({"planner.bias_counts", fb::Distribution::UniformInt, -3, 3, {}, {}});
  fb::RandomParameter choice{"policy", fb::Distribution::Choice, 0, 0, {}, {}};
  choice.choices = {{"policy", "paper", {}}, {"policy", "pi", {}}};
  r.parameters.push_back(choice);
  return r;
}

}  // namespace

TEST(Expand, GridIsCartesianWithLastKeyFastestAndSeedsInnermost) {
  auto spec = base_spec();
  spec.axes.push_back(fb::GridAxis{
      {column("policy", {"paper", "pi"}), column("object.friction", {"0.3", "0.6", "0.9"})}, {}});
  spec.seeds = {5, 6};
  const auto plan = fb::expand(spec);
  ASSERT_EQ(plan.trials.size(), 2u * 3u * 2u);
  EXPECT_EQ(value_of(plan.trials[0], "policy"), "paper");
  EXPECT_EQ(value_of(plan.trials[0], "object.friction"), "0.3");
  EXPECT_EQ(plan.trials[0].request.seed, 5u);
  EXPECT_EQ(plan.trials[1].request.seed, 6u);
  EXPECT_EQ(value_of(plan.trials[2], "object.friction"), "0.6");
  EXPECT_EQ(value_of(plan.trials[6], "policy"), "pi");
  for (std::size_t i = 0; i < plan.trials.size(); ++i) EXPECT_EQ(plan.trials[i].index, i);
  EXPECT_EQ(plan.swept_keys, (std::vector<std::string>{"policy", "object.friction"}));
}

TEST(Expand, ZipTakesListsInParallelAndAxesMultiply) {
  auto spec = base_spec();
  spec.axes.push_back(fb::ZipAxis{
      {column("object", {"soda-can", "tin", "mug"}), column("object.mass", {"0.3", "0.5", "0.2"})},
      {}});
  spec.axes.push_back(fb::GridAxis{{column("policy", {"paper", "squeeze"})}, {}});
  const auto plan = fb::expand(spec);
  ASSERT_EQ(plan.trials.size(), 3u * 2u);
  EXPECT_EQ(value_of(plan.trials[2], "object"), "tin");
  EXPECT_EQ(value_of(plan.trials[2], "object.mass"), "0.5");
  EXPECT_EQ(value_of(plan.trials[3], "policy"), "squeeze");
}

TEST(Expand, UnequalZipAndEmptyAxesAreRejected) {
  auto spec = base_spec();
  spec.axes.push_back(
      fb::ZipAxis{{column("object", {"tin", "mug"}), column("object.mass", {"0.3"})}, {}});
  EXPECT_THROW(fb::expand(spec), std::invalid_argument);
  spec.axes = {fb::GridAxis{{column("policy", {})}, {}}};
  EXPECT_THROW(fb::expand(spec), std::invalid_argument);
  spec.axes = {fb::RandomAxis{}};
  EXPECT_THROW(fb::expand(spec), std::invalid_argument);
}

TEST(Expand, RandomSamplesAreDeterministicInRangeAndDependOnTheSweepSeed) {
  auto spec = base_spec();
  spec.axes.push_back(random_axis(50));
  const auto a = fb::expand(spec);
  const auto b = fb::expand(spec);
  ASSERT_EQ(a.trials.size(), 50u);
  std::set<std::string> policies;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].request.overrides, b.trials[i].request.overrides);
    EXPECT_EQ(a.trials[i].id, b.trials[i].id);
    const double mu = std::stod(value_of(a.trials[i], "object.friction"));
    const double noise = std::stod(value_of(a.trials[i], "sensor.noise_std_kpa"));
    const int bias = std::stoi(value_of(a.trials[i], "planner.bias_counts"));
    EXPECT_GE(mu, 0.2);
    EXPECT_LT(mu, 0.9);
    EXPECT_GE(noise, 0.1);
    EXPECT_LE(noise, 10.0);
    EXPECT_GE(bias, -3);
    EXPECT_LE(bias, 3);
    policies.insert(value_of(a.trials[i], "policy"));
  }
  EXPECT_EQ(policies, (std::set<std::string>{"paper", "pi"}));
  spec.seed = 12;
  const auto c = fb::expand(spec);
  EXPECT_NE(c.trials[0].request.overrides, a.trials[0].request.overrides);
  EXPECT_NE(c.plan_hash, a.plan_hash);
}

TEST(Expand, AddingAnAxisKeepsTheSamplesOfAnEarlierRandomAxis) {
  auto spec = base_spec();
  spec.axes.push_back(random_axis(4));
  const auto before = fb::expand(spec);
  spec.axes.push_back(fb::GridAxis{{column("object", {"tin", "mug"})}, {}});
  const auto after = fb::expand(spec);
  ASSERT_EQ(after.trials.size(), 8u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(value_of(after.trials[2 * i], "object.friction"),
              value_of(before.trials[i], "object.friction"));
  }
}

TEST(Expand, IdsAreStableHashesOfTheRequestAndUnique) {
  auto spec = base_spec();
  spec.axes.push_back(fb::GridAxis{{column("object.friction", {"0.3", "0.6", "0.9"})}, {}});
  spec.seeds = {1, 2, 3};
  const auto plan = fb::expand(spec);
  std::set<std::string> ids;
  for (const auto& t : plan.trials) {
    EXPECT_EQ(t.id.size(), 16u);
    EXPECT_EQ(t.id, fb::trial_id(t.request));
    ids.insert(t.id);
  }
  EXPECT_EQ(ids.size(), plan.trials.size());
  // The id depends on the request only, not on where the trial sits in the plan.
  auto reordered = spec;
  reordered.seeds = {3, 2, 1};
  const auto other = fb::expand(reordered);
  EXPECT_EQ(other.trials[2].id, plan.trials[0].id);
  EXPECT_NE(other.plan_hash, plan.plan_hash);
  auto request = plan.trials[0].request;
  request.record_series = !request.record_series;
  EXPECT_EQ(fb::trial_id(request), plan.trials[0].id);
  request.seed += 1;
  EXPECT_NE(fb::trial_id(request), plan.trials[0].id);
}

TEST(Expand, AxisReplacesBaseAndParentsComeBeforeChildren) {
  auto spec = base_spec();
  spec.base = {{"object.mass", "0.3", {}}, {"policy", "paper", {}}};
  spec.axes.push_back(fb::GridAxis{{column("policy", {"pi"}), column("object", {"tin"})}, {}});
  const auto plan = fb::expand(spec);
  ASSERT_EQ(plan.trials.size(), 1u);
  const auto& o = plan.trials[0].request.overrides;
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0], (std::pair<std::string, std::string>{"policy", "pi"}));
  EXPECT_EQ(o[1], (std::pair<std::string, std::string>{"object", "tin"}));
  EXPECT_EQ(o[2], (std::pair<std::string, std::string>{"object.mass", "0.3"}));
}

TEST(Expand, SeedAsAnAxisKeyAndConflicts) {
  auto spec = base_spec();
  spec.axes.push_back(fb::GridAxis{{column("seed", {"4", "9"})}, {}});
  const auto plan = fb::expand(spec);
  ASSERT_EQ(plan.trials.size(), 2u);
  EXPECT_EQ(plan.trials[1].request.seed, 9u);
  EXPECT_TRUE(plan.trials[1].request.overrides.empty());
  spec.seeds = {1};
  EXPECT_THROW(fb::expand(spec), std::invalid_argument);
  spec.seeds.clear();
  spec.axes = {fb::GridAxis{{column("seed", {"x"})}, {}}};
  EXPECT_THROW(fb::expand(spec), std::invalid_argument);
}

TEST(Expand, KeySweptTwiceOrRepeatedValueIsRejected) {
  auto spec = base_spec();
  spec.axes.push_back(fb::GridAxis{{column("policy", {"paper"})}, {}});
  spec.axes.push_back(fb::GridAxis{{column("policy", {"pi"})}, {}});
  EXPECT_THROW(fb::expand(spec), std::invalid_argument);
  spec.axes = {fb::GridAxis{{column("policy", {"paper", "paper"})}, {}}};
  EXPECT_THROW(fb::expand(spec), std::invalid_argument);
}

TEST(Expand, DerivedSeedsAreDeterministicDistinctAndSmall) {
  const auto a = fb::derived_seeds(3, 100);
  EXPECT_EQ(a, fb::derived_seeds(3, 100));
  EXPECT_EQ(std::set<std::uint64_t>(a.begin(), a.end()).size(), 100u);
  EXPECT_TRUE(std::all_of(a.begin(), a.end(), [](auto s) { return s < (1ULL << 31U); }));
  EXPECT_NE(a, fb::derived_seeds(4, 100));
}

TEST(Shard, PartitionsThePlan) {
  auto spec = base_spec();
  spec.axes.push_back(
      fb::GridAxis{{column("object.friction", {"0.1", "0.2", "0.3", "0.4", "0.5"})}, {}});
  spec.seeds = {1, 2};
  const auto plan = fb::expand(spec);
  for (int n = 1; n <= 4; ++n) {
    std::vector<int> hits(plan.trials.size(), 0);
    for (int k = 1; k <= n; ++k) {
      for (const auto& t : plan.trials) hits[t.index] += fb::in_shard(t, {k, n}) ? 1 : 0;
    }
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << n;
  }
  EXPECT_EQ(fb::parse_shard("2/3").index, 2);
  EXPECT_EQ(fb::parse_shard("2/3").count, 3);
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/b", "1/2x", ""}) {
    EXPECT_THROW(fb::parse_shard(bad), std::invalid_argument) << bad;
  }
}
