#include "config/validation_text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

namespace hesa::config::detail {

using schema::Section;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// The nearest of `candidates` to `word`, when it is near enough to be a likely typo.
std::optional<std::string> nearest(const std::string& word,
                                   const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  if (!best) return std::nullopt;
  const std::size_t allowed = std::max<std::size_t>(2, std::max(word.size(), best->size()) / 3);
  if (best_distance > allowed) return std::nullopt;
  return best;
}

/// Finds where else in the tree a key with this exact name is declared ("safety.x").
void find_key_paths(const Section& s, const std::string& path, const std::string& key,
                    std::vector<std::string>& out) {
  for (const auto& f : s.fields()) {
    if (f.key == key) out.push_back(join(path, f.key));
  }
  for (const auto& sub : s.sections()) {
    if (sub.key() == key) out.push_back(join(path, sub.key()));
    find_key_paths(sub, join(path, sub.key()), key, out);
  }
}

std::string describe_found(const YamlNode& n) {
  switch (n.kind) {
    case YamlNode::Kind::kNull:
      return "no value";
    case YamlNode::Kind::kMap:
      return "a map (nested keys)";
    case YamlNode::Kind::kSequence:
      return "a sequence";
    case YamlNode::Kind::kScalar:
      return n.quoted ? "the string \"" + shown(n.value) + "\"" : "'" + shown(n.value) + "'";
  }
  return "?";
}

bool is_non_finite_spelling(std::string text) {
  for (auto& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.erase(0, 1);
  return text == ".nan" || text == ".inf" || text == "nan" || text == "inf" || text == "infinity" ||
         text == ".infinity";
}

std::optional<ParsedReal> parse_real(const std::string& text) {
  if (is_non_finite_spelling(text)) return ParsedReal{0.0, false};
  std::string_view t = text;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return std::nullopt;
  // from_chars also takes "inf"/"nan" spellings (handled above) and nothing YAML forbids.
  for (char c : t) {
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' ||
          c == 'e' || c == 'E')) {
      return std::nullopt;
    }
  }
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ptr != t.data() + t.size()) return std::nullopt;
  if (r.ec == std::errc::result_out_of_range) return ParsedReal{0.0, false};
  if (r.ec != std::errc()) return std::nullopt;
  return ParsedReal{v, std::isfinite(v)};
}

/// Decimal or 0x-hexadecimal integer; nullopt when not an integer literal, `overflow` set when
/// it is one but does not fit.
std::optional<std::int64_t> parse_integer(const std::string& text, bool& overflow) {
  overflow = false;
  std::string_view t = text;
  bool negative = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    negative = t[0] == '-';
    t.remove_prefix(1);
  }
  int base = 10;
  if (t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) {
    base = 16;
    t.remove_prefix(2);
  }
  if (t.empty()) return std::nullopt;
  for (char c : t) {
    if (!(base == 16 ? std::isxdigit(static_cast<unsigned char>(c))
                     : std::isdigit(static_cast<unsigned char>(c)))) {
      return std::nullopt;
    }
  }
  std::uint64_t magnitude = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), magnitude, base);
  const std::uint64_t limit =
      static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) + (negative ? 1 : 0);
  if (r.ec == std::errc::result_out_of_range || magnitude > limit) {
    overflow = true;
    return std::nullopt;
  }
  if (negative) {
    return magnitude == limit ? std::numeric_limits<std::int64_t>::min()
                              : -static_cast<std::int64_t>(magnitude);
  }
  return static_cast<std::int64_t>(magnitude);
}

}  // namespace hesa::config::detail
