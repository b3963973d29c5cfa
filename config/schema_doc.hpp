// Text generated from a schema tree: the key list of `hesa config schema`, the key-by-key
// reference in docs/config.md, and a YAML rendering of the bound values (round trips).
#pragma once

#include <string>

#include "common/schema.hpp"

namespace hesa::config {

/// One line per key: path, type, unit, allowed values, default or REQUIRED, description.
std::string schema_text(const schema::Section& root);

/// The generated part of docs/config.md: one table per section.
std::string schema_markdown(const schema::Section& root);

/// The values currently in the bound targets, as a device file that loads back to the same
/// values (optional sections whose present flag is false are left out).
std::string to_yaml(const schema::Section& root);

/// A commented device-file skeleton: every key with its default and its description as a
/// comment; required keys are left empty with "REQUIRED" (so the skeleton does not load until
/// they are filled in).
std::string schema_yaml_skeleton(const schema::Section& root);

/// Number of value keys in the tree (all sections), and of safety keys.
std::size_t count_keys(const schema::Section& root);
std::size_t count_safety_keys(const schema::Section& root);

}  // namespace hesa::config
