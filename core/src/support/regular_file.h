// SPDX-License-Identifier: MIT
// Reading input files whole, and only regular ones: a device (/dev/zero), FIFO or socket is
// refused before it is opened for reading, so that nothing is slurped without end and no open
// blocks waiting for a writer.
#pragma once

#include "gics/core/support/progress.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace gics::detail {

/// Throws IoError unless `path` names a regular file after following symbolic links: "<path>:
/// cannot open: <reason>" when it cannot be stat()ed, "<path>: is a directory, not a file",
/// "<path>: not a regular file (a character device)", (a block device), (a FIFO), (a socket).
/// Does not open it.
void check_regular_file(const std::string& path);

/// A regular file open for reading. The path is checked with stat() before it is opened
/// (non-blocking, so that a FIFO swapped in meanwhile cannot block) and with fstat() after.
class RegularFile {
 public:
  /// Opens `path`; throws IoError as check_regular_file() does.
  explicit RegularFile(const std::string& path);
  ~RegularFile();
  RegularFile(const RegularFile&) = delete;
  RegularFile& operator=(const RegularFile&) = delete;

  /// The file's size in bytes when it was opened.
  std::uint64_t size() const { return size_; }

  /// Reads the size() bytes the file had when opened (a file that grows meanwhile is cut
  /// there), `chunk_bytes` at a time, calling `progress` (when not null or empty) after each
  /// chunk with the fraction of size() read so far. Throws IoError on a read error, Cancelled
  /// when `progress` returns false.
  std::string read_all(const Progress* progress = nullptr,
                       std::size_t chunk_bytes = std::size_t{8} << 20);

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// The whole of a regular file: RegularFile(path).read_all().
std::string read_file(const std::string& path);

}  // namespace gics::detail
