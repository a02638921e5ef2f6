#include "fingerbench/objects/catalogue.hpp"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <string>
#include <system_error>

#include "fingerbench/io/config.hpp"
#include "object_reader.hpp"

namespace fingerbench::objects {
namespace {

constexpr std::string_view kOverridePrefix = "object";

// The node at `keys` (numbers index sequences), or an invalid node; never creates entries.
YAML::Node find_node(YAML::Node node, std::span<const std::string> keys) {
  for (const std::string& key : keys) {
    const YAML::Node current = node;  // const access: operator[] must not insert
    if (current.IsSequence()) {
      std::size_t index = 0;
      try {
        index = std::stoul(key);
      } catch (const std::exception&) {
        return YAML::Node(YAML::NodeType::Undefined);
      }
      if (index >= current.size()) return YAML::Node(YAML::NodeType::Undefined);
      node.reset(current[index]);  // rebind; operator= would overwrite the document
    } else if (current.IsMap() && current[key]) {
      node.reset(current[key]);
    } else {
      return YAML::Node(YAML::NodeType::Undefined);
    }
  }
  return node;
}

// `mass` and `density` are alternatives: overriding one removes the other from the file, so that
// "--set mass=0.3" works on an object whose file gives a density (and vice versa).
void drop_alternative(const io::ConfigDocument& doc, const io::ConfigOverride& o) {
  const std::string& last = o.keys.back();
  if (last != "mass" && last != "density") return;
  YAML::Node parent =
      find_node(doc.node(), std::span<const std::string>(o.keys).first(o.keys.size() - 1));
  if (parent.IsDefined() && parent.IsMap()) parent.remove(last == "mass" ? "density" : "mass");
}

void apply_object_overrides(io::ConfigDocument& doc, std::span<const std::string> overrides) {
  for (const std::string& text : overrides) {
    io::ConfigOverride o = io::parse_override(text);
    if (o.keys.size() > 1 && o.keys.front() == kOverridePrefix) o.keys.erase(o.keys.begin());
    drop_alternative(doc, o);
    doc.apply_override(o);
  }
}

ObjectSpec read_document(io::ConfigDocument& doc, std::span<const std::string> overrides) {
  apply_object_overrides(doc, overrides);
  return detail::read_object(doc.root(), doc.name());
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::filesystem::path catalogue_directory() {
  if (const char* data_dir = std::getenv("FINGERBENCH_DATA_DIR"); data_dir && *data_dir) {
    return std::filesystem::path(data_dir) / "objects";
  }
  return std::filesystem::path(FINGERBENCH_SOURCE_DIR) / "objects" / "data";
}

std::vector<std::string> object_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(catalogue_directory(), ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

ObjectSpec load_object_file(const std::filesystem::path& path,
                            std::span<const std::string> overrides) {
  io::ConfigDocument doc = io::ConfigDocument::load_file(path);
  return read_document(doc, overrides);
}

ObjectSpec load_object(std::string_view name, std::span<const std::string> overrides) {
  const std::vector<std::string> names = object_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw io::ConfigError("unknown object '" + std::string(name) + "' (known: " + joined(names) +
                          "; catalogue " + catalogue_directory().string() + ")");
  }
  const std::filesystem::path path = catalogue_directory() / (std::string(name) + ".yaml");
  ObjectSpec spec = load_object_file(path, overrides);
  if (spec.name != name) {
    throw io::ConfigError(path.string() + ": key 'name': is '" + spec.name +
                          "' but the file is named '" + std::string(name) + ".yaml'");
  }
  return spec;
}

ObjectSpec load_object_string(std::string_view yaml_text, std::string source_name,
                              std::span<const std::string> overrides) {
  io::ConfigDocument doc = io::ConfigDocument::load_string(yaml_text, std::move(source_name));
  return read_document(doc, overrides);
}

}  // namespace fingerbench::objects
