// Device-file load time: the default file, and the worst shapes the size cap (1 MiB) and the
// depth cap allow, which bound the parse time of any input (`hesa config check` on a hostile
// file). Run: build/release/tests/bench/config/bench_config
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "apps/support/hesa_config.hpp"
#include "config/loader.hpp"

namespace {

std::string default_file() {
  std::ifstream in(std::string(HESA_SOURCE_DIR) + "/config/hesa.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Repeats `unit` after `head` until just under the size cap.
std::string fill(const std::string& head, const std::string& unit, const std::string& tail) {
  std::string s = head;
  while (s.size() + unit.size() + tail.size() < hesa::config::kMaxFileBytes) s += unit;
  return s + tail;
}

void run(benchmark::State& state, const std::string& text, bool must_load) {
  auto config = std::make_unique<hesa::HesaConfig>();
  hesa::schema::Section root;
  hesa::describe(root, *config);
  for (auto _ : state) {
    bool loaded = true;
    try {
      hesa::config::load_string(text, "bench.yaml", root);
    } catch (const hesa::config::ConfigError&) {
      loaded = false;
    }
    if (loaded != must_load) {
      state.SkipWithError("unexpected load result");
      break;
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["file_bytes"] = static_cast<double>(text.size());
}

void BM_load_default_file(benchmark::State& state) { run(state, default_file(), true); }
BENCHMARK(BM_load_default_file)->Unit(benchmark::kMicrosecond);

// 1 MiB of one flow sequence: the whole tree is built, then the unknown key is refused.
void BM_refuse_1MiB_flow_sequence(benchmark::State& state) {
  run(state, fill("x: [", "1, ", "1]\n"), false);
}
BENCHMARK(BM_refuse_1MiB_flow_sequence)->Unit(benchmark::kMillisecond);

// 1 MiB of distinct unknown keys at the top level: tree built, first key refused.
void BM_refuse_1MiB_block_map(benchmark::State& state) {
  std::string s;
  for (int i = 0; s.size() < hesa::config::kMaxFileBytes - 32; ++i) {
    s += "key_" + std::to_string(i) + ": 1\n";
  }
  run(state, s, false);
}
BENCHMARK(BM_refuse_1MiB_block_map)->Unit(benchmark::kMillisecond);

// 1 MiB of duplicated keys inside the safety section: refused at the first duplicate.
void BM_refuse_1MiB_duplicates(benchmark::State& state) {
  run(state, fill("hesa_config_version: 1\nsafety:\n", "  torque_max_nm: 12\n", ""), false);
}
BENCHMARK(BM_refuse_1MiB_duplicates)->Unit(benchmark::kMillisecond);

// 1 MiB of nesting: refused at depth 16 while parsing.
void BM_refuse_1MiB_nesting(benchmark::State& state) { run(state, fill("x: ", "[", ""), false); }
BENCHMARK(BM_refuse_1MiB_nesting)->Unit(benchmark::kMicrosecond);

// 1 MiB of comment and one long scalar: byte checks and scanner only.
void BM_refuse_1MiB_long_scalar(benchmark::State& state) {
  run(state, fill("x: ", "a", "\n"), false);
}
BENCHMARK(BM_refuse_1MiB_long_scalar)->Unit(benchmark::kMillisecond);

}  // namespace
