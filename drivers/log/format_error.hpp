// The one exception type of the data-format readers (formats.md: "every reader rejects a
// malformed file with a message that names the file, the line number, the column and what was
// expected; it never guesses").
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace hesa::log {

class FormatError : public std::runtime_error {
 public:
  /// line and column are 1-based; 0 means "not about one line" (cannot open, empty file) or
  /// "not about one column" (the whole line). column_name is "" when column is 0.
  FormatError(std::string file, std::size_t line, std::size_t column, std::string column_name,
              std::string message);

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  std::size_t column() const noexcept { return column_; }
  const std::string& column_name() const noexcept { return column_name_; }
  /// The bare message (what was found, what was expected); what() adds file, line and column:
  /// "FILE:LINE: column 4 (a1x): 'abc' is not a number; expected a decimal number".
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::size_t column_;
  std::string column_name_;
  std::string message_;
};

}  // namespace hesa::log
