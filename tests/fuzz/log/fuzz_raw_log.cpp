// libFuzzer target for the raw-log v1 reader (from memory). Any input is read or refused with
// FormatError; anything else (another exception, a crash, an ASan report, a hang caught by
// -timeout) is a finding. An accepted input must round-trip: written back with RawLogWriter and
// read again, it gives bit-identical samples and the same header.
//
// The recovery path (S32) too: the same input read in torn-tail mode (a recording cut by a
// crash) gives the strict reader's rows, and differs from it only where the strict reader
// refused the torn last line; no accepted row steps back in time or jumps by more than 60 s
// (a corrupt time stamp).
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "drivers/log/raw_log.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_raw_log: %s\n%s\n", what, detail.c_str());
  std::abort();
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_chip(const hesa::ChipReading& a, const hesa::ChipReading& b) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!same_bits(a.accel[i], b.accel[i]) || !same_bits(a.gyro[i], b.gyro[i])) return false;
  }
  return same_bits(a.temperature, b.temperature);
}

// The writer puts units and ranges first: compare metadata regardless of order.
std::vector<std::pair<std::string, std::string>> sorted(const hesa::log::Metadata& m) {
  auto e = m.entries;
  std::sort(e.begin(), e.end());
  return e;
}

}  // namespace

namespace {

/// Rows read by the streaming reader until the end or a FormatError; `torn` its torn line.
struct Streamed {
  std::size_t rows = 0;
  bool refused = false;
  std::size_t torn = 0;
};

Streamed stream(std::string_view text, bool tolerate) {
  Streamed r;
  hesa::log::RawLogReader reader;
  try {
    reader.open_string(text, "fuzz-input");
    reader.tolerate_torn_tail(tolerate);
    hesa::DeviceSample s;
    std::int64_t last = 0;
    while (reader.next(s)) {
      if (r.rows > 0 && (s.stamp_ns < last ||
                         static_cast<std::uint64_t>(s.stamp_ns) - static_cast<std::uint64_t>(last) >
                             60'000'000'000ULL)) {
        finding("an accepted row steps back or jumps more than 60 s", std::to_string(s.stamp_ns));
      }
      last = s.stamp_ns;
      ++r.rows;
    }
  } catch (const hesa::log::FormatError&) {
    r.refused = true;
  } catch (const std::exception& e) {
    finding("unexpected exception type (streaming)", e.what());
  }
  r.torn = reader.torn_line();
  return r;
}

void check_recovery(std::string_view text) {
  const Streamed strict = stream(text, false);
  const Streamed tolerant = stream(text, true);
  if (strict.torn != 0) finding("torn line reported without torn-tail mode", "");
  if (!strict.refused) {
    if (tolerant.refused || tolerant.torn != 0 || tolerant.rows != strict.rows) {
      finding("torn-tail mode changed an accepted file", std::string(text));
    }
    return;
  }
  if (tolerant.torn != 0) {
    // The strict reader refused the cut line itself, after the same rows.
    if (tolerant.refused || tolerant.rows != strict.rows) {
      finding("torn-tail mode read other rows than the strict reader before the cut",
              std::string(text));
    }
  } else if (!tolerant.refused || tolerant.rows != strict.rows) {
    finding("torn-tail mode accepted a file refused for another reason", std::string(text));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check_recovery(text);
  hesa::log::RawLog log;
  try {
    log = hesa::log::read_raw_log_from_string(text, "fuzz-input");
  } catch (const hesa::log::FormatError& e) {
    if (e.file() != "fuzz-input") finding("FormatError without the source name", e.what());
    return 0;
  } catch (const std::exception& e) {
    finding("unexpected exception type", e.what());
  }
  // Accepted: write it back and read it again.
  hesa::log::RawLogWriterConfig cfg;
  cfg.units = log.header.units;
  cfg.accel_range_g = log.header.accel_range_g;
  cfg.gyro_range_dps = log.header.gyro_range_dps;
  for (const auto& [k, v] : log.header.metadata.entries) {
    if (k != "units" && k != "accel_range_g" && k != "gyro_range_dps")
      cfg.metadata.emplace_back(k, v);
  }
  std::string written;
  try {
    std::ostringstream os;
    hesa::log::RawLogWriter w(os, cfg);
    for (const auto& s : log.samples) w.write(s);
    w.flush();
    written = os.str();
  } catch (const std::exception& e) {
    finding("accepted log cannot be written back", e.what());
  }
  hesa::log::RawLog again;
  try {
    again = hesa::log::read_raw_log_from_string(written, "rewritten");
  } catch (const std::exception& e) {
    finding("rewritten log refused", std::string(e.what()) + "\n" + written);
  }
  if (again.samples.size() != log.samples.size() || again.header.units != log.header.units ||
      again.header.accel_range_g != log.header.accel_range_g ||
      again.header.gyro_range_dps != log.header.gyro_range_dps ||
      sorted(again.header.metadata) != sorted(log.header.metadata)) {
    finding("round trip changed the header or the row count", written);
  }
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    const auto& a = log.samples[i];
    const auto& b = again.samples[i];
    if (a.stamp_ns != b.stamp_ns || a.seq != b.seq || a.device != b.device ||
        a.has_chip2 != b.has_chip2 || !same_chip(a.chip1, b.chip1) ||
        (a.has_chip2 && !same_chip(a.chip2, b.chip2))) {
      finding("round trip changed a row", std::to_string(i) + "\n" + written);
    }
  }
  return 0;
}
