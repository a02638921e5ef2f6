#include "fingerbench/io/thresholds_file.hpp"

#include <array>
#include <limits>

#include "fingerbench/io/csv.hpp"
#include "fingerbench/io/files.hpp"

namespace fingerbench::io {
namespace {

constexpr std::array<const char*, core::kFingerCount> kFingerKeys{"F1", "F2", "F3"};

}  // namespace

core::Thresholds read_thresholds(const ConfigMap& map) {
  core::Thresholds t;
  const ConfigMap fingers = map.mapping("fingers");
  for (std::size_t f = 0; f < kFingerKeys.size(); ++f) {
    const ConfigMap m = fingers.mapping(kFingerKeys[f]);
    core::FingerThresholds& ft = t.finger[f];
    ft.readjust_kpa = m.non_negative("readjust_kpa");
    ft.safety_kpa = m.non_negative("safety_kpa");
    ft.change_kpa = m.positive("change_kpa");
    // Checked here rather than only by core::validate so that the message points at the line.
    if (ft.safety_kpa > ft.readjust_kpa)
      m.get("safety_kpa")
          .fail("safety threshold " + format_number(ft.safety_kpa) +
                " kPa exceeds the readjustment threshold " + format_number(ft.readjust_kpa) +
                " kPa (safety must be <= readjustment)");
  }
  t.max_readjustments = static_cast<int>(
      map.integer("max_readjustments", t.max_readjustments, 0, std::numeric_limits<int>::max()));
  t.torque_increment_nm = map.non_negative("torque_increment_nm", t.torque_increment_nm);
  t.contact_floor_kpa = map.non_negative("contact_floor_kpa", t.contact_floor_kpa);
  if (const std::string error = core::threshold_error(t); !error.empty())
    map.value().fail("invalid thresholds: " + error);
  return t;
}

core::Thresholds read_thresholds_file(const std::filesystem::path& path,
                                      std::span<const std::string> overrides) {
  ConfigDocument doc = ConfigDocument::load_file(path);
  doc.apply_overrides(overrides);
  const ConfigMap root = doc.root();
  const core::Thresholds t = read_thresholds(root);
  root.finish();
  return t;
}

std::string format_thresholds(const core::Thresholds& t) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "fingers" << YAML::Value << YAML::BeginMap;
  for (std::size_t f = 0; f < kFingerKeys.size(); ++f) {
    const core::FingerThresholds& ft = t.finger[f];
    // Numbers as their shortest exact text, so that a written file reads back bit-identical.
    out << YAML::Key << kFingerKeys[f] << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "readjust_kpa" << YAML::Value << format_number(ft.readjust_kpa) << YAML::Key
        << "safety_kpa" << YAML::Value << format_number(ft.safety_kpa) << YAML::Key << "change_kpa"
        << YAML::Value << format_number(ft.change_kpa) << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "max_readjustments" << YAML::Value << t.max_readjustments;
  out << YAML::Key << "torque_increment_nm" << YAML::Value << format_number(t.torque_increment_nm);
  out << YAML::Key << "contact_floor_kpa" << YAML::Value << format_number(t.contact_floor_kpa);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void write_thresholds_file(const std::filesystem::path& path, const core::Thresholds& t) {
  write_text_file_atomically(path, format_thresholds(t));
}

}  // namespace fingerbench::io
