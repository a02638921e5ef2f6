#include "fingerbench/io/config.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

namespace fingerbench::io {
namespace detail {

// Where a document came from: its name and the overrides applied to it, by key path.
struct ConfigOrigin {
  struct Applied {
    std::string path;  // display path of the node the override replaced, e.g. "pads[0].rows"
    std::string text;  // the override as given
    // The part of the typed key above this document ("object." when the scenario routed
    // `--set object.mass=...` to the object file), so messages name the key as typed.
    std::string key_prefix;
  };
  std::string name;
  std::vector<Applied> overrides;  // in order of application; later ones win
};

// Which keys of a mapping were read, and the sub-mappings read from it.
struct MapState {
  YAML::Node node;
  std::string path;
  std::set<std::string, std::less<>> known;
  std::vector<std::shared_ptr<MapState>> children;
};

}  // namespace detail
namespace {

std::string child_path(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  std::string p(parent);
  p += '.';
  p += key;
  return p;
}

std::string index_path(std::string_view parent, std::size_t i) {
  return std::string(parent) + "[" + std::to_string(i) + "]";
}

// True when `path` is `prefix` or lies below it.
bool is_within(std::string_view path, std::string_view prefix) {
  if (!path.starts_with(prefix)) return false;
  if (path.size() == prefix.size()) return true;
  const char next = path[prefix.size()];
  return next == '.' || next == '[';
}

std::string mark_text(const std::string& name, const YAML::Mark& m) {
  if (m.is_null() || m.line < 0) return name;
  return name + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string describe(const YAML::Node& n) {
  if (!n || n.IsNull()) return "nothing (null)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  return "a mapping";
}

std::optional<std::size_t> parse_index(std::string_view s) {
  std::size_t i = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
  if (ec != std::errc{} || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return i;
}

// A plain scalar's text without a leading '+' (YAML allows it, from_chars does not).
std::string_view number_text(const std::string& s) {
  std::string_view v(s);
  if (v.starts_with('+')) v.remove_prefix(1);
  return v;
}

// YAML forbids a key twice in one mapping, but yaml-cpp keeps both and lookups find the first:
// `mass: 0.44` then `mass: -1` would run with 0.44. Refuse it, naming both places.
void refuse_duplicate_keys(const YAML::Node& node, const std::string& name, const std::string& path,
                           int depth = 0) {
  if (depth > 200) throw ConfigError(mark_text(name, node.Mark()) + ": nested too deeply");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuse_duplicate_keys(node[i], name, index_path(path, i), depth + 1);
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark, std::less<>> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    const auto [first, inserted] = seen.emplace(key, it->first.Mark());
    if (!inserted) {
      const auto line = [](const YAML::Mark& m) { return std::to_string(m.line + 1); };
      throw ConfigError(mark_text(name, it->first.Mark()) + ": key '" + child_path(path, key) +
                        "' appears twice in one mapping, at lines " + line(first->second) +
                        " and " + line(it->first.Mark()) + "; keep one");
    }
    refuse_duplicate_keys(it->second, name, child_path(path, key), depth + 1);
  }
}

}  // namespace

ConfigOverride parse_override(std::string_view text) {
  const auto fail = [&](std::string_view what) -> ConfigError {
    return ConfigError("--set " + std::string(text) + ": " + std::string(what));
  };
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos) throw fail("expected KEY=VALUE");
  const std::string_view key = text.substr(0, eq);
  const std::string_view value = text.substr(eq + 1);
  ConfigOverride o;
  o.text = std::string(text);
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string_view part =
        key.substr(start, dot == std::string_view::npos ? key.npos : dot - start);
    if (part.empty()) throw fail("empty key component in '" + std::string(key) + "'");
    o.keys.emplace_back(part);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  if (value.empty()) throw fail("missing value after '='");
  try {
    o.value = YAML::Load(std::string(value));
  } catch (const YAML::Exception& e) {
    throw fail("value is not valid YAML: " + e.msg);
  }
  try {
    refuse_duplicate_keys(o.value, "value", "");
  } catch (const ConfigError& e) {
    throw fail(e.what());
  }
  return o;
}

// ---------------------------------------------------------------------------------------------
ConfigValue::ConfigValue(std::shared_ptr<const detail::ConfigOrigin> origin, YAML::Node node,
                         std::string path, std::shared_ptr<detail::MapState> parent)
    : origin_(std::move(origin)), node_(node), path_(std::move(path)), parent_(std::move(parent)) {}

namespace {

// The override that set the node at `path`, if any (the last one wins).
const detail::ConfigOrigin::Applied* applied_at(const detail::ConfigOrigin& origin,
                                                const std::string& path) {
  const detail::ConfigOrigin::Applied* from = nullptr;
  for (const auto& o : origin.overrides)
    if (is_within(path, o.path)) from = &o;
  return from;
}

// A key path as the user typed it: with the routing prefix when an override set it.
std::string shown_path(const detail::ConfigOrigin& origin, const std::string& path) {
  const detail::ConfigOrigin::Applied* from = applied_at(origin, path);
  return from ? from->key_prefix + path : path;
}

}  // namespace

std::string ConfigValue::where() const {
  if (const auto* from = applied_at(*origin_, path_)) return "--set " + from->text;
  return mark_text(origin_->name, node_ ? node_.Mark() : YAML::Mark::null_mark());
}

void ConfigValue::fail(std::string_view what) const {
  std::string msg = where() + ": ";
  if (!path_.empty()) msg += "key '" + shown_path(*origin_, path_) + "': ";
  msg += what;
  throw ConfigError(msg);
}

double ConfigValue::as_number() const {
  if (!node_ || !node_.IsScalar()) fail("expected a number, got " + describe(node_));
  const std::string& s = node_.Scalar();
  double v = 0.0;
  const std::string_view t = number_text(s);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s.ends_with(".inf") || s.ends_with(".Inf") ||
      s.ends_with(".INF"))
    fail("expected a finite number, got '" + s + "'");
  if (ec == std::errc::result_out_of_range) fail("number '" + s + "' is out of range");
  if (ec != std::errc{} || end != t.data() + t.size() || t.empty())
    fail("expected a number, got '" + s + "'");
  if (!std::isfinite(v)) fail("expected a finite number, got '" + s + "'");
  return v;
}

