// A whole file mapped read-only into memory (mmap), for readers that split a large log into
// chunks parsed in parallel. Not rt code.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace hesa::log::detail {

class MappedFile {
 public:
  /// Maps `path`. Throws FormatError (line 0) when it cannot be opened, with the same message
  /// as LineSource::open_file; returns mapped() false (nothing thrown) when the file is not a
  /// regular file (a pipe, a terminal), which the caller then reads as a stream.
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  bool mapped() const noexcept { return mapped_; }
  std::string_view text() const noexcept { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
};

}  // namespace hesa::log::detail
