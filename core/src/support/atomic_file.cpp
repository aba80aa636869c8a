// SPDX-License-Identifier: MIT
#include "gics/core/support/atomic_file.h"

#include "gics/core/support/error.h"

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gics {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxLinks = 40;                    // the kernel's own limit (ELOOP)
constexpr std::string_view kMarker = ".tmp-";    // .NAME.tmp-XXXXXXXX
constexpr std::size_t kSuffixDigits = 8;         // hex digits after the marker
constexpr long long kNoLockSeconds = 24 * 3600;  // where flock is unsupported

/// The final target of `path`, its symbolic links followed (the last one may dangle).
fs::path follow_links(const fs::path& path) {
  fs::path p = path;
  for (int i = 0; i < kMaxLinks; ++i) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec)
      throw IoError(path.string() + ": cannot read the link " + p.string() + ": " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  throw IoError(path.string() + ": too many levels of symbolic links");
}

/// A file beside `target`, named .NAME.tmp-XXXXXXXX and flock'ed while this object lives;
/// removed when it dies unless it was renamed away.
class Temporary {
 public:
  /// A fresh empty file, created with O_EXCL and mode 0666 so that the finished file gets the
  /// user's umask, as a plain write would; or, with `existing`, a hard link to that file (a copy
  /// where the file system has no hard links): the earlier contents kept for a rollback.
  Temporary(const fs::path& shown, const fs::path& target, const fs::path* existing = nullptr) {
    const fs::path folder = target.has_parent_path() ? target.parent_path() : ".";
    std::random_device entropy;
    int error = 0;
    for (int attempt = 0; attempt < 100; ++attempt) {
      char suffix[16];
      std::snprintf(suffix, sizeof suffix, "%08x", static_cast<unsigned>(entropy()));
      std::string leaf = ".";  // appended piecewise: GCC 12 warns falsely on "." + std::string
      leaf += target.filename().string();
      leaf += kMarker;
      leaf += suffix;
      const fs::path name = folder / leaf;
      if (existing) {
        if (::link(existing->c_str(), name.c_str()) == 0) {
          path_ = name;
          break;
        }
        error = errno;
        if (error == EEXIST) continue;
        if (copy_instead(*existing, name)) path_ = name;
        break;
      }
      fd_ = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ >= 0) {
        path_ = name;
        break;
      }
      error = errno;
      if (error != EEXIST) break;
    }
    if (path_.empty())
      throw IoError(shown.string() + ": cannot create a temporary file in " + folder.string() +
                    ": " + std::strerror(error));
    if (fd_ < 0) fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ >= 0) ::flock(fd_, LOCK_EX | LOCK_NB);  // best effort: else only its age protects it
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  ~Temporary() {
    if (!renamed_) ::unlink(path_.c_str());  // before the lock goes, so no cleaner sees it free
    if (fd_ >= 0) ::close(fd_);
  }

  const fs::path& path() const { return path_; }
  /// Renames the file onto `to`; false (errno set) when that fails.
  bool rename_to(const fs::path& to) {
    renamed_ = ::rename(path_.c_str(), to.c_str()) == 0;
    return renamed_;
  }

 private:
  static bool copy_instead(const fs::path& existing, const fs::path& name) {
    std::error_code ec;
    return fs::copy_file(existing, name, fs::copy_options::none, ec) && !ec;
  }

  fs::path path_;
  int fd_ = -1;
  bool renamed_ = false;
};

/// Runs `write` into `file` (a temporary, or a special file written through).
void fill(const fs::path& shown, const fs::path& file,
          const std::function<void(std::ostream&)>& write) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out)
    throw IoError(shown.string() + ": cannot write " + file.string() + ": " + std::strerror(errno));
  try {
    write(out);
  } catch (const IoError& e) {
    throw IoError(shown.string() + ": " + e.what());
  }
  out.flush();
  if (!out) throw IoError(shown.string() + ": write error: " + std::strerror(errno));
  out.close();
  if (out.fail()) throw IoError(shown.string() + ": write error on close: " + std::strerror(errno));
}

