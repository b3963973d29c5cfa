// Where tests and benchmarks find the reference recordings of ../shared/data (README.md of
// that folder). One setting: $HESA_DATA_DIR, else the compile definition HESA_DEFAULT_DATA_DIR
// (<repo>/../shared/data, set by hesa_test and hesa_bench). Header-only, no test framework:
// a missing file throws MissingDataFile, which GoogleTest reports as a failed test with the
// message, and a benchmark reports through state.SkipWithError.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hesa::test {

class MissingDataFile : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The reference-data folder: $HESA_DATA_DIR when set and non-empty, else the build default.
inline std::string data_dir() {
  if (const char* env = std::getenv("HESA_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
#ifdef HESA_DEFAULT_DATA_DIR
  return HESA_DEFAULT_DATA_DIR;
#else
  return "../shared/data";
#endif
}

/// Where a reference file comes from (../shared/data/README.md), for the message.
inline std::string data_file_origin(std::string_view relpath) {
  if (relpath.starts_with("broad/")) {
    return "the BROAD dataset (Berlin Robust Orientation Estimation Assessment Dataset, "
           "Laidig, Caruso, Cereatti, Seel, Data 6(7):72, 2021, CC-BY-4.0), converted to "
           "imu-csv v1 and the truth layout";
  }
  if (relpath.starts_with("walking/")) {
    return "TUM-Aries-Lab/adaptive-oscillators data/walk_4 (MIT licence), converted to "
           "raw-log v1 with units si";
  }
  return "the project's reference data set";
}

/// Full path of a reference file (relpath below the data folder, e.g.
/// "walking/tum_walk4.raw.csv"). Throws MissingDataFile naming the file, the folder setting and
/// the file's source when it is not there.
inline std::string require_data_file(std::string_view relpath) {
  const std::string dir = data_dir();
  const std::filesystem::path full = std::filesystem::path(dir) / std::string(relpath);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(full, ec)) {
    const char* env = std::getenv("HESA_DATA_DIR");
    throw MissingDataFile(
        "missing reference data file " + full.string() + " (data folder " + dir +
        (env != nullptr && *env != '\0' ? ", from $HESA_DATA_DIR" : ", the build default") +
        "). It comes from " + data_file_origin(relpath) +
        "; see ../shared/data/README.md, and point $HESA_DATA_DIR at the folder that holds "
        "broad/ and walking/.");
  }
  return full.string();
}

}  // namespace hesa::test
