#pragma once
// Thresholds of the finger readjustment algorithm as YAML, read through the strict config reader:
//
//   fingers:
//     F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
//     F2: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
//     F3: {readjust_kpa: 20, safety_kpa: 10, change_kpa: 15}
//   max_readjustments: 10        # optional, core::Thresholds defaults
//   torque_increment_nm: 0.02    # optional
//   contact_floor_kpa: 1.0       # optional
//
// Errors (ConfigError) name FILE:LINE:COLUMN and the key; the values are checked with
// core::validate.
#include <filesystem>
#include <span>
#include <string>

#include "fingerbench/core/thresholds.hpp"
#include "fingerbench/io/config.hpp"

namespace fingerbench::io {

// Reads the thresholds from a mapping (a file's root, or a `thresholds:` section of a scenario)
// and validates them. Does not call map.finish(): the caller owns the mapping.
core::Thresholds read_thresholds(const ConfigMap& map);
// Loads a file, applies `overrides` (`--set fingers.F1.readjust_kpa=12`), reads, rejects unknown
// keys.
core::Thresholds read_thresholds_file(const std::filesystem::path& path,
                                      std::span<const std::string> overrides = {});
std::string format_thresholds(const core::Thresholds& t);
void write_thresholds_file(const std::filesystem::path& path, const core::Thresholds& t);

}  // namespace fingerbench::io
