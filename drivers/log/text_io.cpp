#include "drivers/log/text_io.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace hesa::log {

const std::string* Metadata::find(std::string_view key) const noexcept {
  for (const auto& [k, v] : entries) {
    if (k == key) return &v;
  }
  return nullptr;
}

namespace detail {

// ---------------------------------------------------------------------------------------------
// LineSource

LineSource::~LineSource() {
  if (file_ != nullptr) std::fclose(file_);
}

void LineSource::open_file(const std::string& path) {
  if (file_ != nullptr) std::fclose(file_);
  source_ = path;
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    throw FormatError(
        path, 0, 0, "",
        std::string("cannot open for reading: ") + std::strerror(errno) + "; check the path");
  }
  std::setvbuf(file_, nullptr, _IONBF, 0);  // we read in large blocks ourselves
  if (!buffer_) buffer_ = std::make_unique<char[]>(kBlockBytes);
  begin_ = end_ = 0;
  eof_ = false;
  memory_mode_ = false;
  line_number_ = 0;
  bytes_read_ = 0;
}

void LineSource::open_memory(std::string_view text, std::string source_name) {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  source_ = std::move(source_name);
  memory_ = text;
  memory_mode_ = true;
  line_number_ = 0;
  bytes_read_ = 0;
}

bool LineSource::refill() {
  if (eof_ || file_ == nullptr) return false;
  if (begin_ > 0) {
    std::memmove(buffer_.get(), buffer_.get() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == kBlockBytes) return false;  // full and no line end: the caller reports it
  const std::size_t n = std::fread(buffer_.get() + end_, 1, kBlockBytes - end_, file_);
  if (n == 0) {
    if (std::ferror(file_)) {
      fail_line(std::string("read error: ") + std::strerror(errno));
    }
    eof_ = true;
    return false;
  }
  end_ += n;
  return true;
}

void LineSource::fail_line(std::string message) const {
  throw FormatError(source_, line_number_, 0, "", std::move(message));
}

void LineSource::check_line(std::string_view raw) const {
  if (raw.size() > kMaxLineBytes) {
    fail_line("line longer than " + std::to_string(kMaxLineBytes) +
              " bytes; expected one CSV row per line (binary file?)");
  }
  if (!raw.empty() && raw.back() == '\r') {
    fail_line(
        "CRLF line end; formats.md requires '\\n' line ends (convert the file, e.g. dos2unix)");
  }
  if (std::memchr(raw.data(), '\r', raw.size()) != nullptr) {
    fail_line("carriage return ('\\r') inside the line; expected UTF-8 text, '\\n' line ends");
  }
  if (std::memchr(raw.data(), '\0', raw.size()) != nullptr) {
    fail_line("NUL byte in line; expected UTF-8 text (binary file?)");
  }
}

bool LineSource::next(std::string_view& line) {
  if (!next_unchecked(line)) return false;
  check_line(line);
  return true;
}

bool LineSource::next_unchecked(std::string_view& line) {
  if (memory_mode_) {
    if (memory_.empty()) return false;
    ++line_number_;
    const void* nl = std::memchr(memory_.data(), '\n', memory_.size());
    if (nl == nullptr) {
      if (memory_.size() > kMaxLineBytes) {
        fail_line("line longer than " + std::to_string(kMaxLineBytes) +
                  " bytes; expected one CSV row per line (binary file?)");
      }
      if (tolerate_torn_tail_) {
        torn_line_ = line_number_;
        bytes_read_ += memory_.size();
        memory_ = {};
        return false;
      }
      fail_line("last line has no '\\n' line end: the file is truncated (torn write?)");
    }
    const auto len = static_cast<std::size_t>(static_cast<const char*>(nl) - memory_.data());
    std::string_view raw = memory_.substr(0, len);
    memory_.remove_prefix(len + 1);
    bytes_read_ += len + 1;
    line = raw;
    return true;
  }
  if (file_ == nullptr) return false;
  std::size_t scanned = begin_;
  for (;;) {
    const void* nl = std::memchr(buffer_.get() + scanned, '\n', end_ - scanned);
    if (nl != nullptr) {
      const char* start = buffer_.get() + begin_;
      const auto len = static_cast<std::size_t>(static_cast<const char*>(nl) - start);
      begin_ += len + 1;
      ++line_number_;
      bytes_read_ += len + 1;
      line = std::string_view(start, len);
      return true;
    }
    const std::size_t pending = end_ - begin_;
    if (pending > kMaxLineBytes) {
      ++line_number_;
      fail_line("line longer than " + std::to_string(kMaxLineBytes) +
                " bytes; expected one CSV row per line (binary file?)");
    }
    if (!refill()) {
      if (end_ - begin_ == 0) return false;
      ++line_number_;
      if (tolerate_torn_tail_) {
        torn_line_ = line_number_;
        bytes_read_ += end_ - begin_;
        begin_ = end_;
        return false;
      }
      fail_line("last line has no '\\n' line end: the file is truncated (torn write?)");
    }
    scanned = begin_ + pending;  // first byte not yet scanned
  }
}

// ---------------------------------------------------------------------------------------------
// CsvRow

std::string quote_cell(std::string_view cell) {
  std::string s = "'";
  std::size_t shown = 0;
  for (char c : cell) {
    if (shown == 40) {
      s += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      s += "\\x";
      s += kHex[u >> 4];
      s += kHex[u & 15];
    } else {
      s += c;
    }
    ++shown;
  }
  s += "'";
  return s;
}

void CsvRow::fail_at(std::size_t index0, std::string message) const {
  const std::string name = index0 < columns_.size() ? columns_[index0] : std::string();
  throw FormatError(source_.source(), source_.line_number(), index0 + 1, name, std::move(message));
}

void CsvRow::fail(std::string message) const {
  fail_at(index_ == 0 ? 0 : index_ - 1, std::move(message));
}

void CsvRow::fail_truncated() const {
  fail_at(index_, "truncated row: it has " + std::to_string(index_) + " columns; expected " +
                      std::to_string(columns_.size()) + " (the header's columns)");
}

void CsvRow::fail_extra() const {
  fail_at(index_, "extra column: the row has more than the header's " +
                      std::to_string(columns_.size()) + " columns");
}

std::int64_t CsvRow::int64_cell(std::string_view cell, std::size_t col) const {
  const std::size_t at = col == kLast ? (index_ == 0 ? 0 : index_ - 1) : col;
  std::int64_t v = 0;
  const char* first = cell.data();
  const char* last = first + cell.size();
  if (cell.empty()) fail_at(at, "empty cell; expected an integer");
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range) {
    fail_at(at, quote_cell(cell) + " is outside the int64 range");
  }
  if (ec != std::errc() || ptr != last) {
    fail_at(at, quote_cell(cell) + " is not an integer; expected decimal digits");
  }
  return v;
}

