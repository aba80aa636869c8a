// SPDX-License-Identifier: MIT
// All-or-nothing file output (DESIGN.md §3: "nothing is written half").
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

namespace gics {

/// Writes `path` atomically, by what `path` is:
/// - a regular file, or nothing yet: `write` fills a fresh temporary file in the same folder,
///   which is then renamed onto `path` (replacing an existing file in one step);
/// - a symbolic link: the link is followed to its final target (which need not exist yet) and
///   the target is replaced as above, the temporary in the target's folder; the link stays;
/// - a special file (character or block device such as /dev/null, FIFO, socket): written
///   through, opened and written directly, never replaced. Not atomic: a failure may leave
///   part of the output there (what a reader of a pipe has already read cannot be taken back);
/// - a folder: refused with IoError.
/// When `write` throws, the stream fails, or the rename fails, the temporary is removed, `path`
/// is left as it was, and the exception propagates (stream and file-system failures as IoError
/// naming the path). While a temporary is being written its writer holds an exclusive flock(2)
/// on it, which tells remove_stale_temporaries() that the file is in use.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

/// One file of write_files_atomically().
struct FileWrite {
  std::filesystem::path path;
  std::function<void(std::ostream&)> write;
};

/// Writes several files together, all or none (a matrix and its sidecar): every temporary is
/// filled first; once all are complete, special files are written through, then the
/// temporaries are renamed into place in order. When a rename fails, the files renamed before
/// it are rolled back (their earlier contents restored, or removed where there was none), so
/// either every path gets its new contents or none does, short of a crash between two renames
/// (a later run then sees a pair that does not match and refuses it). Paths are treated as in
/// write_file_atomically(); throws as it does.
void write_files_atomically(const std::vector<FileWrite>& files);

/// Removes from `folder` the temporaries (".NAME.tmp-XXXXXXXX") that writers killed mid-write
/// (SIGKILL, a crash, power loss) left behind: those whose writer is gone, which is told by
/// their flock being free, and that nobody wrote to for `settle` (modification time; this spares
/// the moment between a temporary's creation and its locking). Temporaries in use are kept; where
/// the file system has no flock, only those untouched for a day go. Best effort: errors are
/// ignored. Returns how many were removed. Called when a cache folder is opened
/// (descriptor_io.h).
int remove_stale_temporaries(const std::filesystem::path& folder,
                             std::chrono::seconds settle = std::chrono::seconds(10));

}  // namespace gics
