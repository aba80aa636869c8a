// SPDX-License-Identifier: MIT
// Turning raw vertex and face lists into a validated gics::Mesh: the checks of DESIGN.md §3
// (indices, NaN, manifoldness, degenerate and duplicate faces) and the repairs of what can
// be repaired (duplicate and unreferenced vertices; orientation).
#pragma once

#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace gics {

/// Vertices and polygons exactly as an input states them (0-based, not yet checked).
struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<long long>> polygons;
};

/// Options of build_mesh().
struct BuildOptions {
  /// Weld vertices with identical coordinates and drop unreferenced vertices. Off by default
  /// because both renumber vertices, which breaks per-vertex ground truth between shapes.
  bool repair = false;
  /// A triangle is degenerate when twice its area is at most this times its longest edge
  /// squared (i.e. its smallest height relative to its longest edge is below it).
  double degenerate_tolerance = 1e-12;
};

/// Problems that do not prevent building the mesh; reported, and repaired where stated.
enum class ProblemKind {
  unreferenced_vertices,     ///< vertices no face uses (kept unless repair)
  duplicate_vertices,        ///< vertices at identical coordinates (welded only with repair)
  inconsistent_orientation,  ///< edges both of whose faces run the same way (always repaired)
};

struct Problem {
  ProblemKind kind;
  long long count = 0;    ///< vertices or edges concerned
  bool repaired = false;  ///< whether the built mesh no longer has it
  std::string description;
};

/// What build_mesh() found and did.
struct MeshReport {
  std::vector<Problem> problems;
  long long polygons_triangulated = 0;  ///< input faces with more than 3 corners
  long long faces_flipped = 0;          ///< faces reversed to make the orientation consistent
  /// For each input vertex its index in the built mesh, or -1 when removed (identity unless
  /// repair removed or welded vertices).
  std::vector<int> vertex_map;
};

struct BuiltMesh {
  Mesh mesh;
  MeshReport report;
};

/// Validates the soup and builds the mesh. Polygons are fan-triangulated; each connected
/// component is oriented consistently, keeping the orientation of the majority of its faces
/// (OpenMesh's halfedge structure cannot hold anything else).
/// `name` prefixes every message (a file path, or "mesh").
/// Throws MeshError naming the first offending element: no faces, non-finite coordinate,
/// face index out of range, face with fewer than 3 corners, degenerate face, duplicate face,
/// non-manifold edge or vertex, non-orientable component.
BuiltMesh build_mesh(PolygonSoup soup, const BuildOptions& options = {},
                     std::string_view name = "mesh");

/// build_mesh() on Eigen arrays (V #V×3, F #F×3); the report is dropped.
Mesh make_mesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
               std::string_view name = "mesh");

/// One-line text for a ProblemKind ("unreferenced vertices", …).
std::string_view to_string(ProblemKind kind);

}  // namespace gics
