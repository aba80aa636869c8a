// SPDX-License-Identifier: MIT
// All-or-nothing file output (DESIGN.md §3: "nothing is written half").
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>

namespace gics {

/// Writes `path` atomically: `write` fills a fresh temporary file in the same folder, which is
/// then renamed onto `path` (replacing an existing file in one step). When `write` throws, the
/// stream fails, or the rename fails, the temporary is removed, `path` is left as it was, and
/// the exception propagates (stream and file-system failures as IoError naming the path).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace gics
