#include "drivers/log/raw_log.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <thread>

#include "drivers/log/mapped_file.hpp"
#include "drivers/log/raw_log_ranges.hpp"
#include "drivers/log/raw_log_time.hpp"

namespace hesa::log {

using detail::allowed_list;
using detail::kInt16Max;
using detail::kInt16Min;
using detail::parse_range;

// ---------------------------------------------------------------------------------------------
// Reader

RawLogReader::RawLogReader() : source_(std::make_unique<detail::LineSource>()) {}
RawLogReader::~RawLogReader() = default;

std::size_t RawLogReader::line_number() const noexcept { return source_->line_number(); }
std::uint64_t RawLogReader::bytes_read() const noexcept { return source_->bytes_read(); }
void RawLogReader::tolerate_torn_tail(bool on) noexcept { source_->tolerate_torn_tail(on); }
std::size_t RawLogReader::torn_line() const noexcept { return source_->torn_line(); }

const RawLogHeader& RawLogReader::open(const std::string& path) {
  source_->open_file(path);
  return read_header();
}

const RawLogHeader& RawLogReader::open_string(std::string_view text, std::string source_name) {
  source_->open_memory(text, std::move(source_name));
  return read_header();
}

void RawLogReader::open_chunk(const RawLogReader& parent, std::string_view chunk) {
  source_->open_memory(chunk, parent.source_->source());
  header_ = parent.header_;
  columns_ = parent.columns_;
  have_row_ = false;
  last_t_ns_ = 0;
  first_t_ns_.reset();
}

const RawLogHeader& RawLogReader::read_header() {
  header_ = RawLogHeader{};
  have_row_ = false;
  last_t_ns_ = 0;
  first_t_ns_.reset();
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

namespace {

// Fast path of a raw-units row without extra columns: digits, '-' and ',' only, every cell in
// range. It accepts a subset of what the strict parser below accepts, with the same values;
// any other row (and every error) goes to the strict parser, which gives the message. A row it
// accepts holds only digits, '-', ',' and a device name, and is far shorter than
// LineSource::kMaxLineBytes: it passes LineSource::check_line, so the caller skips that check.
class FastRawRow {
 public:
  explicit FastRawRow(std::string_view line) noexcept
      : p_(line.data()), end_(line.data() + line.size()) {}

  // Integer of at most max_digits digits, optionally negative, followed by ',' (or the end of
  // the line when last).
  bool integer(std::int64_t& v, int max_digits, bool allow_negative, bool last) noexcept {
    const char* q = p_;
    const bool negative = allow_negative && q != end_ && *q == '-';
    if (negative) ++q;
    const char* digits = q;
    std::int64_t x = 0;
    while (q != end_ && static_cast<unsigned>(*q - '0') < 10u) {
      if (q - digits >= max_digits) return false;  // before the product: no overflow
      x = x * 10 + (*q - '0');
      ++q;
    }
    if (q == digits) return false;
    if (last ? q != end_ : (q == end_ || *q != ',')) return false;
    p_ = last ? q : q + 1;
    v = negative ? -x : x;
    return true;
  }
  // An int16 register cell: at most 5 digits, optionally negative, then ',' or (last) the end.
  // With 8 bytes left in the line the digits are found and converted 8 bytes at a time (no
  // branch per digit); the accepted cells and their values are integer()'s.
  bool register_value(double& out, bool last) noexcept {
    const char* q = p_;
    const bool negative = q != end_ && *q == '-';
    q += negative ? 1 : 0;
    if (end_ - q < 8) {
      std::int64_t v = 0;
      if (!integer(v, 5, true, last) || v < -32768 || v > 32767) return false;
      out = static_cast<double>(v);
      return true;
    }
    std::uint64_t w;
    std::memcpy(&w, q, 8);  // byte i = q[i] (little endian, checked below)
    // Per byte: a non-zero byte where q[i] is not '0'..'9'. High nibble must be 3 and low
    // nibble + 6 must not carry; a carry out of a byte ≥ 0xfa only disturbs later bytes, and
    // that byte is already a non-digit.
    const std::uint64_t high = (w & 0xf0f0f0f0f0f0f0f0ull) ^ 0x3030303030303030ull;
    const std::uint64_t low =
        ((w + 0x0606060606060606ull) & 0xf0f0f0f0f0f0f0f0ull) ^ 0x3030303030303030ull;
    const std::uint64_t non_digit = high | low;
    if (non_digit == 0) return false;  // 8 digits or more: not an int16
    const int len = std::countr_zero(non_digit) >> 3;
    if (len == 0 || len > 5) return false;
    if (last ? q + len != end_ : q[len] != ',') return false;
    // The len digits, most significant first, shifted into the top bytes (leading zeros).
    // Then pairs, quadruples, the eight: each step multiplies adjacent groups by 10^k and adds.
    std::uint64_t d = (w - 0x3030303030303030ull) << (8 * (8 - len));
    d = ((d & 0x0f0f0f0f0f0f0f0full) * 2561) >> 8;
    d = ((d & 0x00ff00ff00ff00ffull) * 6553601) >> 16;
    d = ((d & 0x0000ffff0000ffffull) * 42949672960001ull) >> 32;
    const auto v = static_cast<std::int64_t>(d);
    if (negative ? v > 32768 : v > 32767) return false;
    p_ = q + len + (last ? 0 : 1);
    out = static_cast<double>(negative ? -v : v);
    return true;
  }
  bool chip(ChipReading& c, bool last) noexcept {
    return register_value(c.accel[0], false) && register_value(c.accel[1], false) &&
           register_value(c.accel[2], false) && register_value(c.gyro[0], false) &&
           register_value(c.gyro[1], false) && register_value(c.gyro[2], false) &&
           register_value(c.temperature, last);
  }
  bool device(DeviceId& id) noexcept {
    const char* q = p_;
    while (q != end_ && *q != ',') ++q;
    if (q == end_) return false;
    const auto found = device_from_name(std::string_view(p_, static_cast<std::size_t>(q - p_)));
    if (!found) return false;
    id = *found;
    p_ = q + 1;
    return true;
  }
  // The seven empty chip-2 cells of a single-chip device: ",,,,,," then the end of the line.
  bool empty_chip2() noexcept {
    constexpr std::string_view kEmpty = ",,,,,,";
    if (static_cast<std::size_t>(end_ - p_) != kEmpty.size()) return false;
    return std::string_view(p_, kEmpty.size()) == kEmpty;
  }
  bool at_empty_cell() const noexcept { return p_ != end_ && *p_ == ','; }

 private:
  const char* p_;
  const char* end_;
};

static_assert(std::endian::native == std::endian::little,
              "FastRawRow::register_value reads 8 cells' bytes as a little-endian word");

}  // namespace

bool RawLogReader::next(DeviceSample& s) {
  const bool fast_rows = header_.units == SampleUnits::kRaw && header_.extra_columns.empty();
  std::string_view line;
  for (;;) {
    if (!source_->next_unchecked(line)) return false;
    if (fast_rows && !line.empty() && line.front() != '#') {
      FastRawRow fast(line);
      std::int64_t t_ns = 0, seq = 0;
      DeviceId id{};
      if (fast.integer(t_ns, 18, true, false) &&
          (!have_row_ || (t_ns >= last_t_ns_ && !detail::gap_too_large(last_t_ns_, t_ns))) &&
          fast.device(id) && fast.integer(seq, 5, false, false) && seq <= 65535 &&
          fast.chip(s.chip1, false)) {
        bool ok = false;
        if (fast.at_empty_cell()) {
          ok = fast.empty_chip2();
          if (ok) {
            s.has_chip2 = false;
            s.chip2 = ChipReading{};
          }
        } else {
          ok = fast.chip(s.chip2, true);
          s.has_chip2 = true;
        }
        if (ok) {
          if (!have_row_ && !first_t_ns_) first_t_ns_ = t_ns;
          s.stamp_ns = t_ns;
          s.device = id;
          s.seq = static_cast<std::uint16_t>(seq);
          last_t_ns_ = t_ns;
          have_row_ = true;
          return true;
        }
      }
      // Not a plain row: the strict parser below refuses it with the precise message (or
      // reads it, when it is a form the fast path does not take), after the line checks.
    }
    source_->check_line(line);
    if (line.empty() || line.front() != '#') break;  // comments are skipped
  }
  if (line.empty()) {
    source_->fail_line("empty line; expected a data row (remove blank lines)");
  }
  detail::CsvRow row(line, *source_, columns_);

  const std::int64_t t_ns = row.take_int(std::numeric_limits<std::int64_t>::min(),
                                         std::numeric_limits<std::int64_t>::max(), "int64");
  if (!have_row_ && !first_t_ns_) first_t_ns_ = t_ns;
  if (have_row_ && t_ns < last_t_ns_) {
    row.fail("backwards time: t_ns " + std::to_string(t_ns) + " is before the previous row's " +
             std::to_string(last_t_ns_) + "; rows must come in non-decreasing t_ns");
  }
  if (have_row_ && detail::gap_too_large(last_t_ns_, t_ns)) {
    row.fail(detail::time_jump_message(last_t_ns_, t_ns));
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

}  // namespace hesa::log
