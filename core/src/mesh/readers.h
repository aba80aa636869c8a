// SPDX-License-Identifier: MIT
// The per-format readers behind read_polygon_soup(); each throws FormatError with file:line.
#pragma once

#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"

#include <string>

namespace gics::detail {

/// Strict OFF parser (also COFF, NOFF, STOFF variants, ASCII and binary).
PolygonSoup read_off(const std::string& path, const std::string& text,
                     const ReadLimits& limits = {});
/// Binary OFF: `data` is what follows the "OFF BINARY" line, which starts at byte `offset` of
/// the file; each vertex record holds `vertex_floats` float32 (3 plus N, C, ST extras).
PolygonSoup read_off_binary(const std::string& path, std::string_view data, size_t offset,
                            int vertex_floats, const ReadLimits& limits);
/// Strict OBJ parser: v and f lines (v, v/t, v/t/n, v//n; negative indices), rest ignored.
PolygonSoup read_obj(const std::string& path, const std::string& text,
                     const ReadLimits& limits = {});
/// Strict PLY parser (ASCII, binary little and big endian).
PolygonSoup read_ply(const std::string& path, const std::string& text,
                     const ReadLimits& limits = {});
/// STL (ASCII and binary) through OpenMesh, size, counts and keywords checked first.
PolygonSoup read_stl(const std::string& path, const std::string& text,
                     const ReadLimits& limits = {});
/// Any format OpenMesh reads, into a soup (no checks of its own); OpenMesh's log is folded
/// into the message when it fails.
PolygonSoup read_with_openmesh(const std::string& path);

}  // namespace gics::detail
