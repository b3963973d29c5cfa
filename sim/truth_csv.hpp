// The generator's truth file (`sim-truth v1`, docs/simulator.md): one row per tick with each
// leg's phase, walking flag, heel strike and hip angles, the walking speed, and each segment's
// orientation; the mountings and the seed as metadata.
#pragma once

#include <array>
#include <cstdio>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "sim/generator.hpp"

namespace hesa::sim {

inline constexpr const char* kTruthMagic = "# hesa sim-truth v1";

/// The header line (column names, comma-separated, no line end).
std::string truth_csv_header();

class TruthCsvWriter {
 public:
  /// Writes the magic, the `# key: value` metadata lines and the header.
  TruthCsvWriter(std::ostream& os, const std::vector<std::pair<std::string, std::string>>& metadata);
  void write(const TruthRow& row);
  /// Throws std::runtime_error when the stream failed.
  void flush();

 private:
  std::ostream& os_;
  std::string buffer_;
};

/// Metadata describing a generator run: scenario, seed, rate, mountings (quaternions w x y z).
std::vector<std::pair<std::string, std::string>> truth_metadata(const Generator& generator,
                                                                std::uint64_t seed);

}  // namespace hesa::sim
