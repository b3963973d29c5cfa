#include "config/validator.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config/validation_text.hpp"

namespace hesa::config::detail {
namespace {

using schema::Field;
using schema::Section;
using schema::Type;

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

LoadReport validate_and_apply(const YamlNode& tree, const std::string& source,
                              schema::Section& root) {
  LoadReport report;
  Validator validator(source, report);
  validator.root_ = &root;
  validator.section(root, tree, "");
  validator.apply();
  return report;
}

}  // namespace hesa::config::detail