std::int64_t ConfigValue::as_integer() const {
  if (!node_ || !node_.IsScalar()) fail("expected an integer, got " + describe(node_));
  const std::string& s = node_.Scalar();
  std::int64_t v = 0;
  const std::string_view t = number_text(s);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) fail("integer '" + s + "' is out of range");
  if (ec != std::errc{} || end != t.data() + t.size() || t.empty())
    fail("expected an integer, got '" + s + "'");
  return v;
}

bool ConfigValue::as_bool() const {
  if (node_ && node_.IsScalar()) {
    if (node_.Scalar() == "true") return true;
    if (node_.Scalar() == "false") return false;
  }
  fail("expected true or false, got " + describe(node_));
}

std::string ConfigValue::as_string() const {
  if (!node_ || !node_.IsScalar()) fail("expected a string, got " + describe(node_));
  return node_.Scalar();
}

Eigen::Vector3d ConfigValue::as_vector3() const {
  if (!node_ || !node_.IsSequence() || node_.size() != 3)
    fail("expected [x, y, z], got " + (node_ && node_.IsSequence()
                                           ? "a sequence of " + std::to_string(node_.size())
                                           : describe(node_)));
  const std::vector<ConfigValue> items = as_sequence();
  return {items[0].as_number(), items[1].as_number(), items[2].as_number()};
}

ConfigMap ConfigValue::as_mapping() const {
  ConfigMap m(*this);
  return m;
}

std::vector<ConfigValue> ConfigValue::as_sequence() const {
  if (!node_ || !node_.IsSequence()) fail("expected a sequence, got " + describe(node_));
  std::vector<ConfigValue> items;
  items.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i)
    items.emplace_back(origin_, node_[i], index_path(path_, i), parent_);
  return items;
}

// ---------------------------------------------------------------------------------------------
ConfigMap::ConfigMap(const ConfigValue& value) : self_(value) {
  const YAML::Node& n = value.node();
  if (n && !n.IsNull() && !n.IsMap()) value.fail("expected a mapping, got " + describe(n));
  // Register with the mapping this one was read from, so that its finish() covers us too; a
  // mapping read twice shares one record of known keys.
  const auto& parent = value.parent_;
  if (parent) {
    for (const auto& child : parent->children)
      if (child->path == value.path()) state_ = child;
  }
  if (!state_) {
    state_ = std::make_shared<detail::MapState>();
    state_->node = n;
    state_->path = value.path();
    if (parent) parent->children.push_back(state_);
  }
}

bool ConfigMap::has(std::string_view key) const { return find(key).has_value(); }

