// SPDX-License-Identifier: MIT
#include "gics/app/output_paths.h"

#include "gics/core/support/error.h"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <unistd.h>

namespace gics::app {
namespace {

namespace fs = std::filesystem;

fs::path folder_of(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

/// Throws IoError unless `folder` is an existing folder we may create files in.
void check_writable_folder(const fs::path& shown, const fs::path& folder) {
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (!fs::exists(status)) throw IoError(shown.string() + ": no such folder " + folder.string());
  if (!fs::is_directory(status))
    throw IoError(shown.string() + ": " + folder.string() + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw IoError(shown.string() + ": cannot write in " + folder.string() + ": " +
                  std::strerror(errno));
}

}  // namespace

void check_output_file(const fs::path& path) {
  if (path.filename().empty() || path.filename() == "." || path.filename() == "..")
    throw IoError(path.string() + ": not a file name");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // links followed
  if (fs::is_directory(status)) throw IoError(path.string() + ": is a folder, not a file");
  fs::path target = path;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path link = fs::read_symlink(path, ec);
    target = link.is_absolute() ? link : folder_of(path) / link;
  }
  // A special file is written through: its folder need not be writable (/dev/null).
  if (fs::exists(status) && !fs::is_regular_file(status)) return;
  check_writable_folder(path, folder_of(target));
}

void check_output_folder(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw IoError(path.string() + ": is not a folder");
    return;
  }
  fs::path ancestor = fs::absolute(path, ec).parent_path();
  while (!ancestor.empty() && !fs::exists(fs::symlink_status(ancestor, ec)) &&
         ancestor != ancestor.root_path())
    ancestor = ancestor.parent_path();
  check_writable_folder(path, ancestor);
}

void create_output_folder(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (!fs::is_directory(path, ec))
    throw IoError(path.string() + ": cannot create the output folder");
}

}  // namespace gics::app
