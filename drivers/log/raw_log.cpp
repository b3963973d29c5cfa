#include "drivers/log/raw_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "common/units.hpp"

namespace hesa::log {
namespace {

constexpr std::int64_t kInt16Min = -32768;
constexpr std::int64_t kInt16Max = 32767;

std::string allowed_list(const std::array<int, 4>& allowed) {
  std::string s;
  for (int a : allowed) {
    if (!s.empty()) s += ", ";
    s += std::to_string(a);
  }
  return s;
}

std::optional<int> parse_range(const std::string& value, const std::array<int, 4>& allowed) {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || ptr != value.data() + value.size() ||
      std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    return std::nullopt;
  }
  return v;
}

void check_range_config(const std::optional<int>& v, const std::array<int, 4>& allowed,
                        const char* key) {
  if (v && std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
    throw std::invalid_argument(std::string("raw-log writer: ") + key + " = " + std::to_string(*v) +
                                " is not one of " + allowed_list(allowed));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Reader

RawLogReader::RawLogReader() : source_(std::make_unique<detail::LineSource>()) {}
RawLogReader::~RawLogReader() = default;

std::size_t RawLogReader::line_number() const noexcept { return source_->line_number(); }
std::uint64_t RawLogReader::bytes_read() const noexcept { return source_->bytes_read(); }

const RawLogHeader& RawLogReader::open(const std::string& path) {
  source_->open_file(path);
  return read_header();
}

const RawLogHeader& RawLogReader::open_string(std::string_view text, std::string source_name) {
  source_->open_memory(text, std::move(source_name));
  return read_header();
}

const RawLogHeader& RawLogReader::read_header() {
  header_ = RawLogHeader{};
  have_row_ = false;
  last_t_ns_ = 0;
  detail::Preamble pre =
      detail::read_preamble(*source_, kRawLogMagic, kRawLogColumns, "raw-log v1");
  auto line_of = [&](std::string_view key) {
    for (std::size_t i = 0; i < pre.metadata.entries.size(); ++i) {
      if (pre.metadata.entries[i].first == key) return pre.metadata_lines[i];
    }
    return pre.header_line;  // a missing key is reported at the header line
  };
  auto fail_meta_at = [&](std::size_t line, const std::string& msg) -> void {
    throw FormatError(source_->source(), line, 0, "", msg);
  };
  auto fail_meta = [&](const std::string& msg) -> void { fail_meta_at(pre.header_line, msg); };
  const std::string* units = pre.metadata.find("units");
  if (units == nullptr) {
    fail_meta("missing metadata '# units: raw' or '# units: si' before the header line");
  } else if (*units == "raw") {
    header_.units = SampleUnits::kRaw;
  } else if (*units == "si") {
    header_.units = SampleUnits::kSi;
  } else {
    fail_meta_at(line_of("units"), "unknown units '" + *units + "'; expected 'raw' or 'si'");
  }
  if (const std::string* a = pre.metadata.find("accel_range_g")) {
    auto v = parse_range(*a, kAccelRangesG);
    if (!v) {
      fail_meta_at(line_of("accel_range_g"), "metadata 'accel_range_g: " + *a +
                                                 "' is not a valid range; expected one of " +
                                                 allowed_list(kAccelRangesG) + " (g)");
    }
    header_.accel_range_g = v;
  }
  if (const std::string* g = pre.metadata.find("gyro_range_dps")) {
    auto v = parse_range(*g, kGyroRangesDps);
    if (!v) {
      fail_meta_at(line_of("gyro_range_dps"), "metadata 'gyro_range_dps: " + *g +
                                                  "' is not a valid range; expected one of " +
                                                  allowed_list(kGyroRangesDps) + " (°/s)");
    }
    header_.gyro_range_dps = v;
  }
  if (header_.units == SampleUnits::kRaw && (!header_.accel_range_g || !header_.gyro_range_dps)) {
    fail_meta(std::string("units raw needs the chips' ranges: missing metadata ") +
              (!header_.accel_range_g ? "'# accel_range_g: N' (2, 4, 8 or 16)" : "") +
              (!header_.accel_range_g && !header_.gyro_range_dps ? " and " : "") +
              (!header_.gyro_range_dps ? "'# gyro_range_dps: N' (250, 500, 1000 or 2000)" : ""));
  }
  header_.metadata = std::move(pre.metadata);
  header_.extra_columns = std::move(pre.extra_columns);
  columns_ = std::move(pre.columns);
  return header_;
}

bool RawLogReader::next(DeviceSample& s) {
  std::string_view line;
  do {
    if (!source_->next(line)) return false;
  } while (!line.empty() && line.front() == '#');
  if (line.empty()) {
    source_->fail_line("empty line; expected a data row (remove blank lines)");
  }
  detail::CsvRow row(line, *source_, columns_);

  const std::int64_t t_ns = row.take_int(std::numeric_limits<std::int64_t>::min(),
                                         std::numeric_limits<std::int64_t>::max(), "int64");
  if (have_row_ && t_ns < last_t_ns_) {
    row.fail("backwards time: t_ns " + std::to_string(t_ns) + " is before the previous row's " +
             std::to_string(last_t_ns_) + "; rows must come in non-decreasing t_ns");
  }
  const std::string_view name = row.take();
  const std::optional<DeviceId> id = device_from_name(name);
  if (!id) {
    row.fail("unknown device " + detail::quote_cell(name) +
             "; expected torso, thigh_left or thigh_right");
  }
  const auto seq = row.take_int(0, 65535, "uint16 seq");

  const bool raw = header_.units == SampleUnits::kRaw;
  // Cells are parsed while scanning (no split pass): this loop is the parser's hot path.
  auto value = [&]() -> double {
    return raw ? static_cast<double>(row.take_int(kInt16Min, kInt16Max, "int16 register"))
               : row.take_double();
  };
  auto temperature = [&]() -> double {
    // si logs from other IMU systems may carry no temperature: an empty temp cell is NaN.
    if (!raw && row.next_is_empty()) {
      (void)row.take();
      return std::numeric_limits<double>::quiet_NaN();
    }
    return value();
  };
  s.chip1.accel[0] = value();
  s.chip1.accel[1] = value();
  s.chip1.accel[2] = value();
  s.chip1.gyro[0] = value();
  s.chip1.gyro[1] = value();
  s.chip1.gyro[2] = value();
  s.chip1.temperature = temperature();

  // Chip 2: all seven cells empty (single-chip device) or all filled (temp2 may be empty in si).
  if (row.next_is_empty()) {
    for (std::size_t i = 0; i < 7; ++i) {
      if (!row.take().empty()) {
        row.fail(
            "filled cell while a2x is empty; chip-2 columns (a2x..temp2) must be all "
            "empty (single-chip device) or all filled");
      }
    }
    s.has_chip2 = false;
    s.chip2 = ChipReading{};
  } else {
    auto value2 = [&]() -> double {
      if (row.next_is_empty()) {
        (void)row.take();
        row.fail(
            "empty cell while a2x is filled; chip-2 columns (a2x..temp2) must be all "
            "empty (single-chip device) or all filled");
      }
      return value();
    };
    s.has_chip2 = true;
    s.chip2.accel[0] = value2();
    s.chip2.accel[1] = value2();
    s.chip2.accel[2] = value2();
    s.chip2.gyro[0] = value2();
    s.chip2.gyro[1] = value2();
    s.chip2.gyro[2] = value2();
    s.chip2.temperature = temperature();
  }
  for (std::size_t i = 0; i < header_.extra_columns.size(); ++i) (void)row.take();
  row.finish();

  s.stamp_ns = t_ns;
  s.device = *id;
  s.seq = static_cast<std::uint16_t>(seq);
  last_t_ns_ = t_ns;
  have_row_ = true;
  return true;
}

RawLog read_raw_log(const std::string& path) {
  RawLogReader reader;
  RawLog log;
  log.header = reader.open(path);
  DeviceSample s;
  while (reader.next(s)) log.samples.push_back(s);
  return log;
}

RawLog read_raw_log_from_string(std::string_view text, std::string source_name) {
  RawLogReader reader;
  RawLog log;
  log.header = reader.open_string(text, std::move(source_name));
  DeviceSample s;
  while (reader.next(s)) log.samples.push_back(s);
  return log;
}

// ---------------------------------------------------------------------------------------------
// Writer

RawLogWriter::RawLogWriter(std::ostream& os, const RawLogWriterConfig& config)
    : out_(os), units_(config.units) {
  check_range_config(config.accel_range_g, kAccelRangesG, "accel_range_g");
  check_range_config(config.gyro_range_dps, kGyroRangesDps, "gyro_range_dps");
  if (units_ == SampleUnits::kRaw && (!config.accel_range_g || !config.gyro_range_dps)) {
    throw std::invalid_argument("raw-log writer: units raw needs accel_range_g and gyro_range_dps");
  }
  out_.text(kRawLogMagic);
  out_.end_line();
  out_.text(units_ == SampleUnits::kRaw ? "# units: raw" : "# units: si");
  out_.end_line();
  if (config.accel_range_g) {
    out_.text("# accel_range_g: ");
    out_.integer(*config.accel_range_g);
    out_.end_line();
  }
  if (config.gyro_range_dps) {
    out_.text("# gyro_range_dps: ");
    out_.integer(*config.gyro_range_dps);
    out_.end_line();
  }
  for (const auto& [key, val] : config.metadata) {
    const bool key_ok = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '-' || c == '.';
    });
    if (!key_ok || key == "units" || key == "accel_range_g" || key == "gyro_range_dps") {
      throw std::invalid_argument("raw-log writer: metadata key '" + key +
                                  "' is reserved or not [A-Za-z0-9_.-]+");
    }
    if (val.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument("raw-log writer: metadata value of '" + key +
                                  "' contains a line end");
    }
    out_.text("# ");
    out_.text(key);
    out_.text(": ");
    out_.text(val);
    out_.end_line();
  }
  for (std::size_t i = 0; i < kRawLogColumnCount; ++i) {
    if (i > 0) out_.ch(',');
    out_.text(kRawLogColumns[i]);
  }
  out_.end_line();
}

bool RawLogWriter::cell_ok(double v) const noexcept {
  if (units_ == SampleUnits::kRaw) {
    return v >= static_cast<double>(kInt16Min) && v <= static_cast<double>(kInt16Max) &&
           v == std::floor(v);
  }
  return std::isfinite(v);
}

void RawLogWriter::check_chip(const ChipReading& c, int chip_no) const {
  const std::array<double, 7> v = {c.accel[0], c.accel[1], c.accel[2],   c.gyro[0],
                                   c.gyro[1],  c.gyro[2],  c.temperature};
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (cell_ok(v[i])) continue;
    if (i == 6 && units_ == SampleUnits::kSi && std::isnan(v[i])) continue;  // no temperature
    const std::size_t col = static_cast<std::size_t>(3 + 7 * (chip_no - 1)) + i;
    throw std::invalid_argument("raw-log writer: " + std::string(kRawLogColumns[col]) + " = " +
                                detail::format_double(v[i]) +
                                (units_ == SampleUnits::kRaw
                                     ? " is not an int16 register value (units raw)"
                                     : " is not finite (units si)"));
  }
}

