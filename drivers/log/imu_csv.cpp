#include "drivers/log/imu_csv.hpp"

#include <cmath>
#include <ostream>
#include <stdexcept>

namespace hesa::log {
namespace {

template <std::size_t N>
void write_header(detail::TextOut& out, const std::array<std::string_view, N>& columns) {
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out.ch(',');
    out.text(columns[i]);
  }
}

void require_finite(double v, const char* who, std::string_view column) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string(who) + ": " + std::string(column) + " is not finite");
  }
}

double time_cell(detail::CsvRow& row, std::string_view cell, bool& have, double& last,
                 const char* unit_name) {
  const double t = row.double_cell(cell);
  if (have && t < last) {
    row.fail("backwards time: " + std::string(unit_name) + " " + detail::format_double(t) +
             " is before the previous row's " + detail::format_double(last) +
             "; rows must come in non-decreasing time");
  }
  have = true;
  last = t;
  return t;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// imu-csv reader

ImuCsvReader::ImuCsvReader() : source_(std::make_unique<detail::LineSource>()) {}
ImuCsvReader::~ImuCsvReader() = default;
std::size_t ImuCsvReader::line_number() const noexcept { return source_->line_number(); }

const ImuCsvHeader& ImuCsvReader::open(const std::string& path) {
  source_->open_file(path);
  return read_header();
}

const ImuCsvHeader& ImuCsvReader::open_string(std::string_view text, std::string source_name) {
  source_->open_memory(text, std::move(source_name));
  return read_header();
}

const ImuCsvHeader& ImuCsvReader::read_header() {
  detail::Preamble pre =
      detail::read_preamble(*source_, kImuCsvMagic, kImuCsvColumns, "imu-csv v1");
  header_.metadata = std::move(pre.metadata);
  header_.extra_columns = std::move(pre.extra_columns);
  columns_ = std::move(pre.columns);
  have_row_ = false;
  last_t_s_ = 0.0;
  return header_;
}

bool ImuCsvReader::next(ImuCsvSample& s) {
  std::string_view line;
  if (!detail::next_data_line(*source_, line)) return false;
  detail::CsvRow row(line, *source_, columns_);
  // Parse into locals so a refused row never half-updates the caller's sample.
  bool have = have_row_;
  double last = last_t_s_;
  ImuCsvSample out;
  out.t_s = time_cell(row, row.take(), have, last, "t_s");
  for (double& g : out.gyr_rad_s) g = row.double_cell(row.take());
  for (double& a : out.acc_m_s2) a = row.double_cell(row.take());
  for (std::size_t i = 0; i < header_.extra_columns.size(); ++i) (void)row.take();
  row.finish();
  have_row_ = have;
  last_t_s_ = last;
  s = out;
  return true;
}

ImuCsv read_imu_csv(const std::string& path) {
  ImuCsvReader reader;
  ImuCsv f;
  f.header = reader.open(path);
  ImuCsvSample s;
  while (reader.next(s)) f.samples.push_back(s);
  return f;
}

ImuCsv read_imu_csv_from_string(std::string_view text, std::string source_name) {
  ImuCsvReader reader;
  ImuCsv f;
  f.header = reader.open_string(text, std::move(source_name));
  ImuCsvSample s;
  while (reader.next(s)) f.samples.push_back(s);
  return f;
}

// ---------------------------------------------------------------------------------------------
// imu-csv writer

ImuCsvWriter::ImuCsvWriter(std::ostream& os,
                           const std::vector<std::pair<std::string, std::string>>& metadata)
    : out_(os) {
  out_.text(kImuCsvMagic);
  out_.end_line();
  detail::write_metadata(out_, metadata, "imu-csv writer");
  write_header(out_, kImuCsvColumns);
  out_.end_line();
}

void ImuCsvWriter::write(const ImuCsvSample& s) {
  const std::array<double, 7> v = {s.t_s,         s.gyr_rad_s[0], s.gyr_rad_s[1], s.gyr_rad_s[2],
                                   s.acc_m_s2[0], s.acc_m_s2[1],  s.acc_m_s2[2]};
  for (std::size_t i = 0; i < v.size(); ++i)
    require_finite(v[i], "imu-csv writer", kImuCsvColumns[i]);
  if (have_row_ && s.t_s < last_t_s_) {
    throw std::invalid_argument("imu-csv writer: t_s " + detail::format_double(s.t_s) +
                                " is before the previous row's " +
                                detail::format_double(last_t_s_));
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out_.ch(',');
    out_.number(v[i]);
  }
  out_.end_line();
  have_row_ = true;
  last_t_s_ = s.t_s;
}

void ImuCsvWriter::flush() { out_.flush(); }

// ---------------------------------------------------------------------------------------------
// Orientation output

OrientationWriter::OrientationWriter(
    std::ostream& os, std::vector<std::string> extra_columns,
    const std::vector<std::pair<std::string, std::string>>& metadata)
    : out_(os), extra_count_(extra_columns.size()) {
  detail::write_metadata(out_, metadata, "orientation writer");
  write_header(out_, kOrientationColumns);
  for (const auto& name : extra_columns) {
    if (name.empty() || name.find_first_of(",\r\n#") != std::string::npos) {
      throw std::invalid_argument("orientation writer: extra column name '" + name +
                                  "' is empty or contains ',', '#' or a line end");
    }
    out_.ch(',');
    out_.text(name);
  }
  out_.end_line();
}

void OrientationWriter::write(double t_s, const std::array<double, 4>& q_wxyz,
                              std::span<const double> extras) {
  if (extras.size() != extra_count_) {
    throw std::invalid_argument("orientation writer: " + std::to_string(extras.size()) +
                                " extra values for " + std::to_string(extra_count_) +
                                " extra columns");
  }
  require_finite(t_s, "orientation writer", "t_s");
  for (std::size_t i = 0; i < 4; ++i) {
    require_finite(q_wxyz[i], "orientation writer", kOrientationColumns[i + 1]);
  }
  for (double e : extras) require_finite(e, "orientation writer", "extra column");
  out_.number(t_s);
  for (double q : q_wxyz) {
    out_.ch(',');
    out_.number(q);
  }
  for (double e : extras) {
    out_.ch(',');
    out_.number(e);
  }
  out_.end_line();
}

void OrientationWriter::flush() { out_.flush(); }

namespace {

OrientationCsv read_orientation(detail::LineSource& src) {
  detail::Preamble pre = detail::read_preamble(src, "", kOrientationColumns, "orientation");
  OrientationCsv f;
  f.metadata = std::move(pre.metadata);
  f.extra_columns = std::move(pre.extra_columns);
  std::string_view line;
  bool have = false;
  double last = 0.0;
  while (detail::next_data_line(src, line)) {
    detail::CsvRow row(line, src, pre.columns);
    OrientationRow r;
    r.t_s = time_cell(row, row.take(), have, last, "t_s");
    for (double& q : r.q_wxyz) q = row.double_cell(row.take());
    r.extras.resize(f.extra_columns.size());
    for (double& e : r.extras) e = row.double_cell(row.take());
    row.finish();
    f.rows.push_back(std::move(r));
  }
  return f;
}

constexpr std::array<std::string_view, 6> kTruthColumns = {"t_s", "q_w", "q_x",
                                                           "q_y", "q_z", "movement"};

TruthCsv read_truth(detail::LineSource& src) {
  detail::Preamble pre = detail::read_preamble(src, "", kTruthColumns, "BROAD truth");
  TruthCsv f;
  f.metadata = std::move(pre.metadata);
  std::string_view line;
  bool have = false;
  double last = 0.0;
  while (detail::next_data_line(src, line)) {
    detail::CsvRow row(line, src, pre.columns);
    TruthRow r;
    r.t_s = time_cell(row, row.take(), have, last, "t_s");
    int nan_count = 0;
    for (double& q : r.q_wxyz) {
      q = row.double_cell(row.take(), /*allow_nan=*/true);
      if (std::isnan(q)) ++nan_count;
    }
    if (nan_count != 0 && nan_count != 4) {
      row.fail_at(1,
                  "quaternion partly NaN; expected all four of q_w..q_z NaN (markers lost) "
                  "or all four finite");
    }
    r.movement = row.int_in_range(row.take(), 0, 1, "movement flag") == 1;
    for (std::size_t i = 0; i < pre.extra_columns.size(); ++i) (void)row.take();
    row.finish();
    f.rows.push_back(r);
  }
  return f;
}

}  // namespace

OrientationCsv read_orientation_csv(const std::string& path) {
  detail::LineSource src;
  src.open_file(path);
  return read_orientation(src);
}

OrientationCsv read_orientation_csv_from_string(std::string_view text, std::string source_name) {
  detail::LineSource src;
  src.open_memory(text, std::move(source_name));
  return read_orientation(src);
}

bool TruthRow::valid() const noexcept { return !std::isnan(q_wxyz[0]); }

TruthCsv read_truth_csv(const std::string& path) {
  detail::LineSource src;
  src.open_file(path);
  return read_truth(src);
}

TruthCsv read_truth_csv_from_string(std::string_view text, std::string source_name) {
  detail::LineSource src;
  src.open_memory(text, std::move(source_name));
  return read_truth(src);
}

}  // namespace hesa::log