std::int64_t CsvRow::int_in_range(std::string_view cell, std::int64_t lo, std::int64_t hi,
                                  const char* what, std::size_t col) const {
  const std::size_t at = col == kLast ? (index_ == 0 ? 0 : index_ - 1) : col;
  const std::int64_t v = int64_cell(cell, at);
  if (v < lo || v > hi) {
    fail_at(at, quote_cell(cell) + " is outside the " + what + " range [" + std::to_string(lo) +
                    ", " + std::to_string(hi) + "]");
  }
  return v;
}

double CsvRow::double_cell(std::string_view cell, bool allow_nan, std::size_t col) const {
  const std::size_t at = col == kLast ? (index_ == 0 ? 0 : index_ - 1) : col;
  if (cell.empty()) fail_at(at, "empty cell; expected a decimal number");
  double v = 0.0;
  const char* first = cell.data();
  const char* last = first + cell.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range) {
    fail_at(at, quote_cell(cell) + " is outside the range of a double");
  }
  if (ec != std::errc() || ptr != last) {
    fail_at(at, quote_cell(cell) + " is not a number; expected a decimal number");
  }
  if (!std::isfinite(v)) {
    if (std::isnan(v) && allow_nan) return v;
    fail_at(at,
            quote_cell(cell) + (allow_nan ? " is infinite; expected a finite number or nan"
                                          : " is not finite; expected a finite decimal number"));
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// TextOut

TextOut::~TextOut() {
  try {
    drain();
    os_.flush();
  } catch (...) {  // NOLINT(bugprone-empty-catch): destructors do not throw; flush() reports
  }
}

void TextOut::drain() {
  if (buffer_.empty()) return;
  os_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
  if (!os_) throw std::runtime_error("write failed (disk full or stream closed)");
}

void TextOut::flush() {
  drain();
  os_.flush();
  if (!os_) throw std::runtime_error("flush failed (disk full or stream closed)");
}

void TextOut::integer(std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  buffer_.append(buf, r.ptr);
}

void TextOut::number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  buffer_.append(buf, r.ptr);
}

std::string format_double(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool next_data_line(LineSource& source, std::string_view& line) {
  do {
    if (!source.next(line)) return false;
  } while (!line.empty() && line.front() == '#');
  if (line.empty()) source.fail_line("empty line; expected a data row (remove blank lines)");
  return true;
}

void write_metadata(TextOut& out, const std::vector<std::pair<std::string, std::string>>& metadata,
                    const char* who) {
  for (const auto& [key, val] : metadata) {
    bool key_ok = !key.empty();
    for (char c : key) {
      key_ok = key_ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                          (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.');
    }
    if (!key_ok || val.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument(std::string(who) + ": metadata key '" + key +
                                  "' is not [A-Za-z0-9_.-]+ or its value spans lines");
    }
    out.text("# ");
    out.text(key);
    out.text(": ");
    out.text(val);
    out.end_line();
  }
}

}  // namespace detail
}  // namespace hesa::log
