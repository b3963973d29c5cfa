// Where a key is written in a device file, for checks made after loading (cross-checks between
// sections, SAFETY.md S37) that want to name the line as the loader's own messages do.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace hesa::config {

struct KeyPosition {
  std::size_t line = 0;    ///< 1-based; 0: not found
  std::size_t column = 0;  ///< 1-based
};

/// Where the dotted key ("safety.torque_max_nm") is written in the YAML file at `path`; line 0
/// when the file cannot be read or parsed or does not contain the key.
KeyPosition key_position(const std::string& path, std::string_view dotted_key);

}  // namespace hesa::config
