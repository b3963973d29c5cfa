#include "apps/support/log_source.hpp"

#include <fstream>
#include <stdexcept>

namespace hesa {

RawLogSource::RawLogSource(const std::string& path) : path_(path) {
  reader_.open(path);
  reader_.tolerate_torn_tail(true);
  have_ = reader_.next(sample_);
  sample_line_ = reader_.line_number();
  if (!have_) throw std::runtime_error(path + ": the log has no samples");
  first_stamp_ns_ = sample_.stamp_ns;
  std::ifstream size_probe(path, std::ios::binary | std::ios::ate);
  total_bytes_ = static_cast<double>(size_probe.tellg());
}

void RawLogSource::read(TickInput& in) {
  while (have_ && sample_.stamp_ns <= in.stamp_ns) {
    const std::size_t d = index(sample_.device);
    DeviceBatch& batch = in.devices[d];
    if (batch.count < kMaxSamplesPerTick) {
      rows_.line[d][batch.count] = sample_line_;
      batch.samples[batch.count++] = sample_;
    } else {
      ++batch.dropped;
      ++dropped_;
    }
    rows_.last[d] = sample_line_;
    ++samples_;
    have_ = reader_.next(sample_);
    sample_line_ = reader_.line_number();
  }
}

bool RawLogSource::next(DeviceSample& sample, std::size_t* line) {
  if (!have_) return false;
  sample = sample_;
  if (line != nullptr) *line = sample_line_;
  have_ = reader_.next(sample_);
  sample_line_ = reader_.line_number();
  return true;
}

std::string LogEventInputs::row(const Event& e) const {
  if (e.device < 0 || static_cast<std::size_t>(e.device) >= kDeviceCount) return {};
  const auto d = static_cast<std::size_t>(e.device);
  std::size_t line = rows_.last[d];
  if (e.sample < kMaxSamplesPerTick && rows_.line[d][e.sample] != 0) line = rows_.line[d][e.sample];
  if (line == 0) return {};
  return path_ + ":" + std::to_string(line);
}

std::string RawLogSource::torn_tail_note() const {
  if (reader_.torn_line() == 0) return {};
  return path_ + " line " + std::to_string(reader_.torn_line()) +
         ": the last line is torn (no line end: the recording was cut by a crash, a power cut or "
         "a full disk); replayed up to the line before it\n";
}

double RawLogSource::progress() const noexcept {
  if (total_bytes_ <= 0.0) return 1.0;
  return static_cast<double>(reader_.bytes_read()) / total_bytes_;
}

RecordedTicks::RecordedTicks(const std::string& tick_log, RawLogSource& raw)
    : path_(tick_log), raw_(raw) {
  reader_.open(tick_log);
  reader_.tolerate_torn_tail(true);
}

bool RecordedTicks::next(runtime::TickTime& t) {
  if (!reader_.next(record_)) return false;
  // Each device's samples in log order; a device's sample that belongs to this tick may come
  // after a later-stamped sample of another device (raw-log v1 is in time order, ticks take
  // per-device counts), so read ahead into per-device queues.
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    while (pending_[d].size() < record_.batch_count[d]) {
      Pending p;
      DeviceSample& sample = p.sample;
      if (!raw_.next(sample, &p.line)) {
        // The raw log ends first: a run that did not end cleanly (killed, power cut, full
        // disk) flushed its tick log further than its raw log. Replayed exactly up to here.
        notes_ += path_ + ": tick at t_ns " + std::to_string(record_.stamp_ns) + " (line " +
                  std::to_string(reader_.line_number()) + ") takes more " +
                  std::string(kDeviceNames[d]) + " samples than " + raw_.path() +
                  " holds: the raw log ends first (the run did not end cleanly); replayed "
                  "exactly up to the tick before\n";
        return false;
      }
      auto& queue = pending_[index(sample.device)];
      queue.push_back(p);
      if (queue.size() > 4096) {
        throw std::runtime_error(raw_.path() + " line " + std::to_string(raw_.line_number()) +
                                 ": more than 4096 samples of " +
                                 std::string(kDeviceNames[index(sample.device)]) +
                                 " ahead of the tick log: the two files are not from the same "
                                 "run");
      }
    }
  }
  t.now_ns = record_.stamp_ns;
  t.previous_overran = record_.previous_tick_overran;
  return true;
}

void RecordedTicks::read(TickInput& in) {
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    DeviceBatch& batch = in.devices[d];
    for (std::uint8_t k = 0; k < record_.batch_count[d]; ++k) {
      rows_.line[d][batch.count] = pending_[d].front().line;
      rows_.last[d] = pending_[d].front().line;
      batch.samples[batch.count++] = pending_[d].front().sample;
      pending_[d].pop_front();
      ++delivered_;
    }
  }
}

std::string RecordedTicks::notes() const {
  std::string n = notes_;
  if (reader_.torn_line() != 0) {
    n += path_ + " line " + std::to_string(reader_.torn_line()) +
         ": the last line is torn (the recording was cut); replayed up to the line before it\n";
  }
  return n;
}

void RecordedTicks::feedback(TickInput& in) noexcept {
  in.actuators = record_.actuators;
  in.bus = record_.bus;
}

}  // namespace hesa