void RawLogWriter::chip(const ChipReading& c) {
  const std::array<double, 7> v = {c.accel[0], c.accel[1], c.accel[2],   c.gyro[0],
                                   c.gyro[1],  c.gyro[2],  c.temperature};
  for (double x : v) {
    out_.ch(',');
    if (std::isnan(x)) continue;  // si temperature not reported: empty cell (checked before)
    if (units_ == SampleUnits::kRaw) {
      out_.integer(static_cast<std::int64_t>(x));
    } else {
      out_.number(x);
    }
  }
}

void RawLogWriter::write(const DeviceSample& s) {
  if (have_row_ && s.stamp_ns < last_t_ns_) {
    throw std::invalid_argument("raw-log writer: stamp_ns " + std::to_string(s.stamp_ns) +
                                " is before the previous row's " + std::to_string(last_t_ns_));
  }
  if (index(s.device) >= kDeviceCount) {
    throw std::invalid_argument("raw-log writer: unknown device id");
  }
  // Validate the whole row first, so a refused row leaves no partial text behind.
  check_chip(s.chip1, 1);
  if (s.has_chip2) check_chip(s.chip2, 2);
  out_.integer(s.stamp_ns);
  out_.ch(',');
  out_.text(device_name(s.device));
  out_.ch(',');
  out_.integer(s.seq);
  chip(s.chip1);
  if (s.has_chip2) {
    chip(s.chip2);
  } else {
    out_.text(",,,,,,,");
  }
  out_.end_line();
  last_t_ns_ = s.stamp_ns;
  have_row_ = true;
}

