// SPDX-License-Identifier: MIT
// The per-format readers behind read_polygon_soup(); each throws FormatError with file:line.
#pragma once

#include "gics/core/mesh/mesh_build.h"

#include <string>

namespace gics::detail {

/// Strict OFF parser (also COFF, NOFF, STOFF variants; binary OFF goes to OpenMesh).
PolygonSoup read_off(const std::string& path, const std::string& text);
/// Strict OBJ parser: v and f lines (v, v/t, v/t/n, v//n; negative indices), rest ignored.
PolygonSoup read_obj(const std::string& path, const std::string& text);
/// PLY (ASCII and binary) through OpenMesh, header counts checked.
PolygonSoup read_ply(const std::string& path, const std::string& text);
/// STL (ASCII and binary) through OpenMesh, size and closing keyword checked.
PolygonSoup read_stl(const std::string& path, const std::string& text);
/// Any format OpenMesh reads, into a soup (no checks of its own).
PolygonSoup read_with_openmesh(const std::string& path);

}  // namespace gics::detail
