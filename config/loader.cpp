#include "config/loader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>

#include "config/yaml_tree.hpp"

namespace hesa::config {

namespace {
std::string format_what(const std::string& file, std::size_t line, std::size_t column,
                        const std::string& key, const std::string& problem) {
  std::string what;
  what.append(file);
  if (line > 0) {
    what.append(":").append(std::to_string(line));
    what.append(":").append(std::to_string(column));
  }
  what.append(": ");
  if (!key.empty()) what.append(key).append(": ");
  what.append(problem);
  return what;
}
}  // namespace

ConfigError::ConfigError(std::string file, std::size_t line, std::size_t column, std::string key,
                         std::string problem)
    : std::runtime_error(format_what(file, line, column, key, problem)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

namespace {

using detail::shown;
using detail::YamlNode;
using schema::Field;
using schema::Section;
using schema::Type;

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

/// A YAML core-schema decimal real. nullopt when the text is not a number at all.
struct ParsedReal {
  double value = 0.0;
  bool finite = true;
};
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

class Validator {
 public:
  Validator(const std::string& source, LoadReport& report) : source_(source), report_(report) {}

  void section(const Section& s, const YamlNode& map, const std::string& path) {
    if (map.kind != YamlNode::Kind::kMap) {
      fail(map, path,
           (path.empty() ? std::string("the top level must be a map of sections")
                         : "expected a section (a map of keys)") +
               ", found " + describe_found(map));
    }
    if (map.children.size() % 2 != 0) fail(map, path, "a key without a value");
    std::map<std::string, std::size_t> seen;  // key -> line
    std::map<std::string, double> reals;      // for orderings
    std::map<std::string, const YamlNode*> real_nodes;
    for (const auto& f : s.fields()) {
      if (!f.check_first) continue;
      const YamlNode* given = nullptr;
      YamlNode null_at_key;
      for (std::size_t i = 0; i + 1 < map.children.size(); i += 2) {
        const YamlNode& k = map.children[i];
        if (k.kind == YamlNode::Kind::kScalar && k.value == f.key) {
          given = &map.children[i + 1];
          if (given->kind == YamlNode::Kind::kNull) {
            null_at_key.line = k.line;
            null_at_key.column = k.column;
            given = &null_at_key;
          }
          break;
        }
      }
      if (given == nullptr && f.required) missing(f, map, join(path, f.key));
      if (given != nullptr) {
        LoadReport ignored;
        Validator first(source_, ignored);
        first.root_ = root_;
        std::map<std::string, double> r;
        std::map<std::string, const YamlNode*> n;
        first.field(f, *given, join(path, f.key), r, n);
      }
    }
    for (std::size_t i = 0; i + 1 < map.children.size(); i += 2) {
      const YamlNode& k = map.children[i];
      const YamlNode& value = map.children[i + 1];
      // yaml-cpp places an empty value at the next token; name the key's place instead.
      YamlNode null_at_key;
      if (value.kind == YamlNode::Kind::kNull) {
        null_at_key.line = k.line;
        null_at_key.column = k.column;
      }
      const YamlNode& v = value.kind == YamlNode::Kind::kNull ? null_at_key : value;
      if (k.kind != YamlNode::Kind::kScalar) {
        fail(k, path, "a key must be a plain word, found " + describe_found(k));
      }
      const std::string key_path = join(path, k.value);
      if (k.value == "<<" && !k.quoted) {
        fail(k, key_path,
             "YAML merge keys (<<) are not allowed: a device file must be plain, every key "
             "written out");
      }
      if (const auto it = seen.find(k.value); it != seen.end()) {
        fail(k, key_path,
             "duplicate key (first given on line " + std::to_string(it->second) +
                 "); give each key once");
      }
      seen.emplace(k.value, k.line);
      if (const Field* f = s.find_field(k.value)) {
        field(*f, v, key_path, reals, real_nodes);
      } else if (const Section* sub = s.find_section(k.value)) {
        section(*sub, v, key_path);
        if (bool* present = sub->present_target()) {
          writes_.push_back([present] { *present = true; });
        }
      } else {
        unknown_key(s, k, key_path);
      }
    }
    for (const auto& f : s.fields()) {
      if (seen.count(f.key)) continue;
      const std::string key_path = join(path, f.key);
      if (f.required) missing(f, map, key_path);
      if (f.type == Type::kReal && f.default_number) reals[f.key] = *f.default_number;
      write_default(f);
    }
    for (const auto& sub : s.sections()) {
      if (seen.count(sub.key())) continue;
      // A section may be left out when nothing in it is required: its keys take their defaults.
      if (!sub.optional() && has_required(sub)) {
        fail(map, join(path, sub.key()),
             "missing required section; add '" + sub.key() + ":' with its keys (" +
                 sub.description() + ")");
      }
      absent_section(sub);
    }
    for (const auto& o : s.orderings()) {
      const auto lo = reals.find(o.lower_key);
      const auto hi = reals.find(o.upper_key);
      if (lo == reals.end() || hi == reals.end()) continue;
      if (lo->second < hi->second) continue;
      const auto lo_node = real_nodes.find(o.lower_key);
      const auto hi_node = real_nodes.find(o.upper_key);
      const YamlNode& where = lo_node != real_nodes.end()   ? *lo_node->second
                              : hi_node != real_nodes.end() ? *hi_node->second
                                                            : map;
      fail(where, join(path, o.lower_key),
           "value " + schema::format_number(lo->second) + " must be less than " +
               join(path, o.upper_key) + " = " + schema::format_number(hi->second) +
               " (min >= max); make " + o.lower_key + " < " + o.upper_key);
    }
  }

  void apply() {
    for (auto& w : writes_) w();
  }

 private:
  [[noreturn]] void fail(const YamlNode& at, const std::string& key_path,
                         const std::string& problem) const {
    throw ConfigError(source_, at.line, at.column, key_path, problem);
  }

  [[noreturn]] void missing(const Field& f, const YamlNode& map,
                            const std::string& key_path) const {
    fail(map, key_path,
         std::string("missing required key") +
             (f.safety ? " (a safety key, SAFETY.md: no default)" : "") + "; add '" + f.key +
             ": <value>' with " + schema::allowed_text(f) + " (" + f.description + ")");
  }

  void unknown_key(const Section& s, const YamlNode& k, const std::string& key_path) const {
    std::vector<std::string> names;
    for (const auto& f : s.fields()) names.push_back(f.key);
    for (const auto& sub : s.sections()) names.push_back(sub.key());
    std::string hint;
    if (const auto near = nearest(k.value, names)) {
      hint = "; did you mean '" + *near + "'?";
    } else if (!k.value.empty()) {
      std::vector<std::string> elsewhere;
      find_key_paths(*root_, "", k.value, elsewhere);
      if (!elsewhere.empty()) {
        hint = "; that key belongs at '" + elsewhere.front() + "'";
      } else {
        hint = "; known keys here: ";
        for (std::size_t i = 0; i < names.size(); ++i) hint += (i ? ", " : "") + names[i];
        if (names.empty()) hint += "(none)";
      }
    }
    fail(k, key_path, "unknown key" + hint + " (see `hesa config schema`)");
  }

  void count(const Field& f) {
    ++report_.keys;
    if (f.safety) ++report_.safety_keys;
  }

  [[noreturn]] void wrong_type(const Field& f, const YamlNode& v, const std::string& key_path,
                               const std::string& expected) const {
    fail(v, key_path,
         "expected " + expected + ", found " + describe_found(v) +
             "; allowed: " + schema::allowed_text(f));
  }

  const YamlNode& scalar(const Field& f, const YamlNode& v, const std::string& key_path,
                         const std::string& expected) const {
    if (v.kind != YamlNode::Kind::kScalar) wrong_type(f, v, key_path, expected);
    return v;
  }

  double real_value(const Field& f, const YamlNode& v, const std::string& key_path) const {
    scalar(f, v, key_path, "a real number");
    if (v.quoted) wrong_type(f, v, key_path, "a number (unquoted)");
    const auto parsed = parse_real(v.value);
    if (!parsed) wrong_type(f, v, key_path, "a real number");
    if (!parsed->finite) {
      fail(v, key_path,
           "non-finite value '" + shown(v.value) +
               "' (NaN and infinities are refused); allowed: " + schema::allowed_text(f));
    }
    if (!(parsed->value >= f.min && parsed->value <= f.max)) {
      fail(v, key_path,
           "value " + shown(v.value) + " is out of range; allowed: " + schema::allowed_text(f));
    }
    return parsed->value;
  }

  void field(const Field& f, const YamlNode& v, const std::string& key_path,
             std::map<std::string, double>& reals,
             std::map<std::string, const YamlNode*>& real_nodes) {
    count(f);
    switch (f.type) {
      case Type::kReal: {
        const double x = real_value(f, v, key_path);
        reals[f.key] = x;
        real_nodes[f.key] = &v;
        writes_.push_back([t = f.real, x] { *t = x; });
        return;
      }
      case Type::kInteger: {
        scalar(f, v, key_path, "an integer");
        if (v.quoted) wrong_type(f, v, key_path, "an integer (unquoted)");
        bool overflow = false;
        const auto x = parse_integer(v.value, overflow);
        if (overflow) {
          fail(v, key_path,
               "value " + shown(v.value) + " is out of range; allowed: " + schema::allowed_text(f));
        }
        if (!x) {
          const auto as_real = parse_real(v.value);
          if (as_real && !as_real->finite) {
            fail(v, key_path,
                 "non-finite value '" + shown(v.value) +
                     "' (NaN and infinities are refused); allowed: " + schema::allowed_text(f));
          }
          wrong_type(f, v, key_path,
                     as_real ? "an integer (no fraction or exponent)" : "an integer");
        }
        const bool ok = f.allowed_integers.empty()
                            ? (static_cast<double>(*x) >= f.min && static_cast<double>(*x) <= f.max)
                            : std::find(f.allowed_integers.begin(), f.allowed_integers.end(), *x) !=
                                  f.allowed_integers.end();
        if (!ok) {
          fail(v, key_path,
               "value " + shown(v.value) +
                   (f.allowed_integers.empty() ? " is out of range" : " is not allowed") +
                   "; allowed: " + schema::allowed_text(f));
        }
        writes_.push_back([t = f.integer, y = *x] { *t = y; });
        return;
      }
      case Type::kBool: {
        scalar(f, v, key_path, "true or false");
        if (v.quoted || (v.value != "true" && v.value != "false")) {
          wrong_type(f, v, key_path,
                     "true or false (YAML 1.1 spellings such as yes/no/on/off/True are refused)");
        }
        writes_.push_back([t = f.boolean, b = v.value == "true"] { *t = b; });
        return;
      }
      case Type::kChoice: {
        scalar(f, v, key_path, "one of the choices");
        const auto it = std::find(f.choices.begin(), f.choices.end(), v.value);
        if (it == f.choices.end()) {
          std::string hint;
          if (const auto near = nearest(v.value, f.choices))
            hint = "; did you mean '" + *near + "'?";
          fail(v, key_path,
               "value '" + shown(v.value) +
                   "' is not allowed; allowed: " + schema::allowed_text(f) + hint);
        }
        writes_.push_back(
            [t = f.choice, i = static_cast<std::size_t>(it - f.choices.begin())] { *t = i; });
        return;
      }
      case Type::kString: {
        scalar(f, v, key_path, "a string");
        if (v.value.empty()) {
          fail(v, key_path, "empty string; allowed: " + schema::allowed_text(f));
        }
        writes_.push_back([t = f.string, s = v.value] { *t = s; });
        return;
      }
      case Type::kTriple: {
        if (v.kind != YamlNode::Kind::kSequence) wrong_type(f, v, key_path, "a sequence [x, y, z]");
        if (v.children.size() != 3) {
          fail(v, key_path,
               "expected 3 values [x, y, z], found " + std::to_string(v.children.size()) +
                   "; allowed: " + schema::allowed_text(f));
        }
        schema::Triple t{};
        for (std::size_t i = 0; i < 3; ++i) {
          t[i] = real_value(f, v.children[i], key_path + "[" + std::to_string(i) + "]");
        }
        writes_.push_back([target = f.triple, t] { *target = t; });
        return;
      }
    }
  }

  void write_default(const Field& f) {
    switch (f.type) {
      case Type::kReal:
        writes_.push_back([t = f.real, d = *f.default_number] { *t = d; });
        return;
      case Type::kInteger:
        writes_.push_back(
            [t = f.integer, d = static_cast<std::int64_t>(*f.default_number)] { *t = d; });
        return;
      case Type::kBool:
        writes_.push_back([t = f.boolean, d = *f.default_bool] { *t = d; });
        return;
      case Type::kChoice:
        writes_.push_back([t = f.choice, d = *f.default_choice] { *t = d; });
        return;
      case Type::kString:
        writes_.push_back([t = f.string, d = *f.default_string] { *t = d; });
        return;
      case Type::kTriple:
        writes_.push_back([t = f.triple, d = *f.default_triple] { *t = d; });
        return;
    }
  }

  static bool has_required(const Section& s) {
    for (const auto& f : s.fields()) {
      if (f.required) return true;
    }
    for (const auto& sub : s.sections()) {
      if (!sub.optional() && has_required(sub)) return true;
    }
    return false;
  }

  /// An optional section the file does not have: present = false, its keys back to defaults
  /// (required keys keep whatever they had: nothing may read them while present is false).
  void absent_section(const Section& s) {
    if (bool* present = s.present_target()) writes_.push_back([present] { *present = false; });
    for (const auto& f : s.fields()) {
      if (!f.required) write_default(f);
    }
    for (const auto& sub : s.sections()) absent_section(sub);
  }

 public:
  const Section* root_ = nullptr;

 private:
  const std::string& source_;
  LoadReport& report_;
  std::vector<std::function<void()>> writes_;
};

}  // namespace

LoadReport load_string(std::string_view text, const std::string& source_name,
                       schema::Section& root) {
  const YamlNode tree = detail::parse_yaml(text, source_name);
  LoadReport report;
  Validator validator(source_name, report);
  validator.root_ = &root;
  validator.section(root, tree, "");
  validator.apply();
  return report;
}

LoadReport load_file(const std::string& path, schema::Section& root) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError(path, 0, 0, "",
                      "not a regular file (a directory or a device?); give the path of a YAML "
                      "device file (e.g. config/hesa.yaml)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path, 0, 0, "",
                      std::string("cannot open the device file: ") +
                          (err != 0 ? std::strerror(err) : "unknown error") +
                          "; give the path of a YAML device file (e.g. config/hesa.yaml)");
  }
  // Read at most one byte more than the cap: a huge file is refused without reading it all.
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) {
    throw ConfigError(path, 0, 0, "", "read error; is it a regular file?");
  }
  if (text.size() > kMaxFileBytes) {
    throw ConfigError(path, 0, 0, "",
                      "file is too large (more than " + std::to_string(kMaxFileBytes) +
                          " bytes); a device file is a few kilobytes");
  }
  return load_string(text, path, root);
}

}  // namespace hesa::config