void RawLogWriter::flush() { out_.flush(); }

void write_raw_log(const std::string& path, const RawLogWriterConfig& config,
                   const std::vector<DeviceSample>& samples) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) throw std::runtime_error(path + ": cannot open for writing");
  RawLogWriter writer(os, config);
  for (const auto& s : samples) writer.write(s);
  try {
    writer.flush();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

// ---------------------------------------------------------------------------------------------
// Units

RawScale raw_scale(int accel_range_g, int gyro_range_dps) {
  return RawScale{static_cast<double>(accel_range_g) / 32768.0 * kStandardGravity_m_s2,
                  deg_to_rad(static_cast<double>(gyro_range_dps) / 32768.0)};
}

double raw_temperature_to_c(double raw) noexcept { return raw / 340.0 + 36.53; }

DeviceSample raw_to_si(const DeviceSample& raw, const RawScale& scale) noexcept {
  DeviceSample si = raw;
  auto convert = [&](ChipReading& c) {
    for (double& a : c.accel) a *= scale.accel_m_s2_per_lsb;
    for (double& g : c.gyro) g *= scale.gyro_rad_s_per_lsb;
    c.temperature = raw_temperature_to_c(c.temperature);
  };
  convert(si.chip1);
  if (si.has_chip2) convert(si.chip2);
  return si;
}

}  // namespace hesa::log
