#include "common/schema.hpp"

#include <stdexcept>

namespace hesa::schema {

namespace {
void check_new_key(const Section& s, const std::string& key) {
  if (s.find_field(key) != nullptr || s.find_section(key) != nullptr) {
    throw std::logic_error("schema: key '" + key + "' declared twice in section '" + s.key() +
                           "'");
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

Field& Section::integer(std::string key, std::int64_t& target, std::int64_t min,
                        std::int64_t max, std::string description,
                        std::optional<std::int64_t> default_value) {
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

Field& Section::choice(std::string key, std::size_t& target, std::vector<std::string> choices,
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
  f.choice = &target;
  f.default_choice = default_index;
  f.required = !default_index.has_value();
  if (default_index) target = *default_index;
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

}  // namespace hesa::schema
