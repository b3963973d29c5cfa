#include "drivers/log/tick_log.hpp"

#include <ostream>

#include "drivers/log/format_error.hpp"

namespace hesa::log {

namespace {
constexpr std::array<std::string_view, 11> kHead = {
    "t_ns",   "n_torso",   "n_thigh_left", "n_thigh_right", "estop", "reset",
    "assist", "calibrate", "link",         "overran",       "bus"};
constexpr std::array<std::string_view, 11> kSideFields = {
    "present",       "fresh",   "stamp_ns",    "position_rad", "velocity_rad_s", "torque_nm",
    "temperature_c", "enabled", "drive_fault", "error_code",   "rejected_frames"};

std::vector<std::string> all_columns() {
  std::vector<std::string> c(kHead.begin(), kHead.end());
  for (const char* side : {"l_", "r_"}) {
    for (auto f : kSideFields) c.push_back(side + std::string(f));
  }
  return c;
}
}  // namespace

TickRecord make_tick_record(const TickInput& in) noexcept {
  TickRecord r;
  r.stamp_ns = in.stamp_ns;
  for (std::size_t d = 0; d < kDeviceCount; ++d) r.batch_count[d] = in.devices[d].count;
  r.op = in.op;
  r.bus = in.bus;
  r.previous_tick_overran = in.previous_tick_overran;
  r.actuators = in.actuators;
  return r;
}

TickLogWriter::TickLogWriter(std::ostream& os) : out_(os) {
  out_.text(kTickLogMagic);
  out_.end_line();
  const auto cols = all_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i) out_.ch(',');
    out_.text(cols[i]);
  }
  out_.end_line();
}

void TickLogWriter::write(const TickRecord& r) {
  out_.integer(r.stamp_ns);
  for (auto n : r.batch_count) {
    out_.ch(',');
    out_.integer(n);
  }
  for (bool b : {r.op.emergency_stop, r.op.reset, r.op.assist, r.op.calibrate, r.op.link_alive,
                 r.previous_tick_overran}) {
    out_.ch(',');
    out_.ch(b ? '1' : '0');
  }
  out_.ch(',');
  out_.integer(static_cast<std::int64_t>(r.bus));
  for (const auto& a : r.actuators) {
    out_.ch(',');
    out_.ch(a.present ? '1' : '0');
    out_.ch(',');
    out_.ch(a.fresh ? '1' : '0');
    out_.ch(',');
    out_.integer(a.stamp_ns);
    for (double v : {a.position_rad, a.velocity_rad_s, a.torque_nm, a.temperature_c}) {
      out_.ch(',');
      out_.number(v);
    }
    out_.ch(',');
    out_.ch(a.enabled ? '1' : '0');
    out_.ch(',');
    out_.ch(a.drive_fault ? '1' : '0');
    out_.ch(',');
    out_.integer(a.error_code);
    out_.ch(',');
    out_.integer(a.rejected_frames);
  }
  out_.end_line();
}

void TickLogWriter::flush() { out_.flush(); }

TickLogReader::TickLogReader() = default;
TickLogReader::~TickLogReader() = default;

void TickLogReader::tolerate_torn_tail(bool on) noexcept {
  if (source_) source_->tolerate_torn_tail(on);
}
std::size_t TickLogReader::torn_line() const noexcept { return source_ ? source_->torn_line() : 0; }
std::size_t TickLogReader::line_number() const noexcept {
  return source_ ? source_->line_number() : 0;
}

void TickLogReader::open(const std::string& path) {
  source_ = std::make_unique<detail::LineSource>();
  source_->open_file(path);
  const auto cols = all_columns();
  std::vector<std::string_view> required(cols.begin(), cols.end());
  const detail::Preamble p =
      detail::read_preamble(*source_, kTickLogMagic, required, "tick-log v1");
  columns_ = p.columns;
}

bool TickLogReader::next(TickRecord& r) {
  std::string_view line;
  if (!source_->next(line)) return false;
  detail::CsvRow row(line, *source_, columns_);
  r = TickRecord{};
  r.stamp_ns = row.take_int(INT64_MIN + 1, INT64_MAX, "an integer time in ns");
  if (have_row_ && r.stamp_ns < last_t_ns_) {
    throw FormatError(source_->source(), source_->line_number(), 1, "t_ns",
                      "t_ns goes backwards (previous row " + std::to_string(last_t_ns_) + ")");
  }
  last_t_ns_ = r.stamp_ns;
  have_row_ = true;
  for (auto& n : r.batch_count) {
    n = static_cast<std::uint8_t>(
        row.take_int(0, static_cast<std::int64_t>(kMaxSamplesPerTick), "a batch size"));
  }
  auto flag = [&row]() { return row.take_int(0, 1, "0 or 1") == 1; };
  r.op.emergency_stop = flag();
  r.op.reset = flag();
  r.op.assist = flag();
  r.op.calibrate = flag();
  r.op.link_alive = flag();
  r.previous_tick_overran = flag();
  r.bus = static_cast<BusState>(row.take_int(0, 4, "a bus state 0..4"));
  for (auto& a : r.actuators) {
    a.present = flag();
    a.fresh = flag();
    a.stamp_ns = row.take_int(INT64_MIN + 1, INT64_MAX, "an integer time in ns");
    a.position_rad = row.take_double();
    a.velocity_rad_s = row.take_double();
    a.torque_nm = row.take_double();
    a.temperature_c = row.take_double();
    a.enabled = flag();
    a.drive_fault = flag();
    a.error_code = static_cast<std::uint32_t>(row.take_int(0, UINT32_MAX, "an error code"));
    a.rejected_frames = static_cast<std::uint32_t>(row.take_int(0, UINT32_MAX, "a frame count"));
  }
  row.finish();
  return true;
}

}  // namespace hesa::log
