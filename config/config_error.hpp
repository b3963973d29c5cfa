// The one exception of the config loader: what() is the full message, the fields say where.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace hesa::config {

class ConfigError : public std::runtime_error {
 public:
  /// line and column are 1-based; 0 when the problem has no place in the file (e.g. it cannot
  /// be opened). key is the dotted key path ("safety.torque_max_nm"), empty for file-level
  /// problems.
  ConfigError(std::string file, std::size_t line, std::size_t column, std::string key,
              std::string problem);

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  std::size_t column() const noexcept { return column_; }
  const std::string& key() const noexcept { return key_; }
  /// The message without the "file:line:column: key: " prefix.
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  std::size_t line_;
  std::size_t column_;
  std::string key_;
  std::string problem_;
};

}  // namespace hesa::config
