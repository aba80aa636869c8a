// SPDX-License-Identifier: MIT
// What every reader harness does with its input: write it to a file, read it with
// read_polygon_soup() (which dispatches on the extension) and build what is accepted with
// build_mesh(), as `gics info` does. A gics::Error is an expected outcome; anything else (a
// crash, a sanitizer report, std::bad_alloc escaping, a timeout, an allocation past
// -malloc_limit_mb) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace gics::fuzz {

/// Writes `prefix` and then the `size` bytes at `data` to this process's scratch file (under
/// /dev/shm, else the temporary folder; named with `extension`, e.g. ".ply"), reads it and,
/// if the reader accepts it, builds the mesh with and without repair. Returns 0.
/// Each harness passes one extension: the scratch file is chosen on the first call.
int read_and_build(std::string_view extension, const std::uint8_t* data, std::size_t size,
                   std::string_view prefix = {});

}  // namespace gics::fuzz
