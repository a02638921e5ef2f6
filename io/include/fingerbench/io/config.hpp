#pragma once
// The strict YAML configuration layer every fingerbench file goes through (objects, scenarios,
// thresholds, sweeps): a document that remembers where it came from, `--set a.b.c=value`
// overrides, and a reader that reads typed fields, checks them and reports every unknown key.
//
// Every error is a ConfigError whose message reads
//   FILE:LINE:COLUMN: key 'a.b': what is wrong
// or, for a value that came from an override,
//   --set a.b=v: key 'a.b': what is wrong
//
// Typical use:
//   io::ConfigDocument doc = io::ConfigDocument::load_file(path);
//   doc.apply_overrides(sets, "object.");      // only the --set keys under object.
//   io::ConfigMap root = doc.root();
//   double mass = root.positive("mass_kg");    // required
//   double mu = root.number("friction", 0.5, {.min = 0.0});
//   root.finish();                              // throws on any unknown key, in any sub-mapping
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

namespace fingerbench::io {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One parsed `--set key=value`: key split at '.', value parsed as YAML (scalar or flow).
struct ConfigOverride {
  std::string text;               // as given, for messages: "a.b=0.35"
  std::vector<std::string> keys;  // {"a", "b"}
  YAML::Node value;
};
// Throws ConfigError("--set TEXT: ...") when TEXT is not KEY=VALUE.
ConfigOverride parse_override(std::string_view text);

namespace detail {
struct ConfigOrigin;
struct MapState;
}  // namespace detail

class ConfigMap;

// One node of a document with its key path ("a.b[2].c"), able to say where it came from.
class ConfigValue {
 public:
  ConfigValue(std::shared_ptr<const detail::ConfigOrigin> origin, YAML::Node node, std::string path,
              std::shared_ptr<detail::MapState> parent);

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  // "FILE:LINE:COLUMN", "FILE" (node without a position) or "--set a.b=v".
  std::string where() const;
  [[noreturn]] void fail(std::string_view what) const;

  bool is_null() const { return !node_ || node_.IsNull(); }
  double as_number() const;  // finite
  std::int64_t as_integer() const;
  bool as_bool() const;  // true / false only
  std::string as_string() const;
  Eigen::Vector3d as_vector3() const;  // [x, y, z], finite
  ConfigMap as_mapping() const;
  std::vector<ConfigValue> as_sequence() const;

 private:
  friend class ConfigMap;
  std::shared_ptr<const detail::ConfigOrigin> origin_;
  YAML::Node node_;
  std::string path_;
  std::shared_ptr<detail::MapState> parent_;  // the mapping that holds this value, if any
};

// Closed interval by default; `min_exclusive` makes the lower bound strict (> min).
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
};

// A strict reader over one mapping. A field read without a fallback is required. Every key read
// (or looked at with has/find) is marked as known; finish() throws one ConfigError that lists every
// key that was never read, in this mapping and in every sub-mapping obtained from it.
class ConfigMap {
 public:
  explicit ConfigMap(const ConfigValue& value);  // fails unless value is a mapping (or null)

  const ConfigValue& value() const { return self_; }
  const std::string& path() const { return self_.path(); }

  bool has(std::string_view key) const;
  std::optional<ConfigValue> find(std::string_view key) const;
  ConfigValue get(std::string_view key) const;  // required
  // Every entry in file order, all marked as known (for mappings keyed by user-chosen names).
  std::vector<std::pair<std::string, ConfigValue>> entries() const;

  double number(std::string_view key, std::optional<double> fallback = std::nullopt,
                const NumberRange& range = {}) const;
  double positive(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  double non_negative(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback = std::nullopt,
                       std::int64_t min = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t max = std::numeric_limits<std::int64_t>::max()) const;
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(std::string_view key,
                     std::optional<std::string> fallback = std::nullopt) const;
  // One of `names`; returns its index in `names`.
  std::size_t choice(std::string_view key, std::span<const std::string_view> names,
                     std::optional<std::size_t> fallback = std::nullopt) const;
  template <class E>
  E enumeration(std::string_view key, std::initializer_list<std::pair<std::string_view, E>> options,
                std::optional<E> fallback = std::nullopt) const;
  Eigen::Vector3d vector3(std::string_view key,
                          std::optional<Eigen::Vector3d> fallback = std::nullopt) const;
  ConfigMap mapping(std::string_view key) const;  // required
  std::optional<ConfigMap> optional_mapping(std::string_view key) const;
  // An absent key gives an empty sequence unless `required`.
  std::vector<ConfigValue> sequence(std::string_view key, bool required = false) const;

  // Throws ConfigError naming every unknown key (with its position), "; "-separated.
  void finish() const;

 private:
  ConfigValue self_;
  std::shared_ptr<detail::MapState> state_;
};

// A YAML document and its origin (file name and the overrides applied to it).
class ConfigDocument {
 public:
  // Parse errors become ConfigError "FILE:LINE:COLUMN: what"; a missing file "FILE: cannot read".
  static ConfigDocument load_file(const std::filesystem::path& path);
  static ConfigDocument load_string(std::string_view text, std::string name = "<string>");

  const std::string& name() const;
  const YAML::Node& node() const { return root_; }
  // Sets the node at o.keys (creating mappings on the way; a number addresses a sequence
  // element) to o.value. Later overrides win.
  void apply_override(const ConfigOverride& o);
  void apply_override(std::string_view text) { apply_override(parse_override(text)); }
  // Applies the overrides whose key starts with `prefix` (e.g. "object."), with the prefix
  // removed; the others are ignored. An empty prefix applies all.
  void apply_overrides(std::span<const std::string> texts, std::string_view prefix = "");

  ConfigMap root() const;
  // The effective document (after overrides) as YAML text, for provenance.
  std::string emit() const;

 private:
  ConfigDocument(YAML::Node root, std::string name);
  YAML::Node root_;
  std::shared_ptr<detail::ConfigOrigin> origin_;
};

template <class E>
E ConfigMap::enumeration(std::string_view key,
                         std::initializer_list<std::pair<std::string_view, E>> options,
                         std::optional<E> fallback) const {
  std::vector<std::string_view> names;
  std::optional<std::size_t> fallback_index;
  std::size_t i = 0;
  for (const auto& [name, e] : options) {
    names.push_back(name);
    if (fallback && e == *fallback) fallback_index = i;
    ++i;
  }
  if (fallback && !fallback_index)
    throw std::logic_error("ConfigMap::enumeration: the fallback is not one of the options");
  const std::size_t chosen = choice(key, names, fallback_index);
  return std::data(options)[chosen].second;
}

}  // namespace fingerbench::io
