#include "safety/device_monitor.hpp"

#include <cmath>

#include "common/units.hpp"

namespace hesa::safety {

namespace {

std::array<double, 12> values_of(const DeviceSample& s) noexcept {
  std::array<double, 12> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    v[i] = s.chip1.accel[i];
    v[3 + i] = s.chip1.gyro[i];
    v[6 + i] = s.has_chip2 ? s.chip2.accel[i] : 0.0;
    v[9 + i] = s.has_chip2 ? s.chip2.gyro[i] : 0.0;
  }
  return v;
}

// S19, S20, S21 and validity of one sample, against the previous one.
void check_sample(const DeviceSample& s, std::uint8_t index, std::int64_t tick_stamp_ns,
                  std::int64_t jump_limit_ns, std::uint32_t burst_limit, std::int64_t stuck_limit,
                  DeviceMonitorState& st, DeviceVerdict& v) noexcept {
  const auto values = values_of(s);
  bool finite = true;
  for (double x : values) finite = finite && std::isfinite(x);
  bool stamp_ok = true;
  // S19: against the previous sample, or for the first one against the tick's own time.
  const std::int64_t reference = st.have_previous ? st.previous_stamp_ns : tick_stamp_ns;
  const std::int64_t step_ns = s.stamp_ns - reference;
  if ((st.have_previous && step_ns < 0) || step_ns > jump_limit_ns ||
      (!st.have_previous && -step_ns > jump_limit_ns)) {
    stamp_ok = false;
    if (!v.bad_timestamp) v.bad_timestamp_sample = index;
    v.bad_timestamp = true;
    v.bad_timestamp_step_s = ns_to_s(step_ns);
    ++st.invalid_stamps_total;
  }
  if (st.have_previous) {
    // S20: seq wraps 65535 -> 0; a repeated or backward seq shows as a huge gap.
    const auto gap = static_cast<std::uint16_t>(s.seq - st.previous_seq - 1u);
    st.lost_samples_total += gap;
    if (gap > v.largest_gap) {
      v.largest_gap = gap;
      if (gap > burst_limit) v.sample_loss_sample = index;
    }
    if (gap > burst_limit) v.sample_loss = true;
    // S21: every axis of every chip equal to the previous sample.
    if (values == st.previous_values) {
      ++st.stuck_run;
    } else {
      st.stuck_run = 1;
    }
  } else {
    st.stuck_run = 1;
  }
  if (st.stuck_run == stuck_limit) v.stuck_sample = index;
  if (!finite && !v.non_finite) v.non_finite_sample = index;
  if (!finite) v.non_finite = true;
  st.have_previous = true;
  st.previous_stamp_ns = s.stamp_ns;
  st.previous_seq = s.seq;
  st.previous_values = values;
  if (stamp_ok && finite) {
    st.seen = true;
    st.last_valid_stamp_ns = s.stamp_ns;
  }
}

}  // namespace

DeviceMonitor::DeviceMonitor(const SafetyConfig& c, double period_s) noexcept
    : period_s_(period_s),
      stream_timeout_ns_(s_to_ns(c.stream_timeout_s)),
      jump_limit_ns_(s_to_ns(c.timestamp_jump_limit_s)),
      burst_limit_(static_cast<std::uint32_t>(c.lost_samples_burst_limit)),
      stuck_limit_(c.stuck_samples_limit),
      saturation_share_limit_(c.saturation_share_limit),
      disagreement_accel_m_s2_(c.chip_disagreement_accel_m_s2),
      disagreement_gyro_rad_s_(deg_to_rad(c.chip_disagreement_gyro_deg_s)),
      disagreement_time_s_(c.chip_disagreement_time_s),
      quaternion_norm_error_limit_(c.quaternion_norm_error_limit),
      window_(period_s, 1.0) {}

// rt-safe
void DeviceMonitor::update(const DeviceBatch& batch, const DeviceHealth& health,
                           std::int64_t tick_stamp_ns, bool armed, DeviceMonitorState& st,
                           DeviceVerdict& v) const noexcept {
  v = DeviceVerdict{};
  const std::size_t count = batch.count <= kMaxSamplesPerTick ? batch.count : kMaxSamplesPerTick;
  st.lost_samples_total += batch.dropped;
  for (std::size_t k = 0; k < count; ++k) {
    const auto index = static_cast<std::uint8_t>(k);
    check_sample(batch.samples[k], index, tick_stamp_ns, jump_limit_ns_, burst_limit_, stuck_limit_,
                 st, v);
    v.last_sample = index;
  }
  v.stuck = st.stuck_run >= stuck_limit_;
  if (v.stuck && v.stuck_sample == kNoSample) v.stuck_sample = v.last_sample;

  // S12: age of the newest valid sample.
  if (st.seen) {
    v.age_s = ns_to_s(tick_stamp_ns - st.last_valid_stamp_ns);
    v.fresh = tick_stamp_ns - st.last_valid_stamp_ns <= stream_timeout_ns_;
  } else {
    v.age_s = INFINITY;
    v.fresh = false;
  }
  v.stale = (armed || st.seen) && !v.fresh;

  // S22: share of saturated samples over the last second (judged once a second has passed).
  const std::uint64_t saturated =
      health.saturated_samples <= count ? health.saturated_samples : count;
  window_.add(saturated, count, st.saturation);
  const auto den = WindowCounter::denominator_sum(st.saturation);
  if (den > 0) {
    v.saturation_share =
        static_cast<double>(WindowCounter::numerator_sum(st.saturation)) / static_cast<double>(den);
  }
  v.saturated = window_.full(st.saturation) && v.saturation_share > saturation_share_limit_;

  // S23: sustained disagreement; non-finite magnitudes count as disagreeing. A tick that brings
  // no sample of this device brings no new evidence: the verdict of its last samples holds and
  // its time runs on. Otherwise a stream at the tick rate whose jitter leaves some ticks empty
  // would restart the timer on every empty tick and never fault. A stream that stops is S12's.
  if (count > 0) {
    st.disagreement_accel_m_s2 = health.chip_disagreement_accel_m_s2;
    st.disagreement_gyro_rad_s = health.chip_disagreement_gyro_rad_s;
  }
  v.disagreement_accel_m_s2 = st.disagreement_accel_m_s2;
  v.disagreement_gyro_rad_s = st.disagreement_gyro_rad_s;
  v.disagreement_warning = !(st.disagreement_accel_m_s2 <= disagreement_accel_m_s2_) ||
                           !(st.disagreement_gyro_rad_s <= disagreement_gyro_rad_s_);
  if (v.disagreement_warning) {
    st.disagreement_time_s += period_s_;
  } else {
    st.disagreement_time_s = 0.0;
  }
  // Half a period of slack so that "for 50 ms" at T = 1 ms means the 50th tick.
  v.disagreement = st.disagreement_time_s >= disagreement_time_s_ - 0.5 * period_s_;

  // S24: finite unit quaternion and the estimator's gravity plausibility.
  if (health.orientation_initialised) {
    const auto& q = health.orientation_wxyz;
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    v.quaternion_norm_error = std::fabs(norm - 1.0);
    v.orientation_invalid =
        !(v.quaternion_norm_error <= quaternion_norm_error_limit_) || !health.orientation_plausible;
  }
}

}  // namespace hesa::safety
