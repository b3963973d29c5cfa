// imu-csv v1 (formats.md §2): one IMU in SI units, the input of `hesa orientation`; the
// orientation output `t_s,q_w,q_x,q_y,q_z[,extra...]`; and the BROAD truth files
// `t_s,q_w,q_x,q_y,q_z,movement` (../shared/data/README.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/log/format_error.hpp"
#include "drivers/log/text_io.hpp"

namespace hesa::log {

inline constexpr std::string_view kImuCsvMagic = "# hesa imu-csv v1";
inline constexpr std::array<std::string_view, 7> kImuCsvColumns = {
    "t_s", "gyr_x_rad_s", "gyr_y_rad_s", "gyr_z_rad_s", "acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2"};

struct ImuCsvSample {
  double t_s = 0.0;
  std::array<double, 3> gyr_rad_s{};  ///< sensor frame
  std::array<double, 3> acc_m_s2{};   ///< specific force, sensor frame
  friend bool operator==(const ImuCsvSample&, const ImuCsvSample&) = default;
};

struct ImuCsvHeader {
  Metadata metadata;
  std::vector<std::string> extra_columns;  ///< named columns after acc_z_m_s2 (not interpreted)
};

/// Streaming reader. Strict: magic line, header, finite numbers, non-decreasing t_s.
class ImuCsvReader {
 public:
  ImuCsvReader();
  ~ImuCsvReader();
  ImuCsvReader(const ImuCsvReader&) = delete;
  ImuCsvReader& operator=(const ImuCsvReader&) = delete;

  const ImuCsvHeader& open(const std::string& path);
  /// `text` must outlive the reader.
  const ImuCsvHeader& open_string(std::string_view text, std::string source_name);
  const ImuCsvHeader& header() const noexcept { return header_; }
  bool next(ImuCsvSample& sample);
  std::size_t line_number() const noexcept;

 private:
  const ImuCsvHeader& read_header();
  std::unique_ptr<detail::LineSource> source_;
  ImuCsvHeader header_;
  std::vector<std::string> columns_;
  double last_t_s_ = 0.0;
  bool have_row_ = false;
};

struct ImuCsv {
  ImuCsvHeader header;
  std::vector<ImuCsvSample> samples;
};
ImuCsv read_imu_csv(const std::string& path);
ImuCsv read_imu_csv_from_string(std::string_view text, std::string source_name);

/// Writes `# hesa imu-csv v1`, the metadata lines, the header, then rows (shortest round-trip
/// decimals). Non-finite values and decreasing t_s throw std::invalid_argument.
class ImuCsvWriter {
 public:
  ImuCsvWriter(std::ostream& os,
               const std::vector<std::pair<std::string, std::string>>& metadata = {});
  void write(const ImuCsvSample& sample);
  void flush();

 private:
  detail::TextOut out_;
  double last_t_s_ = 0.0;
  bool have_row_ = false;
};

// ---- Orientation output (`hesa orientation`) and quaternion files --------------------------

inline constexpr std::array<std::string_view, 5> kOrientationColumns = {"t_s", "q_w", "q_x", "q_y",
                                                                        "q_z"};

/// One row of an orientation file: sensor→world quaternion (w, x, y, z) and the extra columns.
struct OrientationRow {
  double t_s = 0.0;
  std::array<double, 4> q_wxyz{};
  std::vector<double> extras;  ///< one per OrientationCsv::extra_columns
};

struct OrientationCsv {
  Metadata metadata;
  std::vector<std::string> extra_columns;
  std::vector<OrientationRow> rows;
};

/// Writes `t_s,q_w,q_x,q_y,q_z[,extra...]` (no magic line: formats.md §2 shows none; `# key:
/// value` metadata lines may precede the header when given). Shortest round-trip decimals.
class OrientationWriter {
 public:
  OrientationWriter(std::ostream& os, std::vector<std::string> extra_columns = {},
                    const std::vector<std::pair<std::string, std::string>>& metadata = {});
  /// extras.size() must equal the number of extra columns (else std::invalid_argument).
  /// Non-finite values are refused (std::invalid_argument).
  void write(double t_s, const std::array<double, 4>& q_wxyz, std::span<const double> extras = {});
  void flush();

 private:
  detail::TextOut out_;
  std::size_t extra_count_;
};

/// Reads an orientation file (as OrientationWriter writes it; comment lines before the header
/// are allowed). All numbers finite, t_s non-decreasing.
OrientationCsv read_orientation_csv(const std::string& path);
OrientationCsv read_orientation_csv_from_string(std::string_view text, std::string source_name);

/// One row of a BROAD truth file. q_wxyz is all four NaN where the markers were lost.
struct TruthRow {
  double t_s = 0.0;
  std::array<double, 4> q_wxyz{};
  bool movement = false;        ///< this sample is scored
  bool valid() const noexcept;  ///< quaternion present (not NaN)
};
struct TruthCsv {
  Metadata metadata;
  std::vector<TruthRow> rows;
};
/// `t_s,q_w,q_x,q_y,q_z,movement`: t_s finite and non-decreasing; the quaternion all-NaN or all
/// finite; movement 0 or 1.
TruthCsv read_truth_csv(const std::string& path);
TruthCsv read_truth_csv_from_string(std::string_view text, std::string source_name);

}  // namespace hesa::log
