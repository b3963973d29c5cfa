// The config schema: one field list per struct, bound to the struct's members. Modules describe
// their own config structs here (pure: no YAML); config/ loads a YAML file against the tree,
// docs/config.md and `hesa config schema` are generated from the same tree, so they cannot
// drift apart (CONVENTIONS.md, "Config").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace hesa::schema {

/// kTriple: three reals given as a YAML sequence `[x, y, z]`, each in [min, max].
enum class Type : std::uint8_t { kReal, kInteger, kBool, kChoice, kString, kTriple };

using Triple = std::array<double, 3>;

/// Where a choice is stored: an enum whose values are the indices of its choices (the schema
/// holds the names, the enum the values), or a plain std::size_t. `*target = i` stores choice
/// i; `std::size_t(*target)` reads the stored choice back.
class ChoiceTarget {
 public:
  class Ref {
   public:
    Ref& operator=(std::size_t i) {
      target_->set_(target_->object_, i);
      return *this;
    }
    operator std::size_t() const { return target_->get_(target_->object_); }

   private:
    friend class ChoiceTarget;
    explicit Ref(const ChoiceTarget* target) : target_(target) {}
    const ChoiceTarget* target_;
  };

  ChoiceTarget() = default;
  template <class T>
  requires(std::is_enum_v<T> ||
           std::is_same_v<T, std::size_t>) explicit ChoiceTarget(T& target) noexcept
      : object_(&target),
        set_([](void* o, std::size_t i) { *static_cast<T*>(o) = static_cast<T>(i); }),
        get_([](const void* o) { return static_cast<std::size_t>(*static_cast<const T*>(o)); }) {}

  Ref operator*() const noexcept { return Ref(this); }
  explicit operator bool() const noexcept { return object_ != nullptr; }

 private:
  void* object_ = nullptr;
  void (*set_)(void*, std::size_t) = nullptr;
  std::size_t (*get_)(const void*) = nullptr;
};

struct Field {
  std::string key;
  Type type = Type::kReal;
  std::string description;  ///< one line
  bool required = false;    ///< safety keys: required, never default-filled (SAFETY.md)
  bool safety = false;      ///< named in SAFETY.md
  /// Validated before every other key of its section (a format version: a file written for
  /// another version is refused for that, not for the keys that version changed).
  bool check_first = false;
  double min = 0.0;                            ///< inclusive, kReal and kInteger
  double max = 0.0;                            ///< inclusive
  std::vector<std::string> choices;            ///< kChoice
  std::vector<std::int64_t> allowed_integers;  ///< kInteger: when not empty, the only values
  // Exactly one target is set, matching type.
  double* real = nullptr;
  std::int64_t* integer = nullptr;
  bool* boolean = nullptr;
  ChoiceTarget choice;  ///< stores the index into choices
  std::string* string = nullptr;
  Triple* triple = nullptr;
  // Default as text (documentation) plus the typed default, applied when the key is absent.
  std::optional<double> default_number;
  std::optional<bool> default_bool;
  std::optional<std::size_t> default_choice;
  std::optional<std::string> default_string;
  std::optional<Triple> default_triple;
};

/// A pair of keys in the same section whose values must satisfy first < second.
struct Ordering {
  std::string lower_key;
  std::string upper_key;
};

class Section {
 public:
  Section() = default;
  Section(std::string key, std::string description)
      : key_(std::move(key)), description_(std::move(description)) {}

  /// A nested section. `present`, when given, makes it optional: it receives whether the file
  /// had the section; when null the section is required.
  Section& section(std::string key, std::string description, bool* present = nullptr);

  /// A real number in [min, max]; without a default it is required.
  Field& real(std::string key, double& target, double min, double max, std::string description,
              std::optional<double> default_value = std::nullopt);
  Field& integer(std::string key, std::int64_t& target, std::int64_t min, std::int64_t max,
                 std::string description, std::optional<std::int64_t> default_value = std::nullopt);
  Field& boolean(std::string key, bool& target, std::string description,
                 std::optional<bool> default_value = std::nullopt);
  /// One of `choices`, stored as its index: in an enum whose values are those indices (the
  /// names here, in the enum's order), or in a std::size_t.
  template <class T>
  requires(std::is_enum_v<T> || std::is_same_v<T, std::size_t>) Field& choice(
      std::string key, T& target, std::vector<std::string> choices, std::string description,
      std::optional<std::type_identity_t<T>> default_value = std::nullopt) {
    std::optional<std::size_t> default_index;
    if (default_value) default_index = static_cast<std::size_t>(*default_value);
    return choice_field(std::move(key), ChoiceTarget(target), std::move(choices),
                        std::move(description), default_index);
  }
  Field& string(std::string key, std::string& target, std::string description,
                std::optional<std::string> default_value = std::nullopt);
  /// An integer that must be one of `allowed` (e.g. a range setting {2, 4, 8, 16}).
  Field& integer_of(std::string key, std::int64_t& target, std::vector<std::int64_t> allowed,
                    std::string description,
                    std::optional<std::int64_t> default_value = std::nullopt);
  /// Three reals, each in [min, max], written `[x, y, z]`.
  Field& triple(std::string key, Triple& target, double min, double max, std::string description,
                std::optional<Triple> default_value = std::nullopt);

  /// A safety key (SAFETY.md): required, no default. Returns the field for chaining.
  Field& safety_real(std::string key, double& target, double min, double max,
                     std::string description);

  /// Requires value(lower_key) < value(upper_key) (both reals in this section).
  void require_less(std::string lower_key, std::string upper_key);

  const std::string& key() const noexcept { return key_; }
  const std::string& description() const noexcept { return description_; }
  bool optional() const noexcept { return present_ != nullptr; }
  bool* present_target() const noexcept { return present_; }
  const std::vector<Field>& fields() const noexcept { return fields_; }
  std::vector<Field>& fields() noexcept { return fields_; }
  const std::vector<Section>& sections() const noexcept { return sections_; }
  std::vector<Section>& sections() noexcept { return sections_; }
  const std::vector<Ordering>& orderings() const noexcept { return orderings_; }

  const Field* find_field(const std::string& key) const noexcept;
  const Section* find_section(const std::string& key) const noexcept;

 private:
  Field& choice_field(std::string key, ChoiceTarget target, std::vector<std::string> choices,
                      std::string description, std::optional<std::size_t> default_index);

  std::string key_;
  std::string description_;
  bool* present_ = nullptr;
  std::vector<Field> fields_;
  std::vector<Section> sections_;  // std::vector: references returned by section() are only
                                   // valid until the next section() call on the same parent.
  std::vector<Ordering> orderings_;
};

/// The unit of a key, parsed from its name suffix (CONVENTIONS.md: every physical quantity
/// carries its unit in its name): "torque_max_nm" -> "Nm", "ramp_time_s" -> "s". Empty for a
/// dimensionless key (a count, a ratio, a choice).
std::string unit_of(std::string_view key);

/// "real", "integer", "bool", "choice", "string", "triple of reals".
std::string type_name(const Field& field);

/// What the field accepts, in words: "real in [0, 60] Nm", "one of {a, b}", "true or false".
std::string allowed_text(const Field& field);

/// The default as YAML text ("4", "true", "vcan0", "[180, 0, 0]"), or "" when required.
std::string default_text(const Field& field);

/// A number as the schema writes it: shortest text that reads back to the same double.
std::string format_number(double value);

/// "[180, 0, 0]".
std::string format_triple(const Triple& triple);

}  // namespace hesa::schema
