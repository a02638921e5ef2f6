#include "fingerbench/io/thresholds_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fingerbench/io/files.hpp"

namespace fingerbench::io {
namespace {

constexpr const char* kCylinder =
    "fingers:\n"
    "  F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}\n"
    "  F2: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}\n"
    "  F3: {readjust_kpa: 20, safety_kpa: 10, change_kpa: 15}\n"
    "max_readjustments: 8\n";

core::Thresholds parse(const std::string& text, const std::vector<std::string>& sets = {}) {
  ConfigDocument doc = ConfigDocument::load_string(text, "th.yaml");
  doc.apply_overrides(sets);
  const ConfigMap root = doc.root();
  const core::Thresholds t = read_thresholds(root);
  root.finish();
  return t;
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse(text, sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return {};
}

TEST(ThresholdsFile, ReadsValuesAndDefaults) {
  const core::Thresholds t = parse(kCylinder);
  EXPECT_DOUBLE_EQ(t.finger[2].readjust_kpa, 20.0);
  EXPECT_DOUBLE_EQ(t.finger[2].safety_kpa, 10.0);
  EXPECT_DOUBLE_EQ(t.finger[0].change_kpa, 15.0);
  EXPECT_EQ(t.max_readjustments, 8);
  const core::Thresholds defaults;
  EXPECT_DOUBLE_EQ(t.torque_increment_nm, defaults.torque_increment_nm);
  EXPECT_DOUBLE_EQ(t.contact_floor_kpa, defaults.contact_floor_kpa);
}

TEST(ThresholdsFile, OverridesApply) {
  const core::Thresholds t =
      parse(kCylinder, {"fingers.F1.readjust_kpa=12", "torque_increment_nm=0.05"});
  EXPECT_DOUBLE_EQ(t.finger[0].readjust_kpa, 12.0);
  EXPECT_DOUBLE_EQ(t.torque_increment_nm, 0.05);
}

TEST(ThresholdsFile, InvertedThresholdsPointAtTheSafetyValue) {
  std::string text = kCylinder;
  text.replace(text.find("safety_kpa: 10"), 14, "safety_kpa: 25");
  EXPECT_EQ(error_of(text),
            "th.yaml:4:38: key 'fingers.F3.safety_kpa': safety threshold 25 kPa exceeds the "
            "readjustment threshold 20 kPa (safety must be <= readjustment)");
  EXPECT_EQ(error_of(kCylinder, {"fingers.F1.safety_kpa=11"}),
            "--set fingers.F1.safety_kpa=11: key 'fingers.F1.safety_kpa': safety threshold 11 kPa "
            "exceeds the readjustment threshold 10 kPa (safety must be <= readjustment)");
}

TEST(ThresholdsFile, OtherErrors) {
  EXPECT_EQ(error_of(std::string(kCylinder) + "max_readjustment: 3\n"),
            "th.yaml:6:1: key 'max_readjustment': unknown key (known keys: contact_floor_kpa, "
            "fingers, max_readjustments, torque_increment_nm)");
  EXPECT_EQ(error_of(kCylinder, {"fingers.F2.change_kpa=.nan"}),
            "--set fingers.F2.change_kpa=.nan: key 'fingers.F2.change_kpa': expected a finite "
            "number, got '.nan'");
  EXPECT_EQ(error_of(kCylinder, {"fingers.F2.readjust_kpa=-1"}),
            "--set fingers.F2.readjust_kpa=-1: key 'fingers.F2.readjust_kpa': value -1 is out of "
            "range: must be >= 0");
  EXPECT_NE(error_of("fingers:\n  F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}\n")
                .find("key 'fingers.F2': required key is missing"),
            std::string::npos);
  // A check that only core::validate knows about (the contact floor) still names the file.
  const std::string floor = error_of(kCylinder, {"contact_floor_kpa=6"});
  EXPECT_EQ(floor.rfind("th.yaml:1:1: invalid thresholds: contact_floor_kpa = 6", 0), 0u) << floor;
}

TEST(ThresholdsFile, WriteThenReadIsIdentical) {
  core::Thresholds t = parse(kCylinder);
  t.finger[1].change_kpa = 1.0 / 3.0;
  t.torque_increment_nm = 0.015;
  const std::filesystem::path path =
      std::filesystem::path(FINGERBENCH_BINARY_DIR) / "io_thresholds_roundtrip.yaml";
  write_thresholds_file(path, t);
  const core::Thresholds back = read_thresholds_file(path);
  std::filesystem::remove(path);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(back.finger[f].readjust_kpa, t.finger[f].readjust_kpa);
    EXPECT_EQ(back.finger[f].safety_kpa, t.finger[f].safety_kpa);
    EXPECT_EQ(back.finger[f].change_kpa, t.finger[f].change_kpa);
  }
  EXPECT_EQ(back.max_readjustments, t.max_readjustments);
  EXPECT_EQ(back.torque_increment_nm, t.torque_increment_nm);
  EXPECT_EQ(back.contact_floor_kpa, t.contact_floor_kpa);
}

TEST(ThresholdsFile, ShippedCylinderExampleIsThePapers) {
  const core::Thresholds t = read_thresholds_file(std::filesystem::path(FINGERBENCH_SOURCE_DIR) /
                                                  "examples" / "thresholds-cylinder.yaml");
  EXPECT_EQ(t.finger[0].readjust_kpa, 10.0);
  EXPECT_EQ(t.finger[1].readjust_kpa, 10.0);
  EXPECT_EQ(t.finger[2].readjust_kpa, 20.0);
  EXPECT_EQ(t.finger[0].safety_kpa, 5.0);
  EXPECT_EQ(t.finger[1].safety_kpa, 5.0);
  EXPECT_EQ(t.finger[2].safety_kpa, 10.0);
}

}  // namespace
}  // namespace fingerbench::io
