#include "common/schema.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace hesa::schema {

namespace {
void check_new_key(const Section& s, const std::string& key) {
  if (s.find_field(key) != nullptr || s.find_section(key) != nullptr) {
    throw std::logic_error("schema: key '" + key + "' declared twice in section '" + s.key() + "'");
  }
}
}  // namespace

Section& Section::section(std::string key, std::string description, bool* present) {
  check_new_key(*this, key);
  sections_.emplace_back(std::move(key), std::move(description));
  sections_.back().present_ = present;
  return sections_.back();
}

Field& Section::real(std::string key, double& target, double min, double max,
                     std::string description, std::optional<double> default_value) {
  check_new_key(*this, key);
  if (!(min < max)) throw std::logic_error("schema: empty range for '" + key + "'");
  Field f;
  f.key = std::move(key);
  f.type = Type::kReal;
  f.description = std::move(description);
  f.min = min;
  f.max = max;
  f.real = &target;
  f.default_number = default_value;
  f.required = !default_value.has_value();
  if (default_value) target = *default_value;
  fields_.push_back(std::move(f));
  return fields_.back();
}

Field& Section::integer(std::string key, std::int64_t& target, std::int64_t min, std::int64_t max,
                        std::string description, std::optional<std::int64_t> default_value) {
  check_new_key(*this, key);
  if (!(min <= max)) throw std::logic_error("schema: empty range for '" + key + "'");
  Field f;
  f.key = std::move(key);
  f.type = Type::kInteger;
  f.description = std::move(description);
  f.min = static_cast<double>(min);
  f.max = static_cast<double>(max);
  f.integer = &target;
  if (default_value) {
    f.default_number = static_cast<double>(*default_value);
    target = *default_value;
  }
  f.required = !default_value.has_value();
  fields_.push_back(std::move(f));
  return fields_.back();
}

Field& Section::boolean(std::string key, bool& target, std::string description,
                        std::optional<bool> default_value) {
  check_new_key(*this, key);
  Field f;
  f.key = std::move(key);
  f.type = Type::kBool;
  f.description = std::move(description);
  f.boolean = &target;
  f.default_bool = default_value;
  f.required = !default_value.has_value();
  if (default_value) target = *default_value;
  fields_.push_back(std::move(f));
  return fields_.back();
}

Field& Section::choice_field(std::string key, ChoiceTarget target, std::vector<std::string> choices,
                             std::string description, std::optional<std::size_t> default_index) {
  check_new_key(*this, key);
  if (choices.empty()) throw std::logic_error("schema: no choices for '" + key + "'");
  if (default_index && *default_index >= choices.size()) {
    throw std::logic_error("schema: default out of choices for '" + key + "'");
  }
  Field f;
  f.key = std::move(key);
  f.type = Type::kChoice;
  f.description = std::move(description);
  f.choices = std::move(choices);
  f.choice = target;
  f.default_choice = default_index;
  f.required = !default_index.has_value();
  if (default_index) *target = *default_index;
  fields_.push_back(std::move(f));
  return fields_.back();
}

Field& Section::string(std::string key, std::string& target, std::string description,
                       std::optional<std::string> default_value) {
  check_new_key(*this, key);
  Field f;
  f.key = std::move(key);
  f.type = Type::kString;
  f.description = std::move(description);
  f.string = &target;
  f.required = !default_value.has_value();
  if (default_value) target = *default_value;
  f.default_string = std::move(default_value);
  fields_.push_back(std::move(f));
  return fields_.back();
}

Field& Section::integer_of(std::string key, std::int64_t& target, std::vector<std::int64_t> allowed,
                           std::string description, std::optional<std::int64_t> default_value) {
  if (allowed.empty()) throw std::logic_error("schema: no allowed values for '" + key + "'");
  std::sort(allowed.begin(), allowed.end());
  if (default_value && std::find(allowed.begin(), allowed.end(), *default_value) == allowed.end()) {
    throw std::logic_error("schema: default not among the allowed values of '" + key + "'");
  }
  Field& f = integer(std::move(key), target, allowed.front(), allowed.back(),
                     std::move(description), default_value);
  f.allowed_integers = std::move(allowed);
  return f;
}

Field& Section::triple(std::string key, Triple& target, double min, double max,
                       std::string description, std::optional<Triple> default_value) {
  check_new_key(*this, key);
  if (!(min < max)) throw std::logic_error("schema: empty range for '" + key + "'");
  if (default_value) {
    for (double v : *default_value) {
      if (!(v >= min && v <= max)) {
        throw std::logic_error("schema: default out of range for '" + key + "'");
      }
    }
  }
  Field f;
  f.key = std::move(key);
  f.type = Type::kTriple;
  f.description = std::move(description);
  f.min = min;
  f.max = max;
  f.triple = &target;
  f.default_triple = default_value;
  f.required = !default_value.has_value();
  if (default_value) target = *default_value;
  fields_.push_back(std::move(f));
  return fields_.back();
}

