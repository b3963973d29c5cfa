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

#include "config/validator.hpp"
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

LoadReport load_string(std::string_view text, const std::string& source_name,
                       schema::Section& root) {
  const detail::YamlNode tree = detail::parse_yaml(text, source_name);
  return detail::validate_and_apply(tree, source_name, root);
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
