// Outputs never overwrite an input or an existing file unless asked (S38), and a finished
// output appears under its name only once it is complete.
//
// Identity is the file's, not its name's: `X`, `./X`, a symlink to X and a hard link to X are
// the same file (device and inode). An output that is the same file as an input is refused even
// with --force; an existing output is refused without --force.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace hesa {

/// Throws std::runtime_error naming the clash and what to do: an output that is an input (or
/// another output), or an output that exists and `force` is false. Empty paths are ignored.
void check_outputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                   bool force);

/// A directory a run writes into: refused when it exists and is not empty, unless `force`.
/// Creates it (and its parents). Throws std::runtime_error naming it.
void prepare_output_directory(const std::string& dir, bool force);

/// A file written under a temporary name in the same directory (`NAME.partial`) and renamed
/// to its name by commit(); destroyed without commit() (an error on the way), the temporary
/// file is removed and an existing file of that name is left as it was.
class AtomicOutput {
 public:
  /// Opens the temporary file (throws std::runtime_error naming it).
  explicit AtomicOutput(std::string path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::ofstream& stream() noexcept { return file_; }
  const std::string& path() const noexcept { return path_; }
  /// Flushes, closes and renames; throws std::runtime_error (disk full, I/O error) naming the
  /// file, and the temporary file is removed.
  void commit();

 private:
  std::string path_;
  std::string partial_;
  std::ofstream file_;
  bool committed_ = false;
};

}  // namespace hesa
