// SPDX-License-Identifier: MIT
// Reading meshes from OFF, OBJ, PLY and STL files.
#pragma once

#include "gics/core/mesh/mesh_build.h"

#include <filesystem>

namespace gics {

/// Parses a mesh file into a polygon soup without validating its topology.
/// OFF and OBJ are read by a strict parser that reports file:line on malformed or truncated
/// input (OpenMesh's readers accept both silently); PLY, STL and binary OFF go through
/// OpenMesh's readers, with header counts and file sizes checked for truncation.
/// Throws IoError (missing, unreadable, unknown extension) or FormatError.
PolygonSoup read_polygon_soup(const std::filesystem::path& path);

/// read_polygon_soup() followed by build_mesh(); messages are prefixed with the path.
BuiltMesh load_mesh(const std::filesystem::path& path, const BuildOptions& options = {});

/// Writes `mesh` as ASCII OFF with round-trip precision (vertex and face order kept). Atomic;
/// throws IoError.
void write_off(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace gics
