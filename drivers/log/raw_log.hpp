// raw-log v1 (formats.md §1): what the yIMU devices produced, one row per device sample.
//
//   # hesa raw-log v1
//   # units: raw                      (raw | si)
//   # accel_range_g: 4                (2|4|8|16; required with units raw)
//   # gyro_range_dps: 500             (250|500|1000|2000; required with units raw)
//   t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2
//
// The reader is strict (docs/log-formats.md lists every rule): any deviation throws
// FormatError naming file, line, column and what was expected. CRLF line ends are refused.
// Columns after temp2 are allowed when the header names them (formats.md: columns may be
// added); their cells are not interpreted (a future per-row checksum column, S32, goes there).
//
// Empty cells: chip 2 (a2x..temp2) all empty for a single-chip device (has_chip2 false), else
// all filled. In si units a temp1/temp2 cell may be empty (other IMU systems report no
// temperature, e.g. tum_walk4): the temperature is then NaN, and the writer writes NaN back as
// an empty cell. In raw units every cell of a present chip is required.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/imu_sample.hpp"
#include "drivers/log/format_error.hpp"
#include "drivers/log/text_io.hpp"

namespace hesa::log {

inline constexpr std::string_view kRawLogMagic = "# hesa raw-log v1";
inline constexpr std::size_t kRawLogColumnCount = 17;
inline constexpr std::array<std::string_view, kRawLogColumnCount> kRawLogColumns = {
    "t_ns",  "device", "seq", "a1x", "a1y", "a1z", "g1x", "g1y",  "g1z",
    "temp1", "a2x",    "a2y", "a2z", "g2x", "g2y", "g2z", "temp2"};

/// The MPU-6050 full-scale ranges formats.md allows.
inline constexpr std::array<int, 4> kAccelRangesG = {2, 4, 8, 16};
inline constexpr std::array<int, 4> kGyroRangesDps = {250, 500, 1000, 2000};

struct RawLogHeader {
  SampleUnits units = SampleUnits::kRaw;
  std::optional<int> accel_range_g;        ///< required for raw units, optional for si
  std::optional<int> gyro_range_dps;       ///< required for raw units, optional for si
  Metadata metadata;                       ///< every `# key: value` line, units and ranges included
  std::vector<std::string> extra_columns;  ///< header columns after temp2 (not interpreted)
};

/// Streaming reader: constant memory, no allocation per row.
class RawLogReader {
 public:
  RawLogReader();
  ~RawLogReader();
  RawLogReader(const RawLogReader&) = delete;
  RawLogReader& operator=(const RawLogReader&) = delete;

  /// Opens and reads the preamble (magic, metadata, header). Throws FormatError.
  const RawLogHeader& open(const std::string& path);
  /// Reads from memory; `text` must outlive the reader. source_name is used in messages.
  const RawLogHeader& open_string(std::string_view text, std::string source_name);

  const RawLogHeader& header() const noexcept { return header_; }

  /// The next row; false at the end of the file. Throws FormatError on a malformed row (the
  /// sample's content is then unspecified). Not rt-safe (file I/O): a tool / replay-thread API.
  bool next(DeviceSample& sample);

  std::size_t line_number() const noexcept;  ///< line of the row last returned
  std::uint64_t bytes_read() const noexcept;
  /// A recording cut by a crash, power cut or full disk (S32): a torn last line (no `\n`) ends
  /// the rows instead of being refused; torn_line() names it (0: none). Call before next().
  void tolerate_torn_tail(bool on) noexcept;
  std::size_t torn_line() const noexcept;

  /// For parallel readers: reads the data rows of `chunk`, a part of the file whose preamble
  /// `parent` read that starts at a line start, with parent's header. Line numbers count from
  /// the chunk's start (the caller adds the lines before it); the non-decreasing t_ns rule is
  /// checked inside the chunk only (the caller checks it across chunks with first_t_ns()).
  void open_chunk(const RawLogReader& parent, std::string_view chunk);
  /// t_ns of the first data row, once its t_ns cell has been read (also when a later cell of
  /// that row is malformed); nullopt before.
  std::optional<std::int64_t> first_t_ns() const noexcept { return first_t_ns_; }
  std::optional<std::int64_t> last_t_ns() const noexcept {
    return have_row_ ? std::optional<std::int64_t>(last_t_ns_) : std::nullopt;
  }

 private:
  const RawLogHeader& read_header();

  std::unique_ptr<detail::LineSource> source_;
  RawLogHeader header_;
  std::vector<std::string> columns_;
  std::int64_t last_t_ns_ = 0;
  bool have_row_ = false;
  std::optional<std::int64_t> first_t_ns_;
};

struct RawLog {
  RawLogHeader header;
  std::vector<DeviceSample> samples;
};

/// Loads a whole raw log. Throws FormatError.
RawLog read_raw_log(const std::string& path);
RawLog read_raw_log_from_string(std::string_view text, std::string source_name);

/// Loads a whole raw log on `threads` threads (0: one per hardware thread), keeping only the
/// samples of `device` (every sample when nullopt). The file is memory-mapped and its data rows
/// are split at line ends into one chunk per thread, each read by a RawLogReader: every row of
/// every device gets the checks RawLogReader makes, and a malformed file is refused with the
/// FormatError the streaming reader gives (its first error: same line, column and message).
/// A file that is not a regular file (a pipe) is read by one streaming RawLogReader.
RawLog read_raw_log_parallel(const std::string& path, std::optional<DeviceId> device,
                             std::size_t threads = 0);
/// The same over text held by the caller (tests, fuzzing). Data shorter than threads ×
/// min_chunk_bytes is split into fewer chunks (tests make it small to split small texts).
RawLog read_raw_log_parallel_from_string(std::string_view text, std::string source_name,
                                         std::optional<DeviceId> device, std::size_t threads,
                                         std::size_t min_chunk_bytes = std::size_t{1} << 20);

/// What a RawLogWriter writes in the preamble.
struct RawLogWriterConfig {
  SampleUnits units = SampleUnits::kRaw;
  std::optional<int> accel_range_g;   ///< required for raw units
  std::optional<int> gyro_range_dps;  ///< required for raw units
  /// Further `# key: value` lines (keys: [A-Za-z0-9_.-]+, not units/ranges; values one line).
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// Writes the preamble on construction, then one row per write(). Raw units write the int16
/// values exactly (a value that is not an int16 integer throws std::invalid_argument: nothing is
/// clamped or rounded); si units write the shortest decimal that reads back as the identical
/// double (std::to_chars), and refuse non-finite values. Rows must come in non-decreasing
/// stamp_ns (else std::invalid_argument). Output is buffered (64 KiB, reserved up front: no
/// allocation per row); call flush() to see I/O errors. Not rt-safe: the live recorder calls it
/// from its logging thread, fed through an SPSC queue.
class RawLogWriter {
 public:
  RawLogWriter(std::ostream& os, const RawLogWriterConfig& config);
  void write(const DeviceSample& sample);
  void flush();

 private:
  bool cell_ok(double v) const noexcept;
  void check_chip(const ChipReading& c, int chip_no) const;
  void chip(const ChipReading& c);
  detail::TextOut out_;
  SampleUnits units_;
  std::int64_t last_t_ns_ = 0;
  bool have_row_ = false;
};

/// Writes a whole log to a file (throws std::runtime_error when it cannot be written).
void write_raw_log(const std::string& path, const RawLogWriterConfig& config,
                   const std::vector<DeviceSample>& samples);

}  // namespace hesa::log
