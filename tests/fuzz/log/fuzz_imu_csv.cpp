// libFuzzer target for the other text-format readers, all from memory: imu-csv v1, the
// orientation output, the BROAD truth layout, replay-out v1, and `hesa phase`'s angle file and
// phase output. Each input is given to every
// reader: it is read or refused with FormatError, nothing else. An accepted imu-csv input must
// round-trip bit-exactly through ImuCsvWriter.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <string_view>

#include "drivers/log/angle_csv.hpp"
#include "drivers/log/imu_csv.hpp"
#include "drivers/log/replay_out.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_imu_csv: %s\n%s\n", what, detail.c_str());
  std::abort();
}

template <typename Fn>
bool accepts(const char* reader, Fn&& fn) {
  try {
    fn();
    return true;
  } catch (const hesa::log::FormatError& e) {
    if (e.file() != "fuzz-input") finding("FormatError without the source name", e.what());
    return false;
  } catch (const std::exception& e) {
    finding(reader, e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  using namespace hesa::log;
  ImuCsv imu;
  if (accepts("imu-csv: unexpected exception",
              [&] { imu = read_imu_csv_from_string(text, "fuzz-input"); })) {
    std::ostringstream os;
    try {
      ImuCsvWriter w(os, imu.header.metadata.entries);
      for (const auto& s : imu.samples) w.write(s);
      w.flush();
    } catch (const std::exception& e) {
      finding("accepted imu-csv cannot be written back", e.what());
    }
    ImuCsv again;
    try {
      again = read_imu_csv_from_string(os.str(), "rewritten");
    } catch (const std::exception& e) {
      finding("rewritten imu-csv refused", e.what());
    }
    if (again.samples.size() != imu.samples.size()) finding("row count changed", os.str());
    for (std::size_t i = 0; i < imu.samples.size(); ++i) {
      const auto& a = imu.samples[i];
      const auto& b = again.samples[i];
      bool same = std::bit_cast<std::uint64_t>(a.t_s) == std::bit_cast<std::uint64_t>(b.t_s);
      for (std::size_t j = 0; j < 3; ++j) {
        same = same && std::bit_cast<std::uint64_t>(a.gyr_rad_s[j]) ==
                           std::bit_cast<std::uint64_t>(b.gyr_rad_s[j]);
        same = same && std::bit_cast<std::uint64_t>(a.acc_m_s2[j]) ==
                           std::bit_cast<std::uint64_t>(b.acc_m_s2[j]);
      }
      if (!same) finding("imu-csv round trip changed a row", os.str());
    }
  }
  (void)accepts("orientation: unexpected exception",
                [&] { (void)read_orientation_csv_from_string(text, "fuzz-input"); });
  (void)accepts("truth: unexpected exception",
                [&] { (void)read_truth_csv_from_string(text, "fuzz-input"); });
  (void)accepts("replay-out: unexpected exception",
                [&] { (void)read_replay_out_from_string(text, "fuzz-input"); });
  (void)accepts("angle file: unexpected exception",
                [&] { (void)read_angle_csv_from_string(text, "fuzz-input"); });
  (void)accepts("phase output: unexpected exception",
                [&] { (void)read_phase_csv_from_string(text, "fuzz-input"); });
  return 0;
}
