#include "apps/support/output_files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace hesa {

namespace fs = std::filesystem;

namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (!fs::exists(a, ec) || !fs::exists(b, ec)) {
    // Not both there: the same name after resolving `.`, `..` and symlinked folders.
    const fs::path pa = fs::weakly_canonical(a, ec);
    if (ec) return false;
    const fs::path pb = fs::weakly_canonical(b, ec);
    return !ec && pa == pb;
  }
  return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

void check_outputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                   bool force) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string& out = outputs[i];
    if (out.empty()) continue;
    for (const std::string& in : inputs) {
      if (!in.empty() && same_file(in, out)) {
        throw std::runtime_error("the output " + out + " is the input " + in +
                                 " (the same file, also through a link): writing it would "
                                 "destroy the input; choose another output path");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!outputs[j].empty() && same_file(outputs[j], out)) {
        throw std::runtime_error("two outputs are the same file: " + outputs[j] + " and " + out +
                                 "; give each its own path");
      }
    }
    std::error_code ec;
    if (!force && fs::exists(fs::symlink_status(out, ec))) {
      throw std::runtime_error(out +
                               " exists: give another output path, or --force to "
                               "replace it");
    }
  }
}

void prepare_output_directory(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw std::runtime_error(dir + " exists and is not a directory; choose another directory");
    }
    if (!force && !fs::is_empty(dir, ec)) {
      throw std::runtime_error(dir +
                               " exists and is not empty: choose a new directory, or "
                               "--force to write into it (files of the same names are "
                               "replaced)");
    }
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the directory " + dir + ": " + ec.message());
}

AtomicOutput::AtomicOutput(std::string path)
    : path_(std::move(path)), partial_(path_ + ".partial") {
  file_.open(partial_, std::ios::binary | std::ios::trunc);
  if (!file_) {
    throw std::runtime_error("cannot write " + partial_ + " (for " + path_ +
                             "): " + std::strerror(errno));
  }
}

AtomicOutput::~AtomicOutput() {
  if (committed_) return;
  file_.close();
  std::remove(partial_.c_str());
}

void AtomicOutput::commit() {
  errno = 0;
  file_.flush();
  file_.close();
  if (file_.fail()) {
    const int error = errno;
    std::remove(partial_.c_str());
    committed_ = true;
    throw std::runtime_error("writing " + path_ + " failed" +
                             (error != 0 ? std::string(": ") + std::strerror(error) : "") +
                             "; nothing was written under that name");
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    std::remove(partial_.c_str());
    committed_ = true;
    throw std::runtime_error("cannot rename " + partial_ + " to " + path_ + ": " +
                             std::strerror(error));
  }
  committed_ = true;
}

}  // namespace hesa
