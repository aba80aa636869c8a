// SPDX-License-Identifier: MIT
#include "gics/core/support/atomic_file.h"

#include "gics/core/support/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace gics {
namespace {

/// Creates an empty, uniquely named file beside `path` and returns its name. Created with
/// O_EXCL and mode 0666 so that the finished file gets the user's umask, as a plain write would.
std::filesystem::path make_temporary(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  std::random_device entropy;
  int error = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "%08x", static_cast<unsigned>(entropy()));
    std::string leaf = ".";  // appended piecewise: GCC 12 warns falsely on "." + std::string
    leaf += path.filename().string();
    leaf += ".tmp-";
    leaf += suffix;
    const std::filesystem::path name = folder / leaf;
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return name;
    }
    error = errno;
    if (error != EEXIST) break;
  }
  throw IoError(path.string() + ": cannot create a temporary file in " + folder.string() + ": " +
                std::strerror(error));
}

/// Removes the temporary unless released: the cleanup on every error path.
class TemporaryGuard {
 public:
  explicit TemporaryGuard(std::filesystem::path path) : path_(std::move(path)) {}
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;
  ~TemporaryGuard() {
    if (!path_.empty()) {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
    }
  }
  void release() { path_.clear(); }

 private:
  std::filesystem::path path_;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  if (path.filename().empty()) throw IoError(path.string() + ": not a file name");
  const std::filesystem::path temporary = make_temporary(path);
  TemporaryGuard guard(temporary);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out)
      throw IoError(path.string() + ": cannot write " + temporary.string() + ": " +
                    std::strerror(errno));
    try {
      write(out);
    } catch (const IoError& e) {
      throw IoError(path.string() + ": " + e.what());
    }
    out.flush();
    if (!out) throw IoError(path.string() + ": write error: " + std::strerror(errno));
    out.close();
    if (out.fail())
      throw IoError(path.string() + ": write error on close: " + std::strerror(errno));
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec)
    throw IoError(path.string() +
                  ": cannot rename the finished temporary into place: " + ec.message());
  guard.release();
}

}  // namespace gics
