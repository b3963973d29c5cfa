#include "apps/support/log_source.hpp"

#include <fstream>
#include <stdexcept>

namespace hesa {

RawLogSource::RawLogSource(const std::string& path) : path_(path) {
  reader_.open(path);
  have_ = reader_.next(sample_);
  if (!have_) throw std::runtime_error(path + ": the log has no samples");
  first_stamp_ns_ = sample_.stamp_ns;
  std::ifstream size_probe(path, std::ios::binary | std::ios::ate);
  total_bytes_ = static_cast<double>(size_probe.tellg());
}

void RawLogSource::read(TickInput& in) {
  while (have_ && sample_.stamp_ns <= in.stamp_ns) {
    DeviceBatch& batch = in.devices[index(sample_.device)];
    if (batch.count < kMaxSamplesPerTick) {
      batch.samples[batch.count++] = sample_;
    } else {
      ++batch.dropped;
      ++dropped_;
    }
    ++samples_;
    have_ = reader_.next(sample_);
  }
}

bool RawLogSource::next(DeviceSample& sample) {
  if (!have_) return false;
  sample = sample_;
  have_ = reader_.next(sample_);
  return true;
}

double RawLogSource::progress() const noexcept {
  if (total_bytes_ <= 0.0) return 1.0;
  return static_cast<double>(reader_.bytes_read()) / total_bytes_;
}

RecordedTicks::RecordedTicks(const std::string& tick_log, RawLogSource& raw)
    : path_(tick_log), raw_(raw) {
  reader_.open(tick_log);
}

bool RecordedTicks::next(runtime::TickTime& t) {
  if (!reader_.next(record_)) return false;
  t.now_ns = record_.stamp_ns;
  t.previous_overran = record_.previous_tick_overran;
  return true;
}

void RecordedTicks::read(TickInput& in) {
  // Each device's samples in log order; a device's sample that belongs to this tick may come
  // after a later-stamped sample of another device (raw-log v1 is in time order, ticks take
  // per-device counts), so read ahead into per-device queues.
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    DeviceBatch& batch = in.devices[d];
    while (pending_[d].size() < record_.batch_count[d]) {
      DeviceSample sample;
      if (!raw_.next(sample)) {
        throw std::runtime_error(path_ + ": tick at t_ns " + std::to_string(record_.stamp_ns) +
                                 " takes more " + std::string(kDeviceNames[d]) + " samples than " +
                                 raw_.path() + " holds: the two files are not from the same run");
      }
      auto& queue = pending_[index(sample.device)];
      queue.push_back(sample);
      if (queue.size() > 4096) {
        throw std::runtime_error(raw_.path() + " line " + std::to_string(raw_.line_number()) +
                                 ": more than 4096 samples of " +
                                 std::string(kDeviceNames[index(sample.device)]) +
                                 " ahead of the tick log: the two files are not from the same "
                                 "run");
      }
    }
    for (std::uint8_t k = 0; k < record_.batch_count[d]; ++k) {
      batch.samples[batch.count++] = pending_[d].front();
      pending_[d].pop_front();
      ++delivered_;
    }
  }
}

void RecordedTicks::feedback(TickInput& in) noexcept {
  in.actuators = record_.actuators;
  in.bus = record_.bus;
}

}  // namespace hesa
