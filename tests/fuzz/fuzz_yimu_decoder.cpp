// libFuzzer target for the yIMU stream decoder (SAFETY.md: parsers are fuzzed). The input is
// split into feed() calls of varying size (taken from the first byte). Invariants checked:
// the decoder never crashes or loops forever, never buffers more than it can hold, and every
// frame it returns (from next() or from release_held() when the stream pauses) re-encodes to
// bytes that occur in the input with a valid CRC computed by an independent bitwise
// CRC-16/CCITT-FALSE: it never accepts a frame with a bad CRC.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "drivers/imu/yimu_decoder.hpp"
#include "drivers/imu/yimu_protocol.hpp"

namespace {

std::uint16_t crc_bitwise(const std::uint8_t* p, std::size_t n) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t k = 0; k < n; ++k) {
    crc = static_cast<std::uint16_t>(crc ^ (p[k] << 8));
    for (int i = 0; i < 8; ++i) {
      crc = (crc & 0x8000) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                                : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hesa::imu;
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  const std::uint8_t* in = data + 1;
  const std::size_t n = size - 1;
  YimuDecoder decoder;
  std::size_t at = 0;
  std::uint64_t frames = 0;
  std::uint64_t frame_bytes = 0;
  YimuFrame frame;
  std::array<std::uint8_t, kMaxFrameBytes> enc{};
  std::uint64_t rounds = 0;
  while (at < n) {
    const std::size_t want = std::min(chunk, n - at);
    const std::size_t took = decoder.feed(std::span<const std::uint8_t>(in + at, want));
    check(took > 0);  // next() drained the buffer last round, so there is always room
    at += took;
    check(decoder.buffered() <= YimuDecoder::kBufferBytes);
    while (decoder.next(frame)) {
      ++frames;
      const std::size_t len = encode(frame, enc);
      check(len == frame_length(frame.has_chip2()));
      frame_bytes += len;
      // The accepted frame's CRC, recomputed independently, is the one on the wire ...
      check(crc_bitwise(enc.data() + kLengthOffset, len - kLengthOffset - kCrcBytes) ==
            static_cast<std::uint16_t>((enc[len - 2] << 8) | enc[len - 1]));
      // ... and the frame's exact bytes were in the input (it was not invented).
      const std::uint8_t* end = in + at;
      check(std::search(in, end, enc.data(), enc.data() + len) != end);
    }
    // Whatever is left is one incomplete candidate, or one complete CRC-valid candidate held
    // for the look-ahead bytes that tell whether a frame header starts at its last byte.
    check(decoder.buffered() <= YimuDecoder::kMaxPendingBytes);
    check(decoder.holding() || decoder.buffered() < kMaxFrameBytes);
    check(!decoder.holding() || decoder.buffered() >= kMinFrameBytes);
    // Every other round the stream "goes quiet" here and a held frame is released.
    if (++rounds % 2 == 0) {
      while (decoder.release_held(frame)) {
        ++frames;
        const std::size_t len = encode(frame, enc);
        frame_bytes += len;
        check(crc_bitwise(enc.data() + kLengthOffset, len - kLengthOffset - kCrcBytes) ==
              static_cast<std::uint16_t>((enc[len - 2] << 8) | enc[len - 1]));
        const std::uint8_t* end = in + at;
        check(std::search(in, end, enc.data(), enc.data() + len) != end);
      }
      check(!decoder.holding());
    }
  }
  const DecoderStats& s = decoder.stats();
  check(s.frames == frames);
  // Every input byte is in a returned frame, a dropped duplicate, skipped, or still buffered.
  const std::uint64_t rest = n - frame_bytes - s.skipped_bytes - decoder.buffered();
  check(frame_bytes + s.skipped_bytes + decoder.buffered() <= n);
  check(rest >= s.duplicates * kMinFrameBytes && rest <= s.duplicates * kMaxFrameBytes);
  return 0;
}
