// SPDX-License-Identifier: MIT
// Reading meshes from OFF, OBJ, PLY and STL files.
#pragma once

#include "gics/core/mesh/mesh_build.h"
#include "gics/core/support/progress.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>

namespace gics {

/// Ceilings a reader applies before it allocates, and the progress it reports. Every count a
/// file declares is also checked against the bytes that follow it; these refuse files that are
/// self-consistent but absurd. Only regular files are read (after following symbolic links):
/// a device (/dev/zero), FIFO or socket is refused with IoError before it is opened for reading.
struct ReadLimits {
  /// The default: well above the largest real scans (the Digital Michelangelo's David, 56 M
  /// triangles at full resolution), far below what would exhaust a workstation's memory.
  static constexpr long long kDefaultMaxFaces = 100'000'000;
  /// Bytes a file may take for each face it may hold, for the default max_bytes. An OBJ
  /// triangle with texture coordinates and normals at round-trip precision takes about 270
  /// (its "f a/b/c a/b/c a/b/c" line with 9-digit indices, ~92, and, since vertices may be as
  /// many as faces, one v, vt and vn line of 17-digit numbers, ~180); an ASCII STL facet about
  /// 400 (its normal, three vertex and four keyword lines). 512 leaves room for comments,
  /// groups, CRLF line ends and the extra properties of a PLY vertex.
  static constexpr std::uint64_t kBytesPerFace = 512;
  /// The file is read in chunks of this many bytes; progress is polled after each.
  static constexpr std::size_t kChunkBytes = std::size_t{8} << 20;
  /// The part of the progress fraction that reading the bytes takes; parsing takes the rest.
  static constexpr double kReadFraction = 0.25;

  long long max_faces = kDefaultMaxFaces;  ///< faces (also vertices) a file may declare
  /// Bytes the file may have (it is read whole into memory); 0: max_faces × kBytesPerFace.
  std::uint64_t max_bytes = 0;
  /// Polled while reading, with a fraction that never decreases: up to kReadFraction as the
  /// file's bytes come in (after each chunk), on towards 1 as they are parsed (every 65536
  /// lines, tokens or binary numbers), and 1 once the soup is complete. Returning false throws
  /// gics::Cancelled. Called on the reading thread. Empty: nothing is polled.
  Progress progress{};

  /// How the user of a front end raises max_faces ("--max-faces" in the CLI, "max_faces=" in
  /// Python): the refusals name it. Empty: they name none (the viewer has no such setting).
  std::string limit_option{};

  /// max_bytes, or max_faces × kBytesPerFace (saturated) when it is 0.
  std::uint64_t byte_limit() const;
  /// " (raise it with OPTION)", or "" when limit_option is empty: the tail of a refusal.
  std::string raise_hint() const;
};

/// Parses a mesh file into a polygon soup without validating its topology.
/// OFF (ASCII and binary), OBJ and PLY (ASCII and binary) are read by strict parsers that check
/// every declared count against the file's bytes before allocating and report file:line (or
/// the byte offset) on malformed or truncated input; STL goes through OpenMesh's reader after
/// its size and keywords are checked, with OpenMesh's own log folded into our message.
/// Throws IoError (missing, unreadable, not a regular file, larger than limits.byte_limit(),
/// unknown extension), FormatError, or Cancelled when limits.progress returns false.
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
