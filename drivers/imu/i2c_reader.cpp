#include "drivers/imu/i2c_reader.hpp"

#include <time.h>

#include <cerrno>

#include "drivers/imu/linux_i2c_bus.hpp"

namespace hesa::imu {
namespace {

timespec to_timespec(std::int64_t ns) {
  return timespec{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}
void sleep_until(std::int64_t ns) {
  const timespec ts = to_timespec(ns);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

I2cReader::I2cReader(I2cDeviceConfig config, DeviceChannel& channel)
    : config_(std::move(config)), channel_(channel) {}

I2cReader::~I2cReader() { stop(); }

void I2cReader::start() {
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void I2cReader::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

std::string I2cReader::last_error() const {
  const std::lock_guard<std::mutex> lock(error_mutex_);
  return last_error_;
}

void I2cReader::run() noexcept {
  constexpr auto r = std::memory_order_relaxed;
  auto& h = channel_.health;
  const auto set_error = [this](const std::string& message) {
    const std::lock_guard<std::mutex> lock(error_mutex_);
    last_error_ = message;
  };
  LinuxI2cBus bus;
  I2cSampler sampler(bus, config_, channel_.device);
  RateMeter rate;
  const auto period_ns = static_cast<std::int64_t>(1e9 / config_.sample_rate_hz);
  const auto reinit_ns = static_cast<std::int64_t>(config_.reinit_interval_s * 1e9);
  std::int64_t next = monotonic_now_ns();
  std::uint64_t lost = 0;
  while (!stop_.load(r)) {
    if (!sampler.initialised()) {
      std::string message;
      if (!bus.is_open()) {
        const int e = bus.open(config_.bus);
        if (e != 0) {
          h.last_errno.store(e, r);
          message = "cannot open " + config_.bus + ": errno " + std::to_string(e) +
                    " (is i2c-dev loaded and the bus number right?)";
        }
      }
      if (message.empty()) message = sampler.initialise();
      set_error(message);
      if (!message.empty()) {
        bus.close();
        sleep_until(monotonic_now_ns() + reinit_ns);
        continue;
      }
      h.connects.fetch_add(1, r);
      h.connected.store(true, r);
      next = monotonic_now_ns();
    }
    const std::int64_t now = monotonic_now_ns();
    if (now - next >= period_ns) {  // woke late: those periods were never sampled
      const auto missed = static_cast<std::uint32_t>((now - next) / period_ns);
      sampler.skip(missed);
      lost += missed;
      next += static_cast<std::int64_t>(missed) * period_ns;
    }
    DeviceSample sample;
    const SampleResult result = sampler.sample(now, sample);
    h.read_errors.store(sampler.failed_transfers(), r);
    if (result == SampleResult::kSample) {
      if (channel_.queue.try_push(sample)) {
        h.samples.fetch_add(1, r);
      } else {
        h.queue_drops.fetch_add(1, r);
      }
      h.last_sample_ns.store(now, r);
      if (rate.add(now)) h.rate_hz.store(rate.rate_hz(), r);
    } else {
      ++lost;
      h.last_errno.store(sampler.last_errno(), r);
      if (rate.roll(now)) h.rate_hz.store(rate.rate_hz(), r);
      if (result == SampleResult::kLost) {
        h.connected.store(false, r);
        h.disconnects.fetch_add(1, r);
        h.last_hangup_ns.store(now, r);
        bus.close();
      }
    }
    h.lost.store(lost, r);
    next += period_ns;
    sleep_until(next);
  }
  h.connected.store(false, r);
}

}  // namespace hesa::imu
