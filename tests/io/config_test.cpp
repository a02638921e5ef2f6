#include "fingerbench/io/config.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fingerbench::io {
namespace {

// The message of the ConfigError that `f` throws (fails the test when it throws nothing).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return {};
}

constexpr const char* kObject =
    "name: cube\n"
    "mass_kg: 0.35\n"
    "friction: 0.8\n"
    "hollow: false\n"
    "shape: box\n"
    "size: [0.05, 0.06, 0.07]\n"
    "inner:\n"
    "  radius_m: 0.01\n"
    "  count: 2\n"
    "tags: [a, b]\n";

enum class Shape { Box, Sphere };

TEST(Config, ReadsTypedFields) {
  const ConfigDocument doc = ConfigDocument::load_string(kObject, "cube.yaml");
  const ConfigMap root = doc.root();
  EXPECT_EQ(root.string("name"), "cube");
  EXPECT_DOUBLE_EQ(root.positive("mass_kg"), 0.35);
  EXPECT_DOUBLE_EQ(root.number("friction", 0.5, {.min = 0.0, .max = 1.0}), 0.8);
  EXPECT_FALSE(root.boolean("hollow"));
  EXPECT_EQ(root.enumeration<Shape>("shape", {{"box", Shape::Box}, {"sphere", Shape::Sphere}}),
            Shape::Box);
  EXPECT_EQ(root.vector3("size"), Eigen::Vector3d(0.05, 0.06, 0.07));
  const ConfigMap inner = root.mapping("inner");
  EXPECT_DOUBLE_EQ(inner.positive("radius_m"), 0.01);
  EXPECT_EQ(inner.integer("count", std::nullopt, 0, 10), 2);
  const std::vector<ConfigValue> tags = root.sequence("tags");
  ASSERT_EQ(tags.size(), 2u);
  EXPECT_EQ(tags[1].as_string(), "b");
  EXPECT_EQ(tags[1].path(), "tags[1]");
  // Defaults for absent keys.
  EXPECT_DOUBLE_EQ(root.number("restitution", 0.1), 0.1);
  EXPECT_TRUE(root.boolean("visible", true));
  EXPECT_TRUE(root.sequence("absent").empty());
  EXPECT_FALSE(root.optional_mapping("extra").has_value());
  EXPECT_NO_THROW(root.finish());
}

TEST(Config, ErrorsNameFileLineColumnAndKey) {
  const ConfigDocument doc = ConfigDocument::load_string(kObject, "cube.yaml");
  const ConfigMap root = doc.root();
  EXPECT_EQ(error_of([&] { root.number("name"); }),
            "cube.yaml:1:7: key 'name': expected a number, got 'cube'");
  EXPECT_EQ(error_of([&] { root.number("mass_kg", 0.0, {.max = 0.2}); }),
            "cube.yaml:2:10: key 'mass_kg': value 0.35 is out of range: must be <= 0.2");
  EXPECT_EQ(error_of([&] { root.mapping("inner").integer("count", 0, 3, 9); }),
            "cube.yaml:9:10: key 'inner.count': value 2 is out of range: must be >= 3 and <= 9");
  EXPECT_EQ(error_of([&] { root.boolean("shape"); }),
            "cube.yaml:5:8: key 'shape': expected true or false, got 'box'");
  EXPECT_EQ(error_of([&] {
              root.choice("shape", std::vector<std::string_view>{"sphere", "cyl"});
            }),
            "cube.yaml:5:8: key 'shape': 'box' is not one of: sphere, cyl");
  EXPECT_EQ(error_of([&] { root.sequence("tags")[0].as_number(); }),
            "cube.yaml:10:8: key 'tags[0]': expected a number, got 'a'");
  EXPECT_EQ(error_of([&] { root.vector3("tags"); }),
            "cube.yaml:10:7: key 'tags': expected [x, y, z], got a sequence of 2");
  EXPECT_EQ(error_of([&] { root.mapping("name"); }),
            "cube.yaml:1:7: key 'name': expected a mapping, got 'cube'");
  // A required key that is missing is reported at the mapping that should hold it.
  EXPECT_EQ(error_of([&] { root.mapping("inner").positive("mass_kg"); }),
            "cube.yaml:8:3: key 'inner.mass_kg': required key is missing");
}