/// One file of a group write, from its plan to its rename.
struct Planned {
  fs::path shown;                    ///< as the caller named it
  fs::path target;                   ///< its links followed
  bool through = false;              ///< a special file: written through, never replaced
  std::unique_ptr<Temporary> fresh;  ///< the new contents
  std::unique_ptr<Temporary> kept;   ///< the earlier contents, for a rollback
  bool renamed = false;
};

Planned plan(const fs::path& path) {
  if (path.filename().empty()) throw IoError(path.string() + ": not a file name");
  Planned p;
  p.shown = path;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // the kernel follows the links
  if (fs::is_directory(status)) throw IoError(path.string() + ": is a folder, not a file");
  p.through = fs::exists(status) && !fs::is_regular_file(status);
  // A special file is opened by its own name (/dev/stdout's /proc link names no real path);
  // a regular one is replaced where its links lead.
  p.target = p.through ? path : follow_links(path);
  return p;
}

/// Undoes the renames done so far: earlier contents back, new files removed (best effort).
void roll_back(std::vector<Planned>& plans) {
  for (Planned& p : plans) {
    if (!p.renamed) continue;
    if (p.kept)
      p.kept->rename_to(p.target);
    else
      ::unlink(p.target.c_str());
  }
}

bool is_temporary_name(const std::string& name) {
  if (name.size() < 2 + kMarker.size() + kSuffixDigits || name[0] != '.') return false;
  const std::size_t marker = name.size() - kSuffixDigits - kMarker.size();
  if (name.compare(marker, kMarker.size(), kMarker) != 0) return false;
  for (std::size_t i = name.size() - kSuffixDigits; i < name.size(); ++i)
    if (!std::isxdigit(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

}  // namespace

void write_files_atomically(const std::vector<FileWrite>& files) {
  std::vector<Planned> plans;
  for (const FileWrite& f : files) plans.push_back(plan(f.path));
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (plans[i].through) continue;
    plans[i].fresh = std::make_unique<Temporary>(plans[i].shown, plans[i].target);
    fill(plans[i].shown, plans[i].fresh->path(), files[i].write);
  }
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (plans[i].through) fill(plans[i].shown, plans[i].target, files[i].write);
  // Every file but the last may have to be rolled back: keep its earlier contents.
  for (std::size_t i = 0; i + 1 < plans.size(); ++i) {
    std::error_code ec;
    if (plans[i].fresh && fs::is_regular_file(plans[i].target, ec))
      plans[i].kept =
          std::make_unique<Temporary>(plans[i].shown, plans[i].target, &plans[i].target);
  }
  for (Planned& p : plans) {
    if (!p.fresh) continue;
    if (!p.fresh->rename_to(p.target)) {
      const std::string reason = std::strerror(errno);
      roll_back(plans);
      throw IoError(p.shown.string() +
                    ": cannot rename the finished temporary into place: " + reason);
    }
    p.renamed = true;
  }
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  write_files_atomically({{path, write}});
}

int remove_stale_temporaries(const fs::path& folder, std::chrono::seconds settle) {
  std::error_code ec;
  fs::directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
  if (ec) return 0;
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  const long long now_s = std::chrono::duration_cast<std::chrono::seconds>(now).count();
  int removed = 0;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::path path = it->path();
    if (!is_temporary_name(path.filename().string())) continue;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0) continue;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
      // mtime: every write renews it. (A rollback copy keeps its file's mtime, but is locked
      // right after its link(); a cleaner in that moment only costs the copy.)
      const long long untouched = now_s - static_cast<long long>(st.st_mtim.tv_sec);
      const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
      const bool unsupported = !free && errno != EWOULDBLOCK;
      if ((free && untouched >= settle.count()) || (unsupported && untouched >= kNoLockSeconds))
        removed += ::unlink(path.c_str()) == 0 ? 1 : 0;
    }
    ::close(fd);
  }
  return removed;
}

}  // namespace gics
