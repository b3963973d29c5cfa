// replay-out v1: golden rows from a TickOutput, exact torque round trip (S33), empty cells.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "common/units.hpp"
#include "drivers/log/replay_out.hpp"

namespace hesa::log {
namespace {

TickOutput sample_tick() {
  TickOutput t;
  t.tick = 42;
  t.stamp_ns = 1'234'000'000;
  t.mode = Mode::kAssist;
  LegState& l = t.legs[index(Side::kLeft)];
  l.present = true;
  l.angles_valid = true;
  l.hip_flexion_rad = 0.5;  // 0.5 · (180/π) = 28.64788975654116 (Python repr)
  l.hip_adduction_rad = deg_to_rad(-2.5);
  l.hip_internal_rotation_rad = 0.0;
  l.hip_flexion_velocity_rad_s = deg_to_rad(90.0);
  l.walking = true;
  l.phase_valid = true;
  l.gait_phase = 0.25;
  l.torque_command_nm = 3.0000000000000004;  // needs all 17 digits
  LegState& r = t.legs[index(Side::kRight)];
  r.present = true;
  r.angles_valid = true;
  r.hip_flexion_rad = deg_to_rad(-10.0);
  r.walking = false;
  r.phase_valid = true;  // valid but not walking: still written empty
  r.gait_phase = 0.9;
  r.torque_command_nm = -0.0;
  return t;
}

TEST(ReplayOut, GoldenRow) {
  TickOutput t = sample_tick();
  EXPECT_EQ(format_replay_row(t),
            "1234000000,assist,," +
                std::string("28.64788975654116,-2.5,0,90,0.25,1,3.0000000000000004,") +
                "-10,0,0,0,,0,-0");
  t.mode = Mode::kFault;
  t.faults.set(Fault::kImuStale);
  t.faults.set(Fault::kEmergencyStop);
  t.legs[index(Side::kRight)].present = false;
  t.legs[index(Side::kLeft)].angles_valid = false;
  EXPECT_EQ(format_replay_row(t),
            "1234000000,fault,imu_stale|emergency_stop,,,,,0.25,1,3.0000000000000004,,,,,,,");
}

TEST(ReplayOut, HeaderIsTheSpecsColumns) {
  std::ostringstream os;
  ReplayOutWriter w(os, {{"config", "config/hesa.yaml"}});
  w.flush();
  EXPECT_EQ(os.str(),
            "# hesa replay-out v1\n# config: config/hesa.yaml\n"
            "t_ns,mode,faults,left_hip_flexion_deg,left_hip_adduction_deg,"
            "left_hip_internal_rotation_deg,left_hip_flexion_velocity_deg_s,left_gait_phase,"
            "left_walking,left_torque_command_nm,right_hip_flexion_deg,right_hip_adduction_deg,"
            "right_hip_internal_rotation_deg,right_hip_flexion_velocity_deg_s,right_gait_phase,"
            "right_walking,right_torque_command_nm\n");
}

TEST(ReplayOut, RoundTripTorqueBitExactAndCellsAsWritten) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> torque(-40.0, 40.0);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  std::uniform_real_distribution<double> phase(0.0, 1.0);
  std::vector<TickOutput> ticks;
  for (int k = 0; k < 3000; ++k) {
    TickOutput t;
    t.stamp_ns = 1'000'000LL * k;
    t.mode = static_cast<Mode>(static_cast<std::size_t>(k) % kModeCount);
    t.faults = FaultSet(static_cast<std::uint64_t>(rng() & ((1ull << kFaultBitCount) - 1)));
    for (std::size_t s = 0; s < kSideCount; ++s) {
      LegState& l = t.legs[s];
      l.present = (k + static_cast<int>(s)) % 7 != 0;
      l.angles_valid = k % 5 != 1;
      l.hip_flexion_rad = angle(rng);
      l.hip_adduction_rad = angle(rng);
      l.hip_internal_rotation_rad = angle(rng);
      l.hip_flexion_velocity_rad_s = 10 * angle(rng);
      l.walking = k % 3 != 0;
      l.phase_valid = k % 11 != 0;
      l.gait_phase = phase(rng);
      l.torque_command_nm = torque(rng);
    }
    ticks.push_back(t);
  }
  std::ostringstream os;
  ReplayOutWriter w(os);
  for (const auto& t : ticks) w.write(t);
  w.flush();
  const ReplayOut f = read_replay_out_from_string(os.str(), "replay.csv");
  ASSERT_EQ(f.rows.size(), ticks.size());
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const TickOutput& t = ticks[k];
    const ReplayRow& r = f.rows[k];
    ASSERT_EQ(r.t_ns, t.stamp_ns);
    ASSERT_EQ(r.mode, t.mode);
    ASSERT_EQ(r.faults, t.faults);
    for (std::size_t s = 0; s < kSideCount; ++s) {
      const LegState& l = t.legs[s];
      const ReplaySide& side = r.sides[s];
      ASSERT_EQ(side.present, l.present) << k;
      if (!l.present) continue;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(side.torque_command_nm),
                std::bit_cast<std::uint64_t>(l.torque_command_nm))
          << k;
      EXPECT_EQ(side.walking, l.walking);
      EXPECT_EQ(side.gait_phase.has_value(), l.walking && l.phase_valid) << k;
      if (side.gait_phase) {
        EXPECT_EQ(*side.gait_phase, l.gait_phase);
      }
      ASSERT_EQ(side.hip_flexion_deg.has_value(), l.angles_valid);
      if (l.angles_valid) {
        EXPECT_EQ(*side.hip_flexion_deg, rad_to_deg(l.hip_flexion_rad));
        EXPECT_EQ(*side.hip_adduction_deg, rad_to_deg(l.hip_adduction_rad));
        EXPECT_EQ(*side.hip_internal_rotation_deg, rad_to_deg(l.hip_internal_rotation_rad));
        EXPECT_EQ(*side.hip_flexion_velocity_deg_s, rad_to_deg(l.hip_flexion_velocity_rad_s));
      }
    }
  }
}

TEST(ReplayOut, NonFiniteValueIsRefusedNotWritten) {
  TickOutput t = sample_tick();
  t.legs[0].torque_command_nm = std::numeric_limits<double>::quiet_NaN();
  std::ostringstream os;
  ReplayOutWriter w(os);
  EXPECT_THROW(w.write(t), std::invalid_argument);
  w.flush();
  EXPECT_EQ(read_replay_out_from_string(os.str(), "x").rows.size(), 0u);
  t.legs[0].torque_command_nm = 0.0;
  t.legs[1].hip_adduction_rad = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)format_replay_row(t), std::invalid_argument);
  t.legs[1].angles_valid = false;  // not written, so not checked
  EXPECT_NO_THROW((void)format_replay_row(t));
}

TEST(ReplayOut, FaultNamesJoinedLowestBitFirst) {
  FaultSet f;
  EXPECT_EQ(format_faults(f), "");
  f.set(Fault::kCanFrameRejected);
  f.set(Fault::kTorqueNonFinite);
  EXPECT_EQ(format_faults(f), "torque_non_finite|can_frame_rejected");
}

}  // namespace
}  // namespace hesa::log
