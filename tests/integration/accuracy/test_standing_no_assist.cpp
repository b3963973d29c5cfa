// No assistance while standing: 60 s of generated quiet standing with weight shifts (sim/ preset
// standing_60s_weight_shift: ±5 cm lateral pelvis shift every 8 s, sway, mounting <= 10 deg)
// through the closed-loop simulator (apps/support/sim_runner.hpp: the whole Cycle, the drives on
// the in-process CAN bus) with config/hesa.yaml, the strategy forced to hesa_phase and the
// operator asking for assistance from standby on: zero assist pulses, i.e. the gait logic never
// declares walking or a valid phase, and the strategy's desired torque stays exactly 0 on both
// legs on every tick. The command to the drives carries only the supervisor's S10 sign check
// (±sign_check_torque_nm for sign_check_duration_s per leg, before assist may start): that is
// a safety test torque, not assistance, and it is bounded here. Measured: the sign check does
// not pass while standing (the hip barely moves under 1 Nm), so the controller refuses assist
// and stays in standby; zero torque therefore also holds in the mode.
#include <gtest/gtest.h>

#include <cstdio>

#include "apps/support/hesa_config.hpp"
#include "apps/support/sim_runner.hpp"
#include "controller/assist_strategy.hpp"

namespace hesa::test {
namespace {

TEST(StandingNoAssist, SixtySecondsOfWeightShiftsGiveExactlyZeroTorque) {
  HesaConfig config = load_hesa_config(std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml");
  config.cycle.assist.strategy = controller::StrategyKind::kHesaPhase;
  SimOptions options;
  options.scenario = "standing_60s_weight_shift";
  options.assist = true;
  std::size_t ticks = 0, nonzero_desired = 0, nonzero_command = 0, walking = 0, phase_valid = 0,
              angle_ticks = 0;
  std::array<std::size_t, kModeCount> modes{};
  double max_adduction_change = 0;
  options.on_tick = [&](const TickOutput& out, const sim::BodyTruth& truth) {
    ++ticks;
    ++modes[static_cast<std::size_t>(out.mode)];
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const LegState& l = out.legs[s];
      if (l.torque_desired_nm != 0.0) ++nonzero_desired;
      if (l.torque_command_nm != 0.0) ++nonzero_command;
      if (l.walking) ++walking;
      if (l.phase_valid) ++phase_valid;
      if (l.angles_valid) ++angle_ticks;
      max_adduction_change =
          std::max(max_adduction_change, std::abs(truth.legs[s].hip_adduction_rad));
    }
  };
  const SimResult r = run_sim(config, options);
  std::printf(
      "standing_60s_weight_shift: %llu ticks, modes boot %zu calibrating %zu standby %zu "
      "assist %zu fault %zu; walking %zu, phase valid %zu, non-zero desired %zu, "
      "non-zero command %zu (leg-ticks); truth |adduction| up to %.2f deg; peak |torque| "
      "%.3g Nm; first refusal: %s\n",
      static_cast<unsigned long long>(r.ticks), modes[0], modes[1], modes[2], modes[3], modes[4],
      walking, phase_valid, nonzero_desired, nonzero_command,
      max_adduction_change * 57.29577951308232, r.peak_abs_torque_nm,
      r.first_refusal.empty() ? "none" : r.first_refusal.c_str());
  EXPECT_GE(ticks, 29000u);       // 60 s at 500 Hz
  EXPECT_GT(angle_ticks, ticks);  // both legs have angles for most of the run
  EXPECT_EQ(walking, 0u);
  EXPECT_EQ(phase_valid, 0u);
  EXPECT_EQ(nonzero_desired, 0u);
  // Only the S10 sign check: at most one window of sign_check_duration_s per leg (plus a tick
  // of ramp), never above sign_check_torque_nm.
  const double window_ticks =
      config.safety.sign_check_duration_s * static_cast<double>(config.control.rate_hz);
  EXPECT_LE(static_cast<double>(nonzero_command), 2.0 * (window_ticks + 2.0));
  EXPECT_LE(r.peak_abs_torque_nm, config.safety.sign_check_torque_nm + 1e-9);
  EXPECT_TRUE(r.faults_seen.none());
  EXPECT_GT(max_adduction_change, 0.5 / 57.3);  // the weight shifts did load the hips
}

}  // namespace
}  // namespace hesa::test