Field& Section::safety_real(std::string key, double& target, double min, double max,
                            std::string description) {
  Field& f = real(std::move(key), target, min, max, std::move(description), std::nullopt);
  f.safety = true;
  f.required = true;
  return f;
}

void Section::require_less(std::string lower_key, std::string upper_key) {
  if (find_field(lower_key) == nullptr || find_field(upper_key) == nullptr) {
    throw std::logic_error("schema: ordering names unknown keys in section '" + key_ + "'");
  }
  orderings_.push_back({std::move(lower_key), std::move(upper_key)});
}

const Field* Section::find_field(const std::string& key) const noexcept {
  for (const auto& f : fields_) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

const Section* Section::find_section(const std::string& key) const noexcept {
  for (const auto& s : sections_) {
    if (s.key() == key) return &s;
  }
  return nullptr;
}

namespace {
bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}
}  // namespace

std::string unit_of(std::string_view key) {
  // Longest suffixes first: "_nm_s" before "_s", "_m_s2" before "_s2".
  static constexpr std::pair<std::string_view, std::string_view> kUnits[] = {
      {"_nm_s", "Nm/s"}, {"_deg_s", "deg/s"}, {"_rad_s", "rad/s"}, {"_m_s2", "m/s^2"},
      {"_m_s", "m/s"},   {"_nm", "Nm"},       {"_deg", "deg"},     {"_rad", "rad"},
      {"_ms", "ms"},     {"_ns", "ns"},       {"_hz", "Hz"},       {"_kg", "kg"},
      {"_dps", "deg/s"}, {"_bps", "bit/s"},   {"_ticks", "ticks"}, {"_c", "degC"},
      {"_g", "g"},       {"_m", "m"},         {"_s", "s"},
  };
  for (const auto& [suffix, unit] : kUnits) {
    if (ends_with(key, suffix)) return std::string(unit);
  }
  return {};
}

std::string format_number(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

std::string format_triple(const Triple& t) {
  std::string s;
  s.append("[").append(format_number(t[0]));
  s.append(", ").append(format_number(t[1]));
  s.append(", ").append(format_number(t[2]));
  s.append("]");
  return s;
}

namespace {
std::string format_integer(double value) { return std::to_string(static_cast<long long>(value)); }
}  // namespace

std::string type_name(const Field& f) {
  switch (f.type) {
    case Type::kReal:
      return "real";
    case Type::kInteger:
      return "integer";
    case Type::kBool:
      return "bool";
    case Type::kChoice:
      return "choice";
    case Type::kString:
      return "string";
    case Type::kTriple:
      return "triple of reals";
  }
  return "?";
}

std::string allowed_text(const Field& f) {
  const std::string unit = unit_of(f.key);
  const std::string unit_suffix = unit.empty() ? "" : " " + unit;
  switch (f.type) {
    case Type::kReal:
      return "real in [" + format_number(f.min) + ", " + format_number(f.max) + "]" + unit_suffix;
    case Type::kInteger: {
      if (!f.allowed_integers.empty()) {
        std::string s = "one of {";
        for (std::size_t i = 0; i < f.allowed_integers.size(); ++i) {
          s += (i ? ", " : "") + std::to_string(f.allowed_integers[i]);
        }
        return s + "}" + unit_suffix;
      }
      return "integer in [" + format_integer(f.min) + ", " + format_integer(f.max) + "]" +
             unit_suffix;
    }
    case Type::kBool:
      return "true or false";
    case Type::kChoice: {
      std::string s = "one of {";
      for (std::size_t i = 0; i < f.choices.size(); ++i) s += (i ? ", " : "") + f.choices[i];
      return s + "}";
    }
    case Type::kString:
      return "a non-empty string";
    case Type::kTriple:
      return "[x, y, z], each a real in [" + format_number(f.min) + ", " + format_number(f.max) +
             "]" + unit_suffix;
  }
  return "?";
}

std::string default_text(const Field& f) {
  switch (f.type) {
    case Type::kReal:
      return f.default_number ? format_number(*f.default_number) : std::string();
    case Type::kInteger:
      return f.default_number ? format_integer(*f.default_number) : std::string();
    case Type::kBool:
      return f.default_bool ? (*f.default_bool ? "true" : "false") : "";
    case Type::kChoice:
      return f.default_choice ? f.choices[*f.default_choice] : std::string();
    case Type::kString:
      return f.default_string ? *f.default_string : std::string();
    case Type::kTriple:
      if (!f.default_triple) return {};
      return format_triple(*f.default_triple);
  }
  return {};
}

}  // namespace hesa::schema
