#include "config/schema_doc.hpp"

#include <algorithm>
#include <functional>

namespace hesa::config {

namespace {

using schema::Field;
using schema::Section;
using schema::Type;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

void for_each_field(const Section& s, const std::string& path,
                    const std::function<void(const std::string&, const Field&)>& fn) {
  for (const auto& f : s.fields()) fn(join(path, f.key), f);
  for (const auto& sub : s.sections()) for_each_field(sub, join(path, sub.key()), fn);
}

std::string default_or_required(const Field& f) {
  return f.required ? "REQUIRED" : schema::default_text(f);
}

std::string unit_or_dash(const Field& f) {
  const std::string u = schema::unit_of(f.key);
  return u.empty() ? "-" : u;
}

/// Markdown table cells must not contain a bare '|'.
std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

void markdown_section(const Section& s, const std::string& path, std::string& out) {
  if (!s.fields().empty()) {
    out += "### `" + (path.empty() ? std::string("(top level)") : path) + "`\n\n";
    if (!s.description().empty()) {
      out +=
          s.description() + (s.optional() ? ". Optional section." : ". Required section.") + "\n\n";
    }
    out += "| key | type | unit | allowed | default | description |\n";
    out += "|---|---|---|---|---|---|\n";
    for (const auto& f : s.fields()) {
      out +=
          "| `" + f.key + "` | " + schema::type_name(f) + " | " + unit_or_dash(f) + " | " +
          cell(schema::allowed_text(f)) + " | " +
          (f.required ? std::string("**REQUIRED**") : "`" + cell(schema::default_text(f)) + "`") +
          " | " + cell(f.description) + (f.safety ? " (safety key)" : "") + " |\n";
    }
    for (const auto& o : s.orderings()) {
      out += "\nConstraint: `" + o.lower_key + "` < `" + o.upper_key + "`.\n";
    }
    out += "\n";
  } else if (!path.empty()) {
    out += "### `" + path + "`\n\n" + s.description() + "." +
           (s.optional() ? " Optional section." : " Required section.") + "\n\n";
  }
  for (const auto& sub : s.sections()) markdown_section(sub, join(path, sub.key()), out);
}

std::string yaml_value(const Field& f) {
  switch (f.type) {
    case Type::kReal: {
      std::string s = schema::format_number(*f.real);
      // Keep reals recognisable as reals; 12 and 12.0 load the same.
      if (s.find_first_of(".e") == std::string::npos) s += ".0";
      return s;
    }
    case Type::kInteger:
      return std::to_string(*f.integer);
    case Type::kBool:
      return *f.boolean ? "true" : "false";
    case Type::kChoice:
      return f.choices.at(*f.choice);
    case Type::kString: {
      std::string q = "\"";
      for (char c : *f.string) {
        if (c == '"' || c == '\\') q += '\\';
        q += c;
      }
      return q + "\"";
    }
    case Type::kTriple:
      return schema::format_triple(*f.triple);
  }
  return {};
}

void yaml_section(const Section& s, std::size_t indent, std::string& out) {
  const std::string pad(indent, ' ');
  for (const auto& f : s.fields()) {
    out += pad + f.key + ": " + yaml_value(f) + "\n";
  }
  for (const auto& sub : s.sections()) {
    if (sub.present_target() != nullptr && !*sub.present_target()) continue;
    std::string body;
    yaml_section(sub, indent + 2, body);
    out += pad + sub.key() + (body.empty() ? ": {}\n" : ":\n" + body);
  }
}

void skeleton_section(const Section& s, std::size_t indent, std::string& out) {
  const std::string pad(indent, ' ');
  for (const auto& f : s.fields()) {
    std::string line = pad + f.key + ":";
    if (!f.required) line += " " + schema::default_text(f);
    if (line.size() < 40) line += std::string(40 - line.size(), ' ');
    line += "  # ";
    if (f.required) line += "REQUIRED, " + schema::allowed_text(f) + ": ";
    out += line + f.description + "\n";
  }
  for (const auto& sub : s.sections()) {
    out += pad + sub.key() + ":" +
           std::string(indent + sub.key().size() + 1 < 40 ? 40 - indent - sub.key().size() - 1 : 0,
                       ' ') +
           "  # " + sub.description() + (sub.optional() ? " (optional)" : "") + "\n";
    skeleton_section(sub, indent + 2, out);
  }
}

}  // namespace

std::string schema_yaml_skeleton(const Section& root) {
  std::string out;
  skeleton_section(root, 0, out);
  return out;
}

std::string schema_text(const Section& root) {
  struct Row {
    std::string path, type, unit, allowed, def, description;
  };
  std::vector<Row> rows;
  for_each_field(root, "", [&](const std::string& path, const Field& f) {
    rows.push_back({path, schema::type_name(f), unit_or_dash(f), schema::allowed_text(f),
                    default_or_required(f), f.description + (f.safety ? " [safety]" : "")});
  });
  std::size_t w_path = 3, w_type = 4, w_unit = 4, w_allowed = 7, w_def = 7;
  for (const auto& r : rows) {
    w_path = std::max(w_path, r.path.size());
    w_type = std::max(w_type, r.type.size());
    w_unit = std::max(w_unit, r.unit.size());
    w_allowed = std::max(w_allowed, r.allowed.size());
    w_def = std::max(w_def, r.def.size());
  }
  auto padded = [](const std::string& s, std::size_t w) {
    return s + std::string(w - std::min(w, s.size()) + 2, ' ');
  };
  std::string out = padded("key", w_path) + padded("type", w_type) + padded("unit", w_unit) +
                    padded("allowed", w_allowed) + padded("default", w_def) + "description\n";
  for (const auto& r : rows) {
    out += padded(r.path, w_path) + padded(r.type, w_type) + padded(r.unit, w_unit) +
           padded(r.allowed, w_allowed) + padded(r.def, w_def) + r.description + "\n";
  }
  return out;
}

std::string schema_markdown(const Section& root) {
  std::string out;
  out += "| | count |\n|---|---|\n";
  out += "| keys | " + std::to_string(count_keys(root)) + " |\n";
  out += "| safety keys (all REQUIRED) | " + std::to_string(count_safety_keys(root)) + " |\n\n";
  markdown_section(root, "", out);
  return out;
}

std::string to_yaml(const Section& root) {
  std::string out;
  yaml_section(root, 0, out);
  return out;
}

std::size_t count_keys(const Section& root) {
  std::size_t n = 0;
  for_each_field(root, "", [&](const std::string&, const Field&) { ++n; });
  return n;
}

std::size_t count_safety_keys(const Section& root) {
  std::size_t n = 0;
  for_each_field(root, "", [&](const std::string&, const Field& f) { n += f.safety ? 1 : 0; });
  return n;
}

}  // namespace hesa::config
