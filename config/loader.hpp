// The device-file loader: reads YAML against a schema tree (common/schema.hpp) and fills its
// bound targets, or refuses with one precise ConfigError (SAFETY.md S34). Strict: unknown keys,
// wrong types, missing required keys, non-finite numbers, out-of-range values, min >= max,
// duplicate keys, anchors/aliases/merge keys/tags, empty, binary, oversized or too deeply nested
// files are all refused. Nothing is ever clamped or default-filled for a required key.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "common/schema.hpp"
#include "config/config_error.hpp"

namespace hesa::config {

/// Files larger than this are refused before parsing (bounds the parse time).
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  // 1 MiB
/// Maps and sequences nested deeper than this are refused while parsing.
inline constexpr std::size_t kMaxNestingDepth = 16;

/// What a successful load saw.
struct LoadReport {
  std::size_t keys = 0;         ///< value keys given in the file (sections not counted)
  std::size_t safety_keys = 0;  ///< of which safety keys (SAFETY.md)
};

/// Loads `path` into the targets bound by `root`. All-or-nothing: on ConfigError no target
/// has been written. Keys absent from the file get their schema default again; an optional
/// section's `present` flag says whether the file had it.
LoadReport load_file(const std::string& path, schema::Section& root);

/// The same on text already in memory; `source_name` is the file name used in messages.
LoadReport load_string(std::string_view text, const std::string& source_name,
                       schema::Section& root);

}  // namespace hesa::config
