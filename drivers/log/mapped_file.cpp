#include "drivers/log/mapped_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "drivers/log/format_error.hpp"

namespace hesa::log::detail {

MappedFile::MappedFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw FormatError(
        path, 0, 0, "",
        std::string("cannot open for reading: ") + std::strerror(errno) + "; check the path");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return;  // not a regular file: read it as a stream
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ == 0) {
    ::close(fd);
    data_ = "";
    mapped_ = true;
    return;
  }
  void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) {
    size_ = 0;
    return;  // cannot map (unusual file system): read it as a stream
  }
  (void)::madvise(p, size_, MADV_SEQUENTIAL);
  (void)::madvise(p, size_, MADV_WILLNEED);
  data_ = static_cast<const char*>(p);
  mapped_ = true;
}

MappedFile::~MappedFile() {
  if (mapped_ && size_ > 0) ::munmap(const_cast<char*>(data_), size_);
}

}  // namespace hesa::log::detail