TEST(Config, RejectsNonFiniteAndMalformedNumbers) {
  const ConfigDocument doc =
      ConfigDocument::load_string("a: .nan\nb: .inf\nc: 1.5x\nd: 2.5\ne:\nf: -0\n", "n.yaml");
  const ConfigMap root = doc.root();
  EXPECT_EQ(error_of([&] { root.number("a"); }),
            "n.yaml:1:4: key 'a': expected a finite number, got '.nan'");
  EXPECT_EQ(error_of([&] { root.number("b"); }),
            "n.yaml:2:4: key 'b': expected a finite number, got '.inf'");
  EXPECT_EQ(error_of([&] { root.number("c"); }),
            "n.yaml:3:4: key 'c': expected a number, got '1.5x'");
  EXPECT_EQ(error_of([&] { root.integer("d"); }),
            "n.yaml:4:4: key 'd': expected an integer, got '2.5'");
  EXPECT_NE(error_of([&] { root.number("e"); }).find("key 'e': expected a number, got nothing"),
            std::string::npos);
  EXPECT_NE(error_of([&] { root.positive("f"); }).find("must be > 0"), std::string::npos);
}

TEST(Config, FinishReportsEveryUnknownKeyIncludingSubMappings) {
  const ConfigDocument doc = ConfigDocument::load_string(kObject, "cube.yaml");
  const ConfigMap root = doc.root();
  root.string("name");
  root.number("mass_kg");
  root.mapping("inner").number("radius_m");
  const std::string msg = error_of([&] { root.finish(); });
  for (const char* key : {"friction", "hollow", "shape", "size", "tags", "inner.count"})
    EXPECT_NE(msg.find("key '" + std::string(key) + "': unknown key"), std::string::npos) << key;
  EXPECT_NE(msg.find("cube.yaml:3:1: key 'friction': unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cube.yaml:9:3: key 'inner.count': unknown key"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("key 'name'"), std::string::npos);
  EXPECT_EQ(msg.find('\n'), std::string::npos);  // one line
}

TEST(Config, AMappingReadTwiceSharesItsKnownKeys) {
  const ConfigDocument doc = ConfigDocument::load_string("inner:\n  a: 1\n  b: 2\n", "t.yaml");
  const ConfigMap root = doc.root();
  root.mapping("inner").integer("a");
  root.mapping("inner").integer("b");
  EXPECT_NO_THROW(root.finish());
}

TEST(Config, OverridesReplaceAndAddValues) {
  ConfigDocument doc = ConfigDocument::load_string(kObject, "cube.yaml");
  doc.apply_override("mass_kg=0.5");
  doc.apply_override("inner.count=4");
  doc.apply_override("size=[1, 2, 3]");
  doc.apply_override("hollow=true");
  doc.apply_override("tags.1=c");
  doc.apply_override("new.deep.key=7");
  const ConfigMap root = doc.root();
  EXPECT_DOUBLE_EQ(root.number("mass_kg"), 0.5);
  EXPECT_EQ(root.mapping("inner").integer("count"), 4);
  EXPECT_DOUBLE_EQ(root.mapping("inner").number("radius_m"), 0.01);  // untouched sibling
  EXPECT_EQ(root.vector3("size"), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(root.boolean("hollow"));
  EXPECT_EQ(root.sequence("tags")[1].as_string(), "c");
  EXPECT_EQ(root.mapping("new").mapping("deep").integer("key"), 7);
  EXPECT_EQ(root.string("name"), "cube");
}

TEST(Config, OverrideErrorsNameTheOverride) {
  ConfigDocument doc = ConfigDocument::load_string(kObject, "cube.yaml");
  doc.apply_override("mass_kg=heavy");
  doc.apply_override("inner={radius_m: -1}");
  doc.apply_override("typo=1");
  const ConfigMap root = doc.root();
  EXPECT_EQ(error_of([&] { root.number("mass_kg"); }),
            "--set mass_kg=heavy: key 'mass_kg': expected a number, got 'heavy'");
  // A value below an overridden sub-tree came from that override.
  EXPECT_EQ(
      error_of([&] { root.mapping("inner").positive("radius_m"); }),
      "--set inner={radius_m: -1}: key 'inner.radius_m': value -1 is out of range: must be > 0");
  // Values the override did not touch still point into the file.
  EXPECT_EQ(error_of([&] { root.number("name"); }),
            "cube.yaml:1:7: key 'name': expected a number, got 'cube'");
  root.string("name");
  EXPECT_NE(error_of([&] { root.finish(); }).find("--set typo=1: key 'typo': unknown key"),
            std::string::npos);
}

TEST(Config, MalformedOverridesAreRejected) {
  EXPECT_EQ(error_of([] { parse_override("mass_kg"); }), "--set mass_kg: expected KEY=VALUE");
  EXPECT_EQ(error_of([] { parse_override("a..b=1"); }),
            "--set a..b=1: empty key component in 'a..b'");
  EXPECT_EQ(error_of([] { parse_override("a="); }), "--set a=: missing value after '='");
  EXPECT_NE(error_of([] { parse_override("a=[1, 2"); }).find("--set a=[1, 2: value is not valid"),
            std::string::npos);
  ConfigDocument doc = ConfigDocument::load_string(kObject, "cube.yaml");
  EXPECT_EQ(error_of([&] { doc.apply_override("mass_kg.x=1"); }),
            "--set mass_kg.x=1: key 'mass_kg' is a value, not a mapping; it has no key 'x'");
  EXPECT_EQ(error_of([&] { doc.apply_override("tags.5=1"); }),
            "--set tags.5=1: key 'tags' is a sequence of 2; '5' is not an index into it");
}

TEST(Config, PrefixedOverridesApplyToASubTree) {
  ConfigDocument doc = ConfigDocument::load_string(kObject, "cube.yaml");
  const std::vector<std::string> sets{"object.mass_kg=0.9", "scenario.seed=3", "object.friction=x"};
  doc.apply_overrides(sets, "object.");
  const ConfigMap root = doc.root();
  EXPECT_DOUBLE_EQ(root.number("mass_kg"), 0.9);
  EXPECT_FALSE(root.has("seed"));
  EXPECT_EQ(error_of([&] { root.number("friction"); }),
            "--set object.friction=x: key 'object.friction': expected a number, got 'x'");
}

TEST(Config, ParseErrorsAndMissingFiles) {
  EXPECT_EQ(error_of([] {
              ConfigDocument::load_string("a: [1, 2\nb: 3\n", "bad.yaml");
            }).rfind("bad.yaml:", 0),
            0u);
  EXPECT_EQ(error_of([] { ConfigDocument::load_file("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: cannot read the file");
  EXPECT_EQ(error_of([] { ConfigDocument::load_string("- 1\n- 2\n", "seq.yaml").root(); }),
            "seq.yaml:1:1: expected a mapping, got a sequence");
}

TEST(Config, EntriesMarkUserNamedKeysKnown) {
  const ConfigDocument doc =
      ConfigDocument::load_string("axes:\n  mass_kg: [0.1, 0.2]\n  friction: [0.5]\n", "s.yaml");
  const ConfigMap root = doc.root();
  const auto entries = root.mapping("axes").entries();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].first, "mass_kg");
  EXPECT_EQ(entries[1].second.as_sequence().size(), 1u);
  EXPECT_NO_THROW(root.finish());
}

TEST(Config, EmitReflectsOverrides) {
  ConfigDocument doc = ConfigDocument::load_string("a: 1\n", "e.yaml");
  doc.apply_override("b.c=2");
  const ConfigDocument again = ConfigDocument::load_string(doc.emit(), "again.yaml");
  EXPECT_EQ(again.root().integer("a"), 1);
  EXPECT_EQ(again.root().mapping("b").integer("c"), 2);
}

}  // namespace
}  // namespace fingerbench::io

namespace fingerbench::io {
namespace {

TEST(Config, DuplicateKeysAreRefusedNamingBothLines) {
  // yaml-cpp alone keeps the first value: 0.44 would run and -1 be ignored.
  EXPECT_EQ(
      error_of([] { ConfigDocument::load_string("name: x\nmass: 0.44\nmass: -1\n", "o.yaml"); }),
      "o.yaml:3:1: key 'mass' appears twice in one mapping, at lines 2 and 3; keep one");
  // Nested, in a sequence, and in flow style, with the key path.
  EXPECT_EQ(error_of([] {
              ConfigDocument::load_string(
                  "axes:\n  - grid:\n      policy: [paper]\n"
                  "      policy: [pi]\n",
                  "s.yaml");
            }),
            "s.yaml:4:7: key 'axes[0].grid.policy' appears twice in one mapping, at lines 3 and "
            "4; keep one");
  EXPECT_NE(error_of([] {
              ConfigDocument::load_string("base: {a: 1, b: 2, a: 3}\n", "f.yaml");
            }).find("key 'base.a' appears twice"),
            std::string::npos);
  // The same key in two mappings is fine.
  EXPECT_NO_THROW(ConfigDocument::load_string("a: {x: 1}\nb: {x: 2}\n", "ok.yaml"));
  // A --set value is YAML too.
  EXPECT_NE(error_of([] { parse_override("shape={x: 1, x: 2}"); }).find("--set shape={x: 1, x: 2}"),
            std::string::npos);
}

}  // namespace
}  // namespace fingerbench::io
