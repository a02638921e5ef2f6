#pragma once
// The object catalogue: one YAML file per object in the catalogue directory (schema:
// objects/README.md), loaded strictly with file:line errors (io::ConfigError).
//
// Overrides are `--set` texts with keys relative to the object ("mass=0.35", "friction=0.4",
// "size.radius=0.04", "inner_masses.0.mass=0.2"); a leading "object." is stripped, so the CLI's
// "object.mass=0.35" works too. Every override is applied: pass only the object's ones.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::objects {

// $FINGERBENCH_DATA_DIR/objects if that variable is set, else FINGERBENCH_SOURCE_DIR/objects/data.
std::filesystem::path catalogue_directory();

// The names (file stems of *.yaml) in the catalogue directory, sorted.
std::vector<std::string> object_names();

// Loads and validates one object file. Throws io::ConfigError "FILE:LINE:COL: key 'k': ...".
ObjectSpec load_object_file(const std::filesystem::path& path,
                            std::span<const std::string> overrides = {});

// Loads NAME from the catalogue directory; an unknown name throws io::ConfigError listing the
// known ones. The file's `name` must equal NAME.
ObjectSpec load_object(std::string_view name, std::span<const std::string> overrides = {});

// The same from YAML text (for tests and generated objects); `source_name` appears in errors.
ObjectSpec load_object_string(std::string_view yaml_text, std::string source_name,
                              std::span<const std::string> overrides = {});

}  // namespace fingerbench::objects
