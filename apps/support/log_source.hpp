// A raw log (formats.md §3) as the loop driver's sample source, and a tick log recorded with it
// as the clock, operator, drive feedback and batch sizes of a bit-exact replay (S33).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>

#include "controller/runtime/loop_driver.hpp"
#include "drivers/log/event_log.hpp"
#include "drivers/log/raw_log.hpp"
#include "drivers/log/tick_log.hpp"

namespace hesa {

/// The log lines of the samples handed to the current tick, per device (index as in the
/// tick's DeviceBatch), and each device's last line handed out so far (0: none).
struct BatchRows {
  std::array<std::array<std::size_t, kMaxSamplesPerTick>, kDeviceCount> line{};
  std::array<std::size_t, kDeviceCount> last{};
};

/// An event's row in a raw log: the line of the sample that caused it, or for an event no
/// sample caused (a stream timeout) the device's last line before it; "" for no device.
class LogEventInputs final : public log::EventInputs {
 public:
  LogEventInputs(std::string path, const BatchRows& rows) : path_(std::move(path)), rows_(rows) {}
  std::string row(const Event& event) const override;

 private:
  std::string path_;
  const BatchRows& rows_;
};

/// Hands each tick the rows stamped at or before the tick's time, in log order.
class RawLogSource final : public runtime::SampleSource {
 public:
  /// Opens `path` (throws log::FormatError on a malformed preamble, std::runtime_error on a
  /// log with no samples).
  explicit RawLogSource(const std::string& path);
  const log::RawLogHeader& header() const noexcept { return reader_.header(); }
  /// The stamp of the first row (the first tick's time).
  std::int64_t first_stamp_ns() const noexcept { return first_stamp_ns_; }

  /// Throws log::FormatError on a malformed row.
  void read(TickInput& in) override;
  bool ended() const noexcept override { return !have_; }

  /// Hands out the next row of the log (for the tick-log replay, which takes recorded counts;
  /// not counted in samples()); false at the end.
  bool next(DeviceSample& sample, std::size_t* line = nullptr);
  /// The lines of the current tick's samples.
  const BatchRows& rows() const noexcept { return rows_; }

  std::uint64_t samples() const noexcept { return samples_; }
  std::uint64_t dropped() const noexcept { return dropped_; }
  /// "FILE line N: the last line is torn …" when the log was cut (S32), else "".
  std::string torn_tail_note() const;
  /// Fraction of the file read so far.
  double progress() const noexcept;
  std::size_t line_number() const noexcept { return reader_.line_number(); }
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  log::RawLogReader reader_;
  DeviceSample sample_;
  std::size_t sample_line_ = 0;
  BatchRows rows_;
  bool have_ = false;
  std::int64_t first_stamp_ns_ = 0;
  double total_bytes_ = 0.0;
  std::uint64_t samples_ = 0;
  std::uint64_t dropped_ = 0;
};

/// A tick log: each tick takes the recorded time, the recorded number of samples per device
/// (read from the raw log in order), the recorded operator command, bus state and drive
/// feedback; commands to the drives go nowhere.
class RecordedTicks final : public runtime::TickClock,
                            public runtime::SampleSource,
                            public runtime::ActuatorSink,
                            public runtime::OperatorSource {
 public:
  RecordedTicks(const std::string& tick_log, RawLogSource& raw);

  /// The next recorded tick whose samples the raw log holds; false at the end of the tick log,
  /// or where the raw log ends first (a run that did not end cleanly: said in notes()). Throws
  /// std::runtime_error when the raw log runs far ahead of the tick log (not the same run).
  bool next(runtime::TickTime& t) override;
  void read(TickInput& in) override;
  void feedback(TickInput& in) noexcept override;
  void enable(std::int64_t) noexcept override {}
  void disable(std::int64_t) noexcept override {}
  void command(const std::array<double, kSideCount>&, std::int64_t) noexcept override {}
  void command(std::int64_t, const TickOutput&, OperatorCommand& op) noexcept override {
    op = record_.op;
  }
  std::uint64_t samples() const noexcept { return delivered_; }
  /// Where the replay ended early, and a torn tail of the tick log.
  std::string notes() const;
  /// The raw log's lines of the current tick's samples.
  const BatchRows& rows() const noexcept { return rows_; }

 private:
  std::string path_;
  RawLogSource& raw_;
  log::TickLogReader reader_;
  log::TickRecord record_;
  struct Pending {
    DeviceSample sample;
    std::size_t line = 0;
  };
  std::array<std::deque<Pending>, kDeviceCount> pending_;
  BatchRows rows_;
  std::uint64_t delivered_ = 0;
  std::string notes_;
};

}  // namespace hesa
