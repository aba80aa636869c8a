// SPDX-License-Identifier: MIT
// Reading meshes from OFF, OBJ, PLY and STL files.
#pragma once

#include "gics/core/mesh/mesh_build.h"

#include <filesystem>
#include <ostream>

namespace gics {

/// Ceilings a reader applies before it allocates. Every count a file declares is also checked
/// against the bytes that follow it; these refuse files that are self-consistent but absurd.
struct ReadLimits {
  /// The default: well above the largest real scans (the Digital Michelangelo's David, 56 M
  /// triangles at full resolution), far below what would exhaust a workstation's memory.
  static constexpr long long kDefaultMaxFaces = 100'000'000;
  long long max_faces = kDefaultMaxFaces;  ///< faces (also vertices) a file may declare
};

/// Parses a mesh file into a polygon soup without validating its topology.
/// OFF (ASCII and binary), OBJ and PLY (ASCII and binary) are read by strict parsers that check
/// every declared count against the file's bytes before allocating and report file:line (or
/// the byte offset) on malformed or truncated input; STL goes through OpenMesh's reader after
/// its size and keywords are checked, with OpenMesh's own log folded into our message.
/// Throws IoError (missing, unreadable, unknown extension) or FormatError.
PolygonSoup read_polygon_soup(const std::filesystem::path& path, const ReadLimits& limits = {});

/// read_polygon_soup() followed by build_mesh(); messages are prefixed with the path.
BuiltMesh load_mesh(const std::filesystem::path& path, const BuildOptions& options = {},
                    const ReadLimits& limits = {});

/// Writes `mesh` as ASCII OFF with round-trip precision (vertex and face order kept). Atomic;
/// throws IoError.
void write_off(const std::filesystem::path& path, const Mesh& mesh);

/// The OFF text of write_off() into a stream (for write_files_atomically()).
void write_off(std::ostream& out, const Mesh& mesh);

}  // namespace gics
