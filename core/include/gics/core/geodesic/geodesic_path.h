// SPDX-License-Identifier: MIT
// Shortest paths on the surface from a field's source to any surface point (docs/method.md,
// "Geodesic paths"): traced back through the exact solver's windows, or by descent of any
// per-vertex field (approximate).
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"
#include "gics/core/support/progress.h"

#include <limits>
#include <span>
#include <vector>

namespace gics {

class ExactField;

/// A path on the surface. Consecutive points share a face and are joined by the straight
/// segment inside it (the convention of SurfacePolyline, so a path with at least two points is
/// a valid polyline source). points.front() lies on the source, points.back() is the target.
struct GeodesicPath {
  /// Empty when the target is unreachable (another component, beyond max_radius).
  std::vector<SurfacePoint> points;
  /// The sum of the segments' lengths; +infinity when unreachable.
  double length = std::numeric_limits<double>::infinity();
  /// True when traced through exact windows: a shortest path, whose length equals the exact
  /// distance to the target to ~1e-12 relative. False for a descent path (an approximation).
  bool exact = false;

  bool reachable() const { return !points.empty(); }
};

/// The exact shortest path from `field`'s source to `target`, traced back through the windows
/// of the solve: in each face the distance is its cheapest candidate (a window's unfolded
/// pseudo-source, a corner, a source piece; ExactField::distance_at); the path runs straight
/// towards it to the edge where that candidate's ray enters the face, and goes on in the face
/// beyond until it reaches a pseudo-source vertex (a saddle or boundary vertex, where the path
/// may bend, picking that vertex's own cheapest candidate) or the source. Paths through saddle
/// vertices, along edges and along the boundary are all of this form. The length is summed in
/// each face's own plane. Throws InvalidArgument for a face out of range or barycentrics that
/// are not finite, negative or do not sum to 1 (±1e-6); an unreachable target gives an empty
/// path. Costs O(faces crossed × windows per edge), far below the solve.
GeodesicPath exact_path(const ExactField& field, const SurfacePoint& target);

/// A path to `target` by steepest descent of a per-vertex field (heat, fmm, Dijkstra; linear
/// in each face): inside a face it follows −∇d; where the descent leaves a face into one whose
/// gradient sends it back it runs along their edge; from a vertex it takes the steepest way
/// down (into a face or along an edge); it ends where it reaches a face holding a source piece,
/// joined straight to the piece's nearest point. A local minimum off the source (the heat
/// method's smoothing leaves some beside it) goes on along the shortest edge path to the
/// source. Approximate: the length is that of the polyline, at least the exact distance and
/// in general above the field's value at the target; not a shortest path.
/// Throws InvalidArgument for a field of the wrong size or with NaNs, an invalid source or
/// target; an unreachable target (infinite, or on a component without the source) gives an
/// empty path.
GeodesicPath descent_path(const Mesh& mesh, const Source& source, const DistanceField& field,
                          const SurfacePoint& target);

/// One solve from `source` and a path to each target: exact windows (ExactSolver::solve_field
/// and exact_path) when `solver` is exact, descent of its field otherwise. `progress` covers
/// the solve (the tracing is cheap); throws Cancelled when it returns false.
std::vector<GeodesicPath> geodesic_paths(const GeodesicSolver& solver, const Source& source,
                                         std::span<const SurfacePoint> targets,
                                         const Progress& progress = {});

/// The 3D positions of a path's points (#points × 3).
Eigen::MatrixX3d path_positions(const Mesh& mesh, const GeodesicPath& path);

}  // namespace gics