std::optional<ConfigValue> ConfigMap::find(std::string_view key) const {
  state_->known.emplace(key);
  const YAML::Node& n = state_->node;
  if (!n || !n.IsMap()) return std::nullopt;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key)
      return ConfigValue(self_.origin_, it->second, child_path(path(), key), state_);
  }
  return std::nullopt;
}

ConfigValue ConfigMap::get(std::string_view key) const {
  if (auto v = find(key)) return *v;
  std::string msg =
      self_.where() + ": key '" + child_path(path(), key) + "': required key is missing";
  throw ConfigError(msg);
}

std::vector<std::pair<std::string, ConfigValue>> ConfigMap::entries() const {
  std::vector<std::pair<std::string, ConfigValue>> out;
  const YAML::Node& n = state_->node;
  if (!n || !n.IsMap()) return out;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    state_->known.insert(key);
    out.emplace_back(key, ConfigValue(self_.origin_, it->second, child_path(path(), key), state_));
  }
  return out;
}

double ConfigMap::number(std::string_view key, std::optional<double> fallback,
                         const NumberRange& range) const {
  const std::optional<ConfigValue> v = fallback ? find(key) : std::optional(get(key));
  if (!v) return *fallback;
  const double x = v->as_number();
  const bool low = range.min_exclusive ? !(x > range.min) : x < range.min;
  if (low || x > range.max) {
    std::ostringstream what;
    what << "value " << x << " is out of range: must be ";
    if (std::isfinite(range.min)) what << (range.min_exclusive ? "> " : ">= ") << range.min;
    if (std::isfinite(range.min) && std::isfinite(range.max)) what << " and ";
    if (std::isfinite(range.max)) what << "<= " << range.max;
    v->fail(what.str());
  }
  return x;
}

double ConfigMap::positive(std::string_view key, std::optional<double> fallback) const {
  return number(key, fallback, {.min = 0.0, .min_exclusive = true});
}

double ConfigMap::non_negative(std::string_view key, std::optional<double> fallback) const {
  return number(key, fallback, {.min = 0.0});
}

std::int64_t ConfigMap::integer(std::string_view key, std::optional<std::int64_t> fallback,
                                std::int64_t min, std::int64_t max) const {
  const std::optional<ConfigValue> v = fallback ? find(key) : std::optional(get(key));
  if (!v) return *fallback;
  const std::int64_t x = v->as_integer();
  if (x < min || x > max) {
    std::string what = "value " + std::to_string(x) + " is out of range: must be";
    if (min != std::numeric_limits<std::int64_t>::min()) what += " >= " + std::to_string(min);
    if (min != std::numeric_limits<std::int64_t>::min() &&
        max != std::numeric_limits<std::int64_t>::max())
      what += " and";
    if (max != std::numeric_limits<std::int64_t>::max()) what += " <= " + std::to_string(max);
    v->fail(what);
  }
  return x;
}

bool ConfigMap::boolean(std::string_view key, std::optional<bool> fallback) const {
  const std::optional<ConfigValue> v = fallback ? find(key) : std::optional(get(key));
  return v ? v->as_bool() : *fallback;
}

std::string ConfigMap::string(std::string_view key, std::optional<std::string> fallback) const {
  const std::optional<ConfigValue> v = fallback ? find(key) : std::optional(get(key));
  return v ? v->as_string() : *fallback;
}

std::size_t ConfigMap::choice(std::string_view key, std::span<const std::string_view> names,
                              std::optional<std::size_t> fallback) const {
  const std::optional<ConfigValue> v = fallback ? find(key) : std::optional(get(key));
  if (!v) return *fallback;
  const std::string s = v->as_string();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) return i;
  std::string list;
  for (const std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  v->fail("'" + s + "' is not one of: " + list);
}

Eigen::Vector3d ConfigMap::vector3(std::string_view key,
                                   std::optional<Eigen::Vector3d> fallback) const {
  const std::optional<ConfigValue> v = fallback ? find(key) : std::optional(get(key));
  return v ? v->as_vector3() : *fallback;
}

ConfigMap ConfigMap::mapping(std::string_view key) const { return get(key).as_mapping(); }

std::optional<ConfigMap> ConfigMap::optional_mapping(std::string_view key) const {
  if (auto v = find(key)) return v->as_mapping();
  return std::nullopt;
}

std::vector<ConfigValue> ConfigMap::sequence(std::string_view key, bool required) const {
  const std::optional<ConfigValue> v = required ? std::optional(get(key)) : find(key);
  if (!v) return {};
  return v->as_sequence();
}

