// Internal to config/: a plain YAML tree with the position of every node, built from yaml-cpp's
// event parser so that duplicates, anchors, aliases, tags and nesting depth can be refused
// (yaml-cpp's own Node silently keeps one of two duplicate keys and resolves aliases).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hesa::config::detail {

struct YamlNode {
  enum class Kind : std::uint8_t { kNull, kScalar, kMap, kSequence };
  Kind kind = Kind::kNull;
  std::size_t line = 0;    ///< 1-based
  std::size_t column = 0;  ///< 1-based
  std::string value;       ///< kScalar
  bool quoted = false;     ///< kScalar written in quotes (or as a block scalar)
  /// kMap: key, value, key, value, ...; kSequence: the items.
  std::vector<YamlNode> children;
};

/// Checks the bytes (size cap, empty, NUL, UTF-8, control characters) and parses one plain
/// YAML document. Throws ConfigError naming `source` on any problem.
YamlNode parse_yaml(std::string_view text, const std::string& source);

/// A scalar for a message: at most 60 characters, newlines shown as \n.
std::string shown(std::string_view text);

}  // namespace hesa::config::detail
