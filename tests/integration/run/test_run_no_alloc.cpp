// After start-up the control thread's loop body (ControlLoop::tick: simulated wearer and
// drives, the Cycle, the command stage, the snapshot push) makes no heap allocation. Counted
// with a replaced global operator new over many ticks in simulated time (no clock, no threads).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "apps/support/hesa_config.hpp"
#include "apps/support/runner.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  const auto al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

TEST(RunLoop, TickMakesNoHeapAllocationAfterStartUp) {
  const hesa::HesaConfig config = hesa::load_hesa_config(HESA_SOURCE_DIR "/config/hesa.yaml");
  hesa::RunOptions options;
  options.config_path = "config/hesa.yaml";
  auto loop = std::make_unique<hesa::ControlLoop>(config, options);
  loop->start_devices();
  const std::int64_t period_ns = 2'000'000;
  hesa::dds::LoopStatsValues stats;
  hesa::RunSnapshot s;
  std::int64_t now = 1'000'000'000;
  const auto run = [&](int ticks, bool release) {
    for (int k = 0; k < ticks; ++k) {
      loop->tick(now, 1 + (k % 97 == 0 ? 1 : 0), k % 97 == 0, release, stats);
      while (loop->queue().try_pop(s)) {
      }
      now += period_ns;
    }
  };
  run(500, false);  // start-up: first ticks may touch lazily built state
  g_allocations = 0;
  g_counting = true;
  run(15000, false);  // 30 s: calibration, walking, assist
  const hesa::Mode mode_assist = loop->last_output().mode;
  run(1000, true);    // wind-down
  loop->disable_drives(now);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0u);
  EXPECT_EQ(loop->ticks(), 16500u);
  // The loop did real work: the simulated wearer reached assistance.
  EXPECT_EQ(mode_assist, hesa::Mode::kAssist);
  EXPECT_NE(loop->last_output().mode, hesa::Mode::kAssist);
}
