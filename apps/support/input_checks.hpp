// Start-up checks of what a shell is given besides the device file: does a recorded raw log
// fit the device file (devices, chip count, sample rate; SAFETY.md S23: a dual-chip device file
// refuses a single-chip stream), and was a recording made with this device file (its
// `config_id` metadata, needed before a tick log can reproduce it). Each refuses with a message
// that names the mismatch and what to use instead.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "drivers/log/text_io.hpp"

namespace hesa {

/// A stable identity of the loaded values of a device file (every key, comments and layout
/// ignored): 16 hex digits, the FNV-1a 64 hash of its canonical YAML (config::to_yaml).
std::string config_identity(const HesaConfig& config);

/// The metadata a recording made with `config` carries: `config_id` and, when set,
/// `engineering_override` (S37: the override is logged with every recording).
std::vector<std::pair<std::string, std::string>> recording_metadata(const HesaConfig& config);

/// What the first rows of a raw log show per device.
struct LogDeviceSummary {
  std::size_t rows = 0;
  std::size_t single_chip_rows = 0;  ///< rows without chip 2
  double median_interval_s = 0.0;    ///< between consecutive rows of the device; 0 if < 2 rows
};

/// Reads at most the first `max_seconds` of log time of the raw log at `raw_path`. Throws
/// log::FormatError on a malformed row.
std::array<LogDeviceSummary, kDeviceCount> summarise_raw_log(const std::string& raw_path,
                                                             double max_seconds = 10.0);

/// Refuses (std::runtime_error) when the raw log does not fit the device file: a device of the
/// file with no rows, a dual-chip device with single-chip rows (or the reverse), samples slower
/// than the control rate (more than 10 % below it). The message names the log's and the file's
/// chip counts and rates and the device file to use. `notes` receives a line for a device of the
/// log the file does not have (its rows are ignored).
void check_log_fits_config(const HesaConfig& config, const std::string& config_path,
                           const std::string& raw_path, std::string* notes = nullptr);

/// A tick log reproduces a recording only with the device file it was made with: refuses
/// (std::runtime_error) when the raw log's `config_id` metadata differs from
/// config_identity(config); a recording without one (made before the key existed) gives a note.
void check_recording_config(const HesaConfig& config, const std::string& config_path,
                            const log::Metadata& raw_metadata, const std::string& raw_path,
                            std::string* notes);

}  // namespace hesa
