// Closed-loop simulation tests: the default scenario reaches assist and stays fault-free; a
// replay of the raw log and tick log a `hesa sim` run wrote reproduces its torques exactly
// (S33); counted heap allocations of Cycle::step over 10^5 ticks; an injected fault zeroes
// both hips within one tick of its detection and stays latched (S13, S14).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "apps/support/hesa_config.hpp"
#include "apps/support/replay.hpp"
#include "apps/support/setup.hpp"
#include "apps/support/sim_runner.hpp"
#include "controller/cycle.hpp"
#include "sim/generator.hpp"
#include "sim/scenario.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hesa {
namespace {

const std::string kConfig = std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml";

std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("hesa_test_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

TEST(SimLoop, DefaultScenarioAssistsWithoutFault) {
  const HesaConfig config = load_hesa_config(kConfig);
  SimOptions o;
  o.scenario = "default_30s";
  double peak = 0.0;
  std::uint64_t ticks = 0;
  o.on_tick = [&](const TickOutput& t, const sim::BodyTruth&) {
    ++ticks;
    for (const auto& l : t.legs) peak = std::max(peak, std::abs(l.torque_command_nm));
  };
  const SimResult r = run_sim(config, o);
  EXPECT_TRUE(r.faults_seen.none()) << r.first_refusal;
  EXPECT_GT(r.assist_ticks, 5u * 500u)
      << "at least 5 s of assistance; refusal: " << r.first_refusal;
  EXPECT_GT(peak, 1.0) << "assistance must actually push";
  EXPECT_LE(peak, config.safety.torque_max_nm);
  EXPECT_EQ(ticks, r.ticks);
}

TEST(SimLoop, S33_ReplayOfSimLogsReproducesTorquesExactly) {
  const HesaConfig config = load_hesa_config(kConfig);
  const auto dir = temp_dir("s33");
  SimOptions o;
  o.scenario = "default_30s";
  o.raw_log_path = (dir / "raw.csv").string();
  o.tick_log_path = (dir / "ticks.csv").string();
  std::vector<std::array<double, 2>> sim_torque;
  o.on_tick = [&](const TickOutput& t, const sim::BodyTruth&) {
    sim_torque.push_back({t.legs[0].torque_command_nm, t.legs[1].torque_command_nm});
  };
  const SimResult r = run_sim(config, o);
  ASSERT_GT(r.assist_ticks, 0u);

  ReplayOptions ro;
  ro.tick_log = o.tick_log_path;
  std::vector<std::array<double, 2>> replay_torque;
  ro.on_tick = [&](const TickOutput& t) {
    replay_torque.push_back({t.legs[0].torque_command_nm, t.legs[1].torque_command_nm});
  };
  (void)run_replay(config, o.raw_log_path, "", ro);
  ASSERT_EQ(replay_torque.size(), sim_torque.size());
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < sim_torque.size(); ++i) {
    for (int s = 0; s < 2; ++s) {
      ASSERT_EQ(replay_torque[i][static_cast<std::size_t>(s)],
                sim_torque[i][static_cast<std::size_t>(s)])
          << "tick " << i << " side " << s;
      nonzero += sim_torque[i][static_cast<std::size_t>(s)] != 0.0;
    }
  }
  EXPECT_GT(nonzero, 1000u);
}

TEST(SimLoop, S13_InjectedFaultZeroesBothHipsAndLatches) {
  const HesaConfig config = load_hesa_config(kConfig);
  SimOptions o;
  o.scenario = "default_30s";
  o.faults.push_back(sim::parse_fault_spec("imu_dropout@18+0.5:thigh_left"));
  double detect_t = -1.0;
  bool nonzero_after = false;
  bool left_fault = false;
  o.on_tick = [&](const TickOutput& t, const sim::BodyTruth& truth) {
    if (t.faults.test(Fault::kImuStale) && detect_t < 0) detect_t = truth.time_s;
    if (detect_t >= 0) {
      if (t.legs[0].torque_command_nm != 0.0 || t.legs[1].torque_command_nm != 0.0) {
        nonzero_after = true;
      }
      if (t.mode != Mode::kFault) left_fault = true;
    }
  };
  (void)run_sim(config, o);
  ASSERT_GT(detect_t, 18.0);
  EXPECT_LE(detect_t - 18.0, config.safety.stream_timeout_s + 0.005);
  EXPECT_FALSE(nonzero_after);
  EXPECT_FALSE(left_fault) << "no automatic restart (S14)";
}

// S23 on every device, the torso included: its stream arrives at the tick rate, so jitter leaves
// some ticks without a torso sample, and those must not restart the sustain timer.
TEST(SimLoop, S23_ChipDisagreementOnEveryDeviceLatchesWithinItsTime) {
  const HesaConfig config = load_hesa_config(kConfig);
  for (const char* device : {"torso", "thigh_left", "thigh_right"}) {
    SimOptions o;
    o.scenario = "default_30s";
    o.stop_at_s = 14.0;
    o.faults.push_back(sim::parse_fault_spec(std::string("chip_disagreement@12:") + device));
    double detect_t = -1.0;
    bool nonzero_after = false;
    o.on_tick = [&](const TickOutput& t, const sim::BodyTruth& truth) {
      if (t.faults.test(Fault::kChipDisagreement) && detect_t < 0) detect_t = truth.time_s;
      if (detect_t >= 0 &&
          (t.legs[0].torque_command_nm != 0.0 || t.legs[1].torque_command_nm != 0.0)) {
        nonzero_after = true;
      }
    };
    (void)run_sim(config, o);
    ASSERT_GT(detect_t, 12.0) << device << ": chip_disagreement never latched";
    EXPECT_LE(detect_t - 12.0, config.safety.chip_disagreement_time_s + 0.01) << device;
    EXPECT_FALSE(nonzero_after) << device;
  }
}

TEST(Cycle, NoHeapAllocationOver100kTicks) {
  const HesaConfig config = load_hesa_config(kConfig);
  const auto cc = make_cycle_config(config, SampleUnits::kRaw, std::nullopt);
  controller::Cycle cycle(cc);
  sim::GeneratorConfig gc;
  gc.rate_hz = static_cast<double>(config.control.rate_hz);
  sim::Generator gen(gc, *sim::preset_scenario("default_30s"), 3);
  auto in = std::make_unique<TickInput>();
  auto out = std::make_unique<TickOutput>();
  bool seen_standby = false;
  auto tick = [&] {
    const auto& s = gen.step();
    *in = TickInput{};
    in->stamp_ns = gen.stamp_ns();
    for (std::size_t i = 0; i < s.count; ++i) {
      auto& b = in->devices[index(s.samples[i].device)];
      b.samples[b.count++] = s.samples[i];
    }
    in->op.link_alive = true;
    in->op.assist = seen_standby;
    for (auto& a : in->actuators) {
      a.present = true;
      a.fresh = true;
      a.stamp_ns = in->stamp_ns;
      a.enabled = out->drives_enabled;
      a.temperature_c = 30.0;
    }
    in->actuators[0].torque_nm = out->legs[0].torque_command_nm;
    in->actuators[1].torque_nm = out->legs[1].torque_command_nm;
    cycle.step(*in, *out);
    seen_standby = seen_standby || out->mode == Mode::kStandby;
  };
  for (int i = 0; i < 2000; ++i) tick();  // start-up
  ASSERT_EQ(hesa::test::count_probe_allocation(), 1u) << "the allocation counter is not live";
  const hesa::test::AllocationCounter allocations;
  for (int i = 0; i < 100000; ++i) tick();
  EXPECT_EQ(allocations.count(), 0u);
}

}  // namespace
}  // namespace hesa
