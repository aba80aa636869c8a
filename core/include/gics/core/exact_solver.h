// SPDX-License-Identifier: MIT
// Exact polyhedral geodesic distances by window propagation (METHOD.md, "Geodesics: exact").
#pragma once

#include "gics/core/geodesic.h"

#include <limits>
#include <memory>

namespace gics {

/// Options of ExactSolver.
struct ExactOptions {
  /// Propagation stops at this geodesic distance (mesh units); vertices farther away are
  /// +infinity, vertices within it get exactly the unrestricted values. Must be > 0.
  double max_radius = std::numeric_limits<double>::infinity();
};

/// Exact polyhedral geodesics: the shortest paths on the piecewise flat surface, computed by
/// continuous-Dijkstra window propagation (Chen & Han 1990; Surazhsky et al. 2005, "Fast exact
/// and approximate geodesics on meshes"; the vertex filters of Xin & Wang 2009, "Improving Chen
/// and Han's algorithm on the discrete geodesic problem").
///
/// A window is an interval [b0, b1] of an edge with the planar unfolding S of its (pseudo-)source
/// and the source's distance σ: the distance at p is σ + |S − p|. Windows are popped from one
/// priority queue by their smallest distance and propagated across the face beyond their edge
/// into at most two child windows; the vertex they see gets σ + |S − C|. Saddle vertices (total
/// angle > 2π) and boundary vertices with angle > π become pseudo-sources that emit new windows
/// once their distance is final, into the faces where a path arriving along the recorded last
/// segment of their shortest path can go on straight (angle ≥ π on both sides, with 1e-6 rad of
/// slack), the only directions in which a shortest path can leave a vertex. Why MMP's windows
/// rather than VTP's triangle-oriented wavefront: MMP's invariants are local to one edge, so each
/// pruning step below can be proven on its own, which is what exactness with double precision
/// needs. A window is cut only where it is provably useless: (1) where another window of the same
/// edge (queued earlier; or, when it is popped, queued later) is at most as long — MMP's trimming,
/// solved as a quadratic and polished by Newton steps, and applied only to the newer window at
/// queueing time, so that two equal windows never erase each other; (2) where an end of its edge
/// reaches every point of it at least as cheaply (d(X) + |X p|, a real path; Xin & Wang 2009's
/// vertex filter); (3) on the rays that cross a cheaper window's ray to the opposite vertex (Xin &
/// Wang's "one angle, one split", applied only where the triangle inequality proves it). A shortest
/// path cannot bend in the interior of an edge, so none of these drops a ray that carries one, and
/// the vertex distances are exact up to rounding (~1e-12 relative; tolerances are relative to the
/// edge length).
///
/// Sources: vertices, points inside faces or on edges (windows on the edges of every face that
/// holds the point, exact distances to its corners), and sets of them. Polyline sources need
/// line-source windows (Bommes & Kobbelt 2007) and are refused with InvalidArgument.
/// solve() keeps all its state in a local object, so concurrent calls are safe; solve_many() is the
/// base class's thread pool.
class ExactSolver final : public GeodesicSolver {
 public:
  /// Precomputes the planar layout of every face seen from each of its edges and the vertices
  /// that are pseudo-sources. Throws InvalidArgument when max_radius is not > 0 (or is NaN).
  explicit ExactSolver(const Mesh& mesh, ExactOptions options = {});
  ~ExactSolver() override;

  Method method() const override { return Method::exact; }
  const ExactOptions& options() const;

  /// #V exact geodesic distances; +infinity on components the source does not touch and beyond
  /// max_radius. Throws InvalidArgument on an invalid source or one holding a polyline.
  DistanceField solve(const Source& source) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gics
