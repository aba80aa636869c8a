// SPDX-License-Identifier: MIT
// Output paths checked before any work (by the CLI right after parsing): a run that would fail
// to write its result fails at once, not after minutes of computing (softmap spent 12.7 s
// before "no such folder"). The writes themselves go through write_file_atomically().
#pragma once

#include <filesystem>

namespace gics::app {

/// Throws IoError unless `path` can be written as a file: not a folder, and (unless it is an
/// existing file, device or FIFO, or a link to one) in an existing folder that we may write in
/// (a dangling link: its target's folder).
void check_output_file(const std::filesystem::path& path);

/// Throws IoError unless `path` is a folder, or does not exist and its nearest existing
/// ancestor is a folder that we may write in (the command creates it when it writes).
void check_output_folder(const std::filesystem::path& path);

/// Creates the folder `path` (and missing parents), just before the first output goes in, so
/// that a run that fails earlier leaves no empty folder. Throws IoError.
void create_output_folder(const std::filesystem::path& path);

}  // namespace gics::app
