#include "config/yaml_tree.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <cstdio>
#include <sstream>

#include "config/config_error.hpp"
#include "config/loader.hpp"

namespace hesa::config::detail {

namespace {

std::string hex_byte(unsigned char b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(b));
  return buf;
}

/// Length of the valid UTF-8 sequence at text[i], or 0 when it is not valid.
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto b0 = static_cast<unsigned char>(text[i]);
  std::size_t n = 0;
  unsigned min_code = 0;
  unsigned code = 0;
  if (b0 < 0x80) return 1;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
    min_code = 0x80;
    code = b0 & 0x1Fu;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    min_code = 0x800;
    code = b0 & 0x0Fu;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    min_code = 0x10000;
    code = b0 & 0x07u;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(text[i + k]);
    if ((b & 0xC0u) != 0x80u) return 0;
    code = (code << 6) | (b & 0x3Fu);
  }
  if (code < min_code || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return n;
}

/// Size cap, empty file, NUL bytes, invalid UTF-8, control characters.
void check_bytes(std::string_view text, const std::string& source) {
  if (text.size() > kMaxFileBytes) {
    throw ConfigError(source, 0, 0, "",
                      "file is too large (" + std::to_string(text.size()) +
                          " bytes; a device file is at most " + std::to_string(kMaxFileBytes) +
                          " bytes)");
  }
  if (text.empty()) {
    throw ConfigError(source, 0, 0, "", "file is empty (0 bytes); expected a YAML device file");
  }
  std::size_t line = 1;
  std::size_t column = 1;
  std::size_t i = 0;
  bool at_line_start = true;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // a UTF-8 byte order mark
  while (i < text.size()) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b == 0) {
      throw ConfigError(source, line, column, "",
                        "binary file: NUL byte; a device file is UTF-8 text");
    }
    if ((b < 0x20 && b != '\n' && b != '\t' && b != '\r') || b == 0x7F) {
      throw ConfigError(
          source, line, column, "",
          "control character " + hex_byte(b) + " in the text; a device file is plain UTF-8 text");
    }
    const std::size_t n = utf8_length(text, i);
    if (n == 0) {
      throw ConfigError(
          source, line, column, "",
          "invalid UTF-8 (byte " + hex_byte(b) + "); a device file is UTF-8 text, not binary");
    }
    if (b == '\t' && at_line_start) {
      throw ConfigError(source, line, column, "",
                        "tab in the indentation; YAML indents with spaces only");
    }
    if (b != ' ' && b != '\t') at_line_start = false;
    if (b == '\n') {
      ++line;
      column = 1;
      at_line_start = true;
    } else {
      ++column;
    }
    i += n;
  }
}

class TreeBuilder : public YAML::EventHandler {
 public:
  explicit TreeBuilder(const std::string& source) : source_(source) {}

  void OnDocumentStart(const YAML::Mark& mark) override { document_mark_ = mark; }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    check_anchor(mark, anchor);
    YamlNode n = make(mark, YamlNode::Kind::kNull);
    attach(std::move(n));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    fail(mark,
         "YAML aliases (*name) are not allowed: a device file must be plain, every value "
         "written out where it is used");
  }
  void OnAnchor(const YAML::Mark& mark, const std::string& name) override {
    fail(mark, "YAML anchors (&" + shown(name) +
                   ") are not allowed: a device file must be plain, every value written out "
                   "where it is used");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    check_anchor(mark, anchor);
    if (tag != "?" && tag != "!") bad_tag(mark, tag);
    YamlNode n = make(mark, YamlNode::Kind::kScalar);
    n.value = value;
    n.quoted = tag == "!";
    attach(std::move(n));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, YamlNode::Kind::kSequence);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, YamlNode::Kind::kMap);
  }
  void OnMapEnd() override { close(); }

  bool has_root() const noexcept { return has_root_; }
  YamlNode take_root() { return std::move(root_); }

 private:
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& problem) const {
    throw ConfigError(source_, static_cast<std::size_t>(mark.line + 1),
                      static_cast<std::size_t>(mark.column + 1), "", problem);
  }
  void check_anchor(const YAML::Mark& mark, YAML::anchor_t anchor) const {
    if (anchor != YAML::NullAnchor) {
      fail(mark, "YAML anchors (&name) are not allowed: a device file must be plain");
    }
  }
  [[noreturn]] void bad_tag(const YAML::Mark& mark, const std::string& tag) const {
    fail(mark, "explicit YAML tags (" + shown(tag) +
                   ") are not allowed: write the plain value, the schema gives its type");
  }
  YamlNode make(const YAML::Mark& mark, YamlNode::Kind kind) const {
    YamlNode n;
    n.kind = kind;
    n.line = static_cast<std::size_t>(mark.line + 1);
    n.column = static_cast<std::size_t>(mark.column + 1);
    return n;
  }
  void open(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
            YamlNode::Kind kind) {
    check_anchor(mark, anchor);
    if (tag != "?" && tag != "" && tag != "!") bad_tag(mark, tag);
    if (stack_.size() >= kMaxNestingDepth) {
      fail(mark, "nesting deeper than " + std::to_string(kMaxNestingDepth) +
                     " levels; a device file is a few levels of sections");
    }
    stack_.push_back(make(mark, kind));
  }
  void close() {
    YamlNode n = std::move(stack_.back());
    stack_.pop_back();
    attach(std::move(n));
  }
  void attach(YamlNode&& n) {
    if (stack_.empty()) {
      root_ = std::move(n);
      has_root_ = true;
    } else {
      stack_.back().children.push_back(std::move(n));
    }
  }

  const std::string& source_;
  std::vector<YamlNode> stack_;
  YamlNode root_;
  bool has_root_ = false;

 public:
  YAML::Mark document_mark_;
};

}  // namespace

std::string shown(std::string_view text) {
  std::string out;
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (chars == 60) return out + "...";
    const char c = text[i];
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      out += c;
    }
    // Count code points, not UTF-8 continuation bytes.
    if ((static_cast<unsigned char>(c) & 0xC0u) != 0x80u) ++chars;
  }
  return out;
}

YamlNode parse_yaml(std::string_view text, const std::string& source) {
  check_bytes(text, source);
  std::istringstream in{std::string(text)};
  TreeBuilder builder(source);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(builder) || !builder.has_root()) {
      throw ConfigError(source, 0, 0, "",
                        "file is empty (only comments or blank lines); expected a YAML device "
                        "file");
    }
    TreeBuilder second(source);
    if (parser.HandleNextDocument(second)) {
      throw ConfigError(source, static_cast<std::size_t>(second.document_mark_.line + 1),
                        static_cast<std::size_t>(second.document_mark_.column + 1), "",
                        "more than one YAML document (---); a device file is one document");
    }
  } catch (const YAML::Exception& e) {
    const bool has_mark = !e.mark.is_null();
    throw ConfigError(source, has_mark ? static_cast<std::size_t>(e.mark.line + 1) : 0,
                      has_mark ? static_cast<std::size_t>(e.mark.column + 1) : 0, "",
                      "YAML syntax error: " + e.msg);
  }
  return builder.take_root();
}

}  // namespace hesa::config::detail
