// Validation of a parsed device file against the schema (config/validator.cpp): every key known,
// typed and in range, orderings between keys held, then the values written into the schema's
// bound fields all at once (nothing is written if anything is refused).
#pragma once

#include <string>

#include "common/schema.hpp"
#include "config/loader.hpp"
#include "config/yaml_tree.hpp"

namespace hesa::config::detail {

/// Validates `tree` (parsed from `source`) against `root` and applies it; throws ConfigError.
LoadReport validate_and_apply(const YamlNode& tree, const std::string& source,
                              schema::Section& root);

}  // namespace hesa::config::detail
