// Reading a raw log in parallel: the text split at line boundaries into chunks, each read by
// its own RawLogReader on its own thread, the results joined in order (docs/log-formats.md).
#include <algorithm>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "drivers/log/mapped_file.hpp"
#include "drivers/log/raw_log.hpp"
#include "drivers/log/raw_log_time.hpp"

namespace hesa::log {

namespace {

/// What one chunk's reader found.
struct ChunkRead {
  std::vector<DeviceSample> samples;
  std::size_t lines = 0;  ///< lines of the chunk read (all of them unless error)
  std::optional<std::int64_t> first_t_ns, last_t_ns;
  std::exception_ptr error;  ///< a FormatError with chunk-relative line numbers
};

/// Reads `chunk`; reserves room for the rows of `reserve_bytes` of text (the first chunk
/// reserves for the whole file, so that the others are appended to it without a copy).
void read_chunk(const RawLogReader& parent, std::string_view chunk, std::optional<DeviceId> device,
                std::size_t reserve_bytes, ChunkRead& out) {
  RawLogReader reader;
  reader.open_chunk(parent, chunk);
  // Reserve from the first rows' length (reserved pages are only committed when written).
  const std::string_view head = chunk.substr(0, std::size_t{1} << 16);
  const auto head_lines = static_cast<std::size_t>(std::count(head.begin(), head.end(), '\n'));
  if (head_lines > 0) {
    out.samples.reserve(reserve_bytes / std::max<std::size_t>(1, head.size() / head_lines) + 1024);
  }
  try {
    DeviceSample s;
    if (device) {
      while (reader.next(s)) {
        if (s.device == *device) out.samples.push_back(s);
      }
    } else {
      while (reader.next(s)) out.samples.push_back(s);
    }
  } catch (const FormatError&) {
    out.error = std::current_exception();
  }
  out.lines = reader.line_number();
  out.first_t_ns = reader.first_t_ns();
  out.last_t_ns = reader.last_t_ns();
}

RawLog read_chunks(RawLogReader& reader, std::string_view text, const std::string& source_name,
                   std::optional<DeviceId> device, std::size_t threads,
                   std::size_t min_chunk_bytes) {
  RawLog log;
  log.header = reader.header();
  const std::size_t header_lines = reader.line_number();
  const std::string_view data = text.substr(static_cast<std::size_t>(reader.bytes_read()));
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  // Chunks end after a '\n' (the last one at the end of the text); small inputs stay whole.
  threads = std::max<std::size_t>(
      1, std::min(threads, data.size() / std::max<std::size_t>(1, min_chunk_bytes)));
  std::vector<std::string_view> chunks;
  std::size_t begin = 0;
  for (std::size_t t = 1; t < threads && begin < data.size(); ++t) {
    const std::size_t target = std::max(begin, data.size() * t / threads);
    const std::size_t nl = data.find('\n', target);
    if (nl == std::string_view::npos) break;
    chunks.push_back(data.substr(begin, nl + 1 - begin));
    begin = nl + 1;
  }
  chunks.push_back(data.substr(begin));
  std::vector<ChunkRead> parts(chunks.size());
  {
    std::vector<std::jthread> pool;
    for (std::size_t c = 1; c < chunks.size(); ++c) {
      pool.emplace_back(
          [&, c] { read_chunk(reader, chunks[c], device, chunks[c].size(), parts[c]); });
    }
    read_chunk(reader, chunks[0], device, data.size(), parts[0]);
  }  // joined
  // The first error in file order, with file line numbers, as the streaming reader reports it.
  std::size_t line_offset = header_lines;
  std::optional<std::int64_t> previous_t_ns;
  std::size_t total = 0;
  for (ChunkRead& part : parts) {
    if (previous_t_ns && part.first_t_ns &&
        (*part.first_t_ns < *previous_t_ns ||
         detail::gap_too_large(*previous_t_ns, *part.first_t_ns))) {
      // The chunk's first row goes back in time (or jumps ahead) against the previous chunk's
      // last row: that is the first error of the file unless this row's t_ns cell itself was
      // malformed.
      std::size_t first_row_line = 0;
      const std::string_view chunk = chunks[static_cast<std::size_t>(&part - parts.data())];
      for (std::size_t pos = 0, line = 1; pos < chunk.size(); ++line) {
        if (chunk[pos] != '#') {
          first_row_line = line;
          break;
        }
        const std::size_t nl = chunk.find('\n', pos);
        pos = nl == std::string_view::npos ? chunk.size() : nl + 1;
      }
      throw FormatError(
          source_name, line_offset + first_row_line, 1, std::string(kRawLogColumns[0]),
          *part.first_t_ns < *previous_t_ns
              ? "backwards time: t_ns " + std::to_string(*part.first_t_ns) +
                    " is before the previous row's " + std::to_string(*previous_t_ns) +
                    "; rows must come in non-decreasing t_ns"
              : detail::time_jump_message(*previous_t_ns, *part.first_t_ns));
    }
    if (part.error) {
      try {
        std::rethrow_exception(part.error);
      } catch (const FormatError& e) {
        throw FormatError(e.file(), line_offset + e.line(), e.column(), e.column_name(),
                          e.message());
      }
    }
    line_offset += part.lines;
    if (part.last_t_ns) previous_t_ns = part.last_t_ns;
    total += part.samples.size();
  }
  log.samples = std::move(parts[0].samples);
  log.samples.reserve(total);  // no-op unless the first rows' length underestimated the count
  for (std::size_t c = 1; c < parts.size(); ++c) {
    log.samples.insert(log.samples.end(), parts[c].samples.begin(), parts[c].samples.end());
    parts[c].samples = {};
  }
  return log;
}

}  // namespace

RawLog read_raw_log_parallel_from_string(std::string_view text, std::string source_name,
                                         std::optional<DeviceId> device, std::size_t threads,
                                         std::size_t min_chunk_bytes) {
  RawLogReader reader;
  reader.open_string(text, source_name);
  return read_chunks(reader, text, source_name, device, threads, min_chunk_bytes);
}

RawLog read_raw_log_parallel(const std::string& path, std::optional<DeviceId> device,
                             std::size_t threads) {
  const detail::MappedFile file(path);
  if (!file.mapped()) {  // a pipe or the like: one streaming reader
    RawLogReader reader;
    RawLog log;
    log.header = reader.open(path);
    DeviceSample s;
    while (reader.next(s)) {
      if (!device || s.device == *device) log.samples.push_back(s);
    }
    return log;
  }
  RawLogReader reader;
  reader.open_string(file.text(), path);
  return read_chunks(reader, file.text(), path, device, threads, std::size_t{1} << 20);
}

}  // namespace hesa::log
