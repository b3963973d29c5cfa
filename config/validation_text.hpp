// The text-level helpers of the device-file validator (config/validator.cpp): key paths,
// "did you mean" suggestions, how a YAML node is described in a message, and the YAML core
// schema's reals and integers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/schema.hpp"
#include "config/yaml_tree.hpp"

namespace hesa::config::detail {

/// "a.b" from the section path "a" and the key "b" (just "b" at the top level).
std::string join(const std::string& path, const std::string& key);
/// Levenshtein distance.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The candidate closest to `word`, if it is close enough to be a likely typo.
std::optional<std::string> nearest(const std::string& word,
                                   const std::vector<std::string>& candidates);
/// Every path below `s` where a key named `key` exists (for "it belongs in section ...").
void find_key_paths(const schema::Section& s, const std::string& path, const std::string& key,
                    std::vector<std::string>& out);
/// What a node is, for "expected ..., found ..." messages.
std::string describe_found(const YamlNode& n);
/// .nan, .inf, nan, inf, infinity in any case and sign.
bool is_non_finite_spelling(std::string text);

/// A YAML core-schema decimal real. nullopt when the text is not a number at all.
struct ParsedReal {
  double value = 0.0;
  bool finite = true;
};
std::optional<ParsedReal> parse_real(const std::string& text);
/// A YAML core-schema integer (decimal, 0x hex, 0o octal); `overflow` if out of int64.
std::optional<std::int64_t> parse_integer(const std::string& text, bool& overflow);

}  // namespace hesa::config::detail
