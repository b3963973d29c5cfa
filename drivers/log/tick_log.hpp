// tick-log v1: everything a control tick received besides the device samples — how many
// samples of each device it took, the operator command, the bus state, the overrun flag and
// the actuator feedback — one row per tick. Recorded next to the raw log by `hesa sim` and
// `hesa run`, it makes a replay reproduce the recorded torques bit for bit (S33): doubles are
// written as the shortest decimal that reads back identically.
//
//   # hesa tick-log v1
//   t_ns,n_torso,n_thigh_left,n_thigh_right,estop,reset,assist,calibrate,link,overran,bus,
//   {l,r}_present,{l,r}_fresh,{l,r}_stamp_ns,{l,r}_position_rad,{l,r}_velocity_rad_s,
//   {l,r}_torque_nm,{l,r}_temperature_c,{l,r}_enabled,{l,r}_drive_fault,{l,r}_error_code,
//   {l,r}_rejected_frames
#pragma once

#include <array>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>

#include "common/tick.hpp"
#include "drivers/log/text_io.hpp"

namespace hesa::log {

inline constexpr std::string_view kTickLogMagic = "# hesa tick-log v1";

/// One row: the non-sample part of a TickInput plus the batch sizes.
struct TickRecord {
  std::int64_t stamp_ns = 0;
  std::array<std::uint8_t, kDeviceCount> batch_count{};
  OperatorCommand op;
  BusState bus = BusState::kActive;
  bool previous_tick_overran = false;
  std::array<ActuatorFeedback, kSideCount> actuators{};
};

/// The record of a TickInput (batch counts from its batches).
TickRecord make_tick_record(const TickInput& in) noexcept;

class TickLogWriter {
 public:
  explicit TickLogWriter(std::ostream& os);
  void write(const TickRecord& r);
  void flush();

 private:
  detail::TextOut out_;
};

class TickLogReader {
 public:
  TickLogReader();
  ~TickLogReader();
  void open(const std::string& path);
  /// The next row; false at the end. Throws FormatError naming line and column.
  bool next(TickRecord& r);
  /// As RawLogReader::tolerate_torn_tail (S32). Call after open().
  void tolerate_torn_tail(bool on) noexcept;
  std::size_t torn_line() const noexcept;
  std::size_t line_number() const noexcept;

 private:
  std::unique_ptr<detail::LineSource> source_;
  std::vector<std::string> columns_;
  std::int64_t last_t_ns_ = 0;
  bool have_row_ = false;
};

}  // namespace hesa::log
