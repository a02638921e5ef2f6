#pragma once
// Internal: the object schema (see objects/README.md) read from a strict config mapping.
#include <string>

#include "fingerbench/io/config.hpp"
#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::objects::detail {

// Reads, validates and completes (geometry expansion, mass properties) one object. Throws
// io::ConfigError with the position of the offending key.
ObjectSpec read_object(const io::ConfigMap& root, const std::string& source_file);

}  // namespace fingerbench::objects::detail
