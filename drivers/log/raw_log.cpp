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
    const std::uint64_t low = ((w + 0x0606060606060606ull) & 0xf0f0f0f0f0f0f0f0ull) ^
                              0x3030303030303030ull;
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
      if (fast.integer(t_ns, 18, true, false) && (!have_row_ || t_ns >= last_t_ns_) &&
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

namespace {

/// What one chunk's reader found.
struct ChunkRead {
  std::vector<DeviceSample> samples;
  std::size_t lines = 0;  ///< lines of the chunk read (all of them unless error)
  std::optional<std::int64_t> first_t_ns, last_t_ns;
  std::exception_ptr error;  ///< a FormatError with chunk-relative line numbers
};

/// Reads `chunk`; reserves room for the rows of `reserve_bytes` of text (the first chunk
/// reserves for the whole file, so that the others are appended to it without a copy).
void read_chunk(const RawLogReader& parent, std::string_view chunk, std::optional<DeviceId> device,
                std::size_t reserve_bytes, ChunkRead& out) {
  RawLogReader reader;
  reader.open_chunk(parent, chunk);
  // Reserve from the first rows' length (reserved pages are only committed when written).
  const std::string_view head = chunk.substr(0, std::size_t{1} << 16);
  const auto head_lines = static_cast<std::size_t>(std::count(head.begin(), head.end(), '\n'));
  if (head_lines > 0) {
    out.samples.reserve(reserve_bytes / std::max<std::size_t>(1, head.size() / head_lines) + 1024);
  }
  try {
    DeviceSample s;
    if (device) {
      while (reader.next(s)) {
        if (s.device == *device) out.samples.push_back(s);
      }
    } else {
      while (reader.next(s)) out.samples.push_back(s);
    }
  } catch (const FormatError&) {
    out.error = std::current_exception();
  }
  out.lines = reader.line_number();
  out.first_t_ns = reader.first_t_ns();
  out.last_t_ns = reader.last_t_ns();
}

RawLog read_chunks(RawLogReader& reader, std::string_view text, const std::string& source_name,
                   std::optional<DeviceId> device, std::size_t threads,
                   std::size_t min_chunk_bytes) {
  RawLog log;
  log.header = reader.header();
  const std::size_t header_lines = reader.line_number();
  const std::string_view data = text.substr(static_cast<std::size_t>(reader.bytes_read()));
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  // Chunks end after a '\n' (the last one at the end of the text); small inputs stay whole.
  threads = std::max<std::size_t>(
      1, std::min(threads, data.size() / std::max<std::size_t>(1, min_chunk_bytes)));
  std::vector<std::string_view> chunks;
  std::size_t begin = 0;
  for (std::size_t t = 1; t < threads && begin < data.size(); ++t) {
    const std::size_t target = std::max(begin, data.size() * t / threads);
    const std::size_t nl = data.find('\n', target);
    if (nl == std::string_view::npos) break;
    chunks.push_back(data.substr(begin, nl + 1 - begin));
    begin = nl + 1;
  }
  chunks.push_back(data.substr(begin));
  std::vector<ChunkRead> parts(chunks.size());
  {
    std::vector<std::jthread> pool;
    for (std::size_t c = 1; c < chunks.size(); ++c) {
      pool.emplace_back([&, c] { read_chunk(reader, chunks[c], device, chunks[c].size(), parts[c]); });
    }
    read_chunk(reader, chunks[0], device, data.size(), parts[0]);
  }  // joined
  // The first error in file order, with file line numbers, as the streaming reader reports it.
  std::size_t line_offset = header_lines;
  std::optional<std::int64_t> previous_t_ns;
  std::size_t total = 0;
  for (ChunkRead& part : parts) {
    if (previous_t_ns && part.first_t_ns && *part.first_t_ns < *previous_t_ns) {
      // The chunk's first row goes back in time against the previous chunk's last row: that
      // is the first error of the file unless this row's t_ns cell itself was malformed.
      std::size_t first_row_line = 0;
      const std::string_view chunk = chunks[static_cast<std::size_t>(&part - parts.data())];
      for (std::size_t pos = 0, line = 1; pos < chunk.size(); ++line) {
        if (chunk[pos] != '#') {
          first_row_line = line;
          break;
        }
        const std::size_t nl = chunk.find('\n', pos);
        pos = nl == std::string_view::npos ? chunk.size() : nl + 1;
      }
      throw FormatError(source_name, line_offset + first_row_line, 1,
                        std::string(kRawLogColumns[0]),
                        "backwards time: t_ns " + std::to_string(*part.first_t_ns) +
                            " is before the previous row's " + std::to_string(*previous_t_ns) +
                            "; rows must come in non-decreasing t_ns");
    }
    if (part.error) {
      try {
        std::rethrow_exception(part.error);
      } catch (const FormatError& e) {
        throw FormatError(e.file(), line_offset + e.line(), e.column(), e.column_name(),
                          e.message());
      }
    }
    line_offset += part.lines;
    if (part.last_t_ns) previous_t_ns = part.last_t_ns;
    total += part.samples.size();
  }
  log.samples = std::move(parts[0].samples);
  log.samples.reserve(total);  // no-op unless the first rows' length underestimated the count
  for (std::size_t c = 1; c < parts.size(); ++c) {
    log.samples.insert(log.samples.end(), parts[c].samples.begin(), parts[c].samples.end());
    parts[c].samples = {};
  }
  return log;
}

}  // namespace

RawLog read_raw_log_parallel_from_string(std::string_view text, std::string source_name,
                                         std::optional<DeviceId> device, std::size_t threads,
                                         std::size_t min_chunk_bytes) {
  RawLogReader reader;
  reader.open_string(text, source_name);
  return read_chunks(reader, text, source_name, device, threads, min_chunk_bytes);
}

RawLog read_raw_log_parallel(const std::string& path, std::optional<DeviceId> device,
                             std::size_t threads) {
  const detail::MappedFile file(path);
  if (!file.mapped()) {  // a pipe or the like: one streaming reader
    RawLogReader reader;
    RawLog log;
    log.header = reader.open(path);
    DeviceSample s;
    while (reader.next(s)) {
      if (!device || s.device == *device) log.samples.push_back(s);
    }
    return log;
  }
  RawLogReader reader;
  reader.open_string(file.text(), path);
  return read_chunks(reader, file.text(), path, device, threads, std::size_t{1} << 20);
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

}  // namespace hesa::log
