// SPDX-License-Identifier: MIT
#include "regular_file.h"

#include "gics/core/support/error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace gics::detail {
namespace {

[[noreturn]] void throw_errno(const std::string& path, const char* what, int error) {
  throw IoError(path + ": " + what + ": " + std::strerror(error));
}

/// Throws IoError naming the kind of file unless `mode` is a regular file's.
void require_regular(const std::string& path, mode_t mode) {
  if (S_ISREG(mode)) return;
  if (S_ISDIR(mode)) throw IoError(path + ": is a directory, not a file");
  const char* kind = S_ISCHR(mode)    ? "a character device"
                     : S_ISBLK(mode)  ? "a block device"
                     : S_ISFIFO(mode) ? "a FIFO"
                     : S_ISSOCK(mode) ? "a socket"
                                      : "of an unknown kind";
  throw IoError(path + ": not a regular file (" + kind + "); only regular files are read");
}

}  // namespace

void check_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw_errno(path, "cannot open", errno);
  require_regular(path, st.st_mode);
}

RegularFile::RegularFile(const std::string& path) : path_(path) {
  // stat() first: opening a FIFO for reading blocks until a writer comes, and opening a device
  // may do something. Then open without blocking and check again what was opened, in case the
  // path was replaced in between.
  check_regular_file(path);
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd_ < 0) throw_errno(path, "cannot open", errno);
  struct stat st {};
  try {
    if (::fstat(fd_, &st) != 0) throw_errno(path, "cannot open", errno);
    require_regular(path, st.st_mode);
    // Regular files ignore O_NONBLOCK; cleared all the same, so that reads are plain ones.
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0) ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
  } catch (...) {
    ::close(fd_);
    throw;
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

RegularFile::~RegularFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string RegularFile::read_all(const Progress* progress, std::size_t chunk_bytes) {
  if (progress != nullptr && !*progress) progress = nullptr;
  chunk_bytes = std::max<std::size_t>(chunk_bytes, 1);
  std::string text;
  text.resize(static_cast<std::size_t>(size_));
  std::size_t done = 0;
  while (done < text.size()) {
    const std::size_t end = done + std::min(chunk_bytes, text.size() - done);
    while (done < end) {
      const ssize_t n = ::read(fd_, text.data() + done, end - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw_errno(path_, "read error", errno);
      if (n == 0) {  // the file shrank since it was opened
        text.resize(done);
        return text;
      }
      done += static_cast<std::size_t>(n);
    }
    if (progress != nullptr &&
        !(*progress)(static_cast<double>(done) / static_cast<double>(text.size())))
      throw Cancelled();
  }
  return text;
}

std::string read_file(const std::string& path) {
  return RegularFile(path).read_all();
}

}  // namespace gics::detail
