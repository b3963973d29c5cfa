#include "drivers/log/format_error.hpp"

#include <utility>

namespace hesa::log {
namespace {

std::string compose(const std::string& file, std::size_t line, std::size_t column,
                    const std::string& column_name, const std::string& message) {
  // Built with append only (GCC 12 gives a false -Wrestrict on `"x" + std::string`).
  std::string s;
  s.append(file);
  if (line > 0) {
    s.push_back(':');
    s.append(std::to_string(line));
  }
  s.append(": ");
  if (column > 0) {
    s.append("column ");
    s.append(std::to_string(column));
    if (!column_name.empty()) {
      s.append(" (");
      s.append(column_name);
      s.push_back(')');
    }
    s.append(": ");
  }
  s.append(message);
  return s;
}

}  // namespace

FormatError::FormatError(std::string file, std::size_t line, std::size_t column,
                         std::string column_name, std::string message)
    : std::runtime_error(compose(file, line, column, column_name, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      column_name_(std::move(column_name)),
      message_(std::move(message)) {}

}  // namespace hesa::log