void ConfigMap::finish() const {
  std::string errors;
  std::vector<const detail::MapState*> pending{state_.get()};
  while (!pending.empty()) {
    const detail::MapState* s = pending.back();
    pending.pop_back();
    for (const auto& c : s->children) pending.push_back(c.get());
    if (!s->node || !s->node.IsMap()) continue;
    for (auto it = s->node.begin(); it != s->node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
      if (s->known.contains(key)) continue;
      const ConfigValue k(self_.origin_, it->first, child_path(s->path, key), nullptr);
      std::string known;
      for (const std::string& n : s->known) known += (known.empty() ? "" : ", ") + n;
      if (!errors.empty()) errors += "; ";
      errors += k.where() + ": key '" + shown_path(*self_.origin_, k.path()) + "': unknown key";
      if (!known.empty()) errors += " (known keys: " + known + ")";
    }
  }
  if (!errors.empty()) throw ConfigError(errors);
}

// ---------------------------------------------------------------------------------------------
ConfigDocument::ConfigDocument(YAML::Node root, std::string name)
    : root_(root), origin_(std::make_shared<detail::ConfigOrigin>()) {
  origin_->name = std::move(name);
}

const std::string& ConfigDocument::name() const { return origin_->name; }

ConfigDocument ConfigDocument::load_string(std::string_view text, std::string name) {
  try {
    YAML::Node root = YAML::Load(std::string(text));
    refuse_duplicate_keys(root, name, "");
    return ConfigDocument(root, std::move(name));
  } catch (const YAML::Exception& e) {
    throw ConfigError(mark_text(name, e.mark) + ": " + e.msg);
  }
}

ConfigDocument ConfigDocument::load_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path.string());
}

void ConfigDocument::apply_override(const ConfigOverride& o) {
  const auto fail = [&](const std::string& what) -> ConfigError {
    return ConfigError("--set " + o.text + ": " + what);
  };
  if (o.keys.empty()) throw fail("empty key");
  if (!root_ || root_.IsNull()) root_ = YAML::Node(YAML::NodeType::Map);
  // Node::reset rebinds the handle; plain assignment would overwrite the node it refers to.
  YAML::Node node;
  node.reset(root_);
  std::string path;
  for (std::size_t i = 0; i < o.keys.size(); ++i) {
    const std::string& key = o.keys[i];
    const bool last = i + 1 == o.keys.size();
    if (node.IsSequence()) {
      const std::optional<std::size_t> index = parse_index(key);
      if (!index || *index >= node.size())
        throw fail("key '" + path + "' is a sequence of " + std::to_string(node.size()) + "; '" +
                   key + "' is not an index into it");
      path = index_path(path, *index);
      if (last) {
        node[*index] = o.value;
      } else {
        YAML::Node next = node[*index];
        node.reset(next);
      }
      continue;
    }
    if (node.IsScalar())
      throw fail("key '" + path + "' is a value, not a mapping; it has no key '" + key + "'");
    path = child_path(path, key);
    if (last) {
      node[key] = o.value;
    } else {
      YAML::Node next = node[key];
      if (!next.IsDefined() || next.IsNull()) {
        node[key] = YAML::Node(YAML::NodeType::Map);
        next.reset(node[key]);
      }
      node.reset(next);
    }
  }
  // A caller that routed `--set object.mass=...` here stripped "object." from o.keys: keep it
  // for messages.
  const std::string typed = o.text.substr(0, o.text.find('='));
  std::string joined;
  for (const std::string& k : o.keys) joined += (joined.empty() ? "" : ".") + k;
  std::string prefix;
  if (typed.size() > joined.size() && typed.ends_with("." + joined))
    prefix = typed.substr(0, typed.size() - joined.size());
  origin_->overrides.push_back({path, o.text, prefix});
}

void ConfigDocument::apply_overrides(std::span<const std::string> texts, std::string_view prefix) {
  for (const std::string& text : texts) {
    ConfigOverride o = parse_override(text);
    std::string_view key(text);
    key = key.substr(0, key.find('='));
    if (!prefix.empty()) {
      if (!key.starts_with(prefix)) continue;
      // Parse the stripped assignment, but keep the full text for messages.
      ConfigOverride stripped = parse_override(text.substr(prefix.size()));
      stripped.text = text;
      o = std::move(stripped);
    }
    apply_override(o);
  }
}

ConfigMap ConfigDocument::root() const {
  return ConfigMap(ConfigValue(origin_, root_, "", nullptr));
}

std::string ConfigDocument::emit() const {
  YAML::Emitter out;
  out << root_;
  return out.c_str();
}

}  // namespace fingerbench::io
