#include "fingerbench/bench/sweep_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fingerbench/io/config.hpp"

namespace fingerbench::bench {
namespace {

constexpr std::int64_t kMaxSeeds = 1'000'000;
constexpr std::int64_t kMaxSamples = 1'000'000;

SourceLocation location_of(const io::ConfigValue& v) { return {v.where()}; }

// A --set value as text: scalars as written, sequences and mappings as flow YAML.
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

std::string value_text(const io::ConfigValue& v) {
  if (v.is_null()) v.fail("a value is missing");
  return value_text(v.node());
}

bool valid_key(std::string_view key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' ||
      key.find("..") != std::string_view::npos) {
    return false;
  }
  return std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

// The default database is results/NAME.sqlite: a name must not lead out of results/.
bool valid_sweep_name(std::string_view name) {
  if (name.empty() || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

void check_key(const std::string& key, const io::ConfigValue& where) {
  if (!valid_key(key)) {
    where.fail("'" + key + "' is not a --set key (letters, digits, '_', '-', '.'-separated)");
  }
}

Assignment assignment(const std::string& key, const io::ConfigValue& v) {
  return {key, value_text(v), location_of(v)};
}

// The columns of a grid or zip axis: each key with its list of values.
std::vector<AxisColumn> read_columns(const io::ConfigMap& m, const char* kind) {
  std::vector<AxisColumn> columns;
  for (const auto& [key, value] : m.entries()) {
    check_key(key, value);
    if (std::any_of(columns.begin(), columns.end(), [&](const auto& c) { return c.key == key; })) {
      value.fail("key appears twice in this axis");
    }
    if (!value.node().IsSequence()) value.fail("expected a list of values");
    AxisColumn column{key, {}, location_of(value)};
    for (const auto& item : value.as_sequence()) column.values.push_back(assignment(key, item));
    if (column.values.empty()) value.fail("empty list of values: an axis needs at least one");
    columns.push_back(std::move(column));
  }
  if (columns.empty()) m.value().fail(std::string(kind) + " axis without keys");
  return columns;
}

RandomParameter read_random_parameter(const std::string& key, const io::ConfigValue& value) {
  check_key(key, value);
  RandomParameter p;
  p.key = key;
  p.where = location_of(value);
  const io::ConfigMap m = value.as_mapping();
  static constexpr std::pair<const char*, Distribution> kKinds[] = {
      {"uniform", Distribution::Uniform},
      {"log_uniform", Distribution::LogUniform},
      {"uniform_int", Distribution::UniformInt},
      {"choice", Distribution::Choice},
  };
  int found = 0;
  for (const auto& [name, distribution] : kKinds) {
    const auto v = m.find(name);
    if (!v) continue;
    ++found;
    p.distribution = distribution;
    const auto items = v->as_sequence();
    if (distribution == Distribution::Choice) {
      for (const auto& item : items) p.choices.push_back(assignment(key, item));
      if (p.choices.empty()) v->fail("empty list of choices");
      continue;
    }
    if (items.size() != 2) v->fail("expected [low, high]");
    if (distribution == Distribution::UniformInt) {
      p.low = static_cast<double>(items[0].as_integer());
      p.high = static_cast<double>(items[1].as_integer());
    } else {
      p.low = items[0].as_number();
      p.high = items[1].as_number();
    }
    if (!(p.low <= p.high)) v->fail("low must not exceed high");
    if (distribution == Distribution::LogUniform && !(p.low > 0.0)) {
      v->fail("log_uniform needs low > 0");
    }
  }
  m.finish();
  if (found != 1) value.fail("expected exactly one of uniform, log_uniform, uniform_int, choice");
  return p;
}

Axis read_axis(const io::ConfigValue& item) {
  const io::ConfigMap m = item.as_mapping();
  const int kinds = int{m.has("grid")} + int{m.has("zip")} + int{m.has("random")};
  if (kinds != 1) item.fail("an axis needs exactly one of grid, zip, random");
  Axis axis;
  if (const auto grid = m.optional_mapping("grid")) {
    axis = GridAxis{read_columns(*grid, "grid"), location_of(grid->value())};
  } else if (const auto zip = m.optional_mapping("zip")) {
    axis = ZipAxis{read_columns(*zip, "zip"), location_of(zip->value())};
    const auto& z = std::get<ZipAxis>(axis);
    for (const auto& c : z.columns) {
      if (c.values.size() != z.columns.front().values.size()) {
        throw io::ConfigError(c.where.str() + ": key '" + c.key +
                              "': zip lists differ in length (" + std::to_string(c.values.size()) +
                              " values, but " + z.columns.front().key + " has " +
                              std::to_string(z.columns.front().values.size()) + ")");
      }
    }
  } else {
    const io::ConfigMap r = m.mapping("random");
    RandomAxis random;
    random.where = location_of(r.value());
    random.samples = static_cast<int>(r.integer("samples", std::nullopt, 1, kMaxSamples));
    const io::ConfigMap params = r.mapping("params");
    for (const auto& [key, value] : params.entries()) {
      if (std::any_of(random.parameters.begin(), random.parameters.end(),
                      [&](const auto& p) { return p.key == key; })) {
        value.fail("key appears twice in this axis");
      }
      random.parameters.push_back(read_random_parameter(key, value));
    }
    if (random.parameters.empty()) params.value().fail("random axis without parameters");
    axis = std::move(random);
  }
  return axis;
}

std::vector<std::uint64_t> read_seeds(const io::ConfigValue& v, std::uint64_t sweep_seed) {
  if (!v.node().IsSequence()) {
    const auto n = v.as_integer();
    if (n < 1 || n > kMaxSeeds) v.fail("expected a seed count in [1, 1000000] or a list of seeds");
    return derived_seeds(sweep_seed, static_cast<std::size_t>(n));
  }
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const auto& item : v.as_sequence()) {
    const auto s = item.as_integer();
    if (s < 0) item.fail("a seed must not be negative");
    if (!seen.insert(static_cast<std::uint64_t>(s)).second) item.fail("repeated seed");
    seeds.push_back(static_cast<std::uint64_t>(s));
  }
  if (seeds.empty()) v.fail("empty list of seeds");
  return seeds;
}

// `stop_quality: BOOL` or a mapping of sim::StopQualityOptions fields (which turns it on).
void read_stop_quality(const io::ConfigValue& v, SweepSpec& spec) {
  if (!v.node().IsMap()) {
    spec.stop_quality = v.as_bool();
    return;
  }
  const io::ConfigMap m = v.as_mapping();
  spec.stop_quality = true;
  spec.stop_quality_options.slip_tolerance_mm =
      m.non_negative("slip_tolerance_mm", spec.stop_quality_options.slip_tolerance_mm);
  spec.stop_quality_options.contact_break_justifies =
      m.boolean("contact_break_justifies", spec.stop_quality_options.contact_break_justifies);
  m.finish();
}

std::string join_keys(const std::vector<std::string>& keys) {
  std::string joined;
  for (const auto& k : keys) joined += (joined.empty() ? "" : ".") + k;
  return joined;
}

}  // namespace

SweepSpec parse_sweep(std::string_view text, const std::string& source_name,
                      std::span<const std::string> extra_sets) {
  const auto doc = io::ConfigDocument::load_string(text, source_name);
  const io::ConfigMap root = doc.root();
  SweepSpec spec;
  const auto name = root.get("name");
  spec.name = name.as_string();
  if (spec.name.empty()) name.fail("the sweep needs a non-empty name");
  if (!valid_sweep_name(spec.name)) {
    name.fail("'" + spec.name +
              "' is not a plain file name (letters, digits, '_', '-', '.', not starting with "
              "'.'): it names the database results/NAME.sqlite");
  }
  const auto scenario = root.get("scenario");
  spec.scenario = scenario.as_string();
  if (spec.scenario.empty()) scenario.fail("the scenario must not be empty");
  spec.scenario_where = location_of(scenario);
  spec.seed = static_cast<std::uint64_t>(
      root.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  if (const auto seeds = root.find("seeds")) {
    spec.seeds = read_seeds(*seeds, spec.seed);
    spec.seeds_where = location_of(*seeds);
  }
  spec.record_series = root.boolean("record_series", false);
  if (const auto stop_quality = root.find("stop_quality")) read_stop_quality(*stop_quality, spec);
  if (const auto base = root.optional_mapping("base")) {
    for (const auto& [key, value] : base->entries()) {
      check_key(key, value);
      if (std::any_of(spec.base.begin(), spec.base.end(),
                      [&](const auto& a) { return a.key == key; })) {
        value.fail("key appears twice in base");
      }
      spec.base.push_back(assignment(key, value));
    }
  }
  for (const auto& item : root.sequence("axes")) spec.axes.push_back(read_axis(item));
  root.finish();

  for (const auto& text_set : extra_sets) {
    const auto o = io::parse_override(text_set);
    const std::string key = join_keys(o.keys);
    Assignment a{key, value_text(o.value), {"--set " + o.text}};
    const auto it = std::find_if(spec.base.begin(), spec.base.end(),
                                 [&](const auto& b) { return b.key == key; });
    if (it != spec.base.end()) {
      *it = std::move(a);
    } else {
      spec.base.push_back(std::move(a));
    }
  }
  return spec;
}

void validate_sweep(const SweepSpec& spec, const RequestValidator& validate) {
  if (!validate) return;
  const std::uint64_t seed =
      spec.seeds.empty() ? derived_seeds(spec.seed, 1).front() : spec.seeds.front();
  // The message of validating base + these points, empty when valid.
  auto problem = [&](const SweepSpec& s, std::span<const AxisPoint* const> points) {
    try {
      validate(compose_request(s, points, seed));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto fail_at = [](const SourceLocation& where, const std::string& key, std::string what) {
    // The loader names the override it was given ("--set KEY=VALUE: key 'KEY': ..."); here the
    // value came from the sweep file, whose line already names the key.
    const std::string as_set = "--set " + key + "=";
    if (what.rfind(as_set, 0) == 0) {
      if (const auto colon = what.find(": "); colon != std::string::npos) what.erase(0, colon + 2);
    }
    const std::string named = "key '" + key + "': ";
    if (what.rfind(named, 0) == 0) what.erase(0, named.size());
    throw io::ConfigError(where.str() + ": key '" + key + "': " + what);
  };

  // The scenario alone, then each base assignment alone, then the whole base.
  SweepSpec bare = spec;
  bare.base.clear();
  if (auto e = problem(bare, {}); !e.empty()) fail_at(spec.scenario_where, "scenario", e);
  for (const auto& a : spec.base) {
    const AxisPoint single{a};
    const AxisPoint* points[] = {&single};
    if (auto e = problem(bare, points); !e.empty()) fail_at(a.where, a.key, e);
  }
  if (auto e = problem(spec, {}); !e.empty()) fail_at(spec.scenario_where, "base", e);

  // Every combination of axis points (seeds aside), so that values valid only together (an
  // object and its own size keys) are judged together; the points are made one at a time (a
  // grid's product is never held). On a failure, the culprit is the first assignment that fails
  // on its own, else the whole combination.
  check_plan_size(spec);
  std::vector<AxisPointSource> axes;
  std::size_t combinations = 1;
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    axes.emplace_back(spec.axes[i], spec.seed, i);
    combinations *= axes.back().size();
  }
  std::vector<std::size_t> odometer(axes.size(), 0);
  std::vector<const AxisPoint*> points(axes.size());
  for (std::size_t c = 0; c < combinations; ++c) {
    for (std::size_t a = 0; a < axes.size(); ++a) points[a] = &axes[a].at(odometer[a]);
    if (auto e = problem(spec, points); !e.empty()) {
      std::string keys;
      for (const auto* point : points) {
        for (const auto& a : *point) {
          const AxisPoint single{a};
          const AxisPoint* one[] = {&single};
          if (auto alone = problem(spec, one); !alone.empty()) fail_at(a.where, a.key, alone);
          keys += (keys.empty() ? "" : ", ") + a.key;
        }
      }
      const auto& where = points.empty() ? spec.scenario_where : points.front()->front().where;
      fail_at(where, keys, "this combination is invalid: " + e);
    }
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++odometer[a] < axes[a].size()) break;
      odometer[a] = 0;
    }
  }
}

LoadedSweep load_sweep_string(std::string_view text, const std::string& source_name,
                              std::span<const std::string> extra_sets,
                              const RequestValidator& validate) {
  LoadedSweep loaded;
  loaded.source_name = source_name;
  loaded.text = std::string(text);
  loaded.spec = parse_sweep(text, source_name, extra_sets);
  loaded.plan = expand(loaded.spec);
  validate_sweep(loaded.spec, validate);
  return loaded;
}

LoadedSweep load_sweep(const std::filesystem::path& path, std::span<const std::string> extra_sets,
                       const RequestValidator& validate) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::ConfigError(path.string() + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  return load_sweep_string(text.str(), path.string(), extra_sets, validate);
}

}  // namespace fingerbench::bench
