// SPDX-License-Identifier: MIT
// Exact polyhedral geodesic distances by window propagation (METHOD.md, "Geodesics: exact").
#pragma once

#include "gics/core/geodesic/geodesic.h"

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <span>

namespace gics {

/// Options of ExactSolver.
struct ExactOptions {
  /// Propagation stops at this geodesic distance (mesh units); vertices farther away are
  /// +infinity, vertices within it get exactly the unrestricted values. Must be > 0.
  double max_radius = std::numeric_limits<double>::infinity();
  /// solve() releases the windows no later window can improve on meshes of at least this many
  /// vertices (see ExactSolver): 10x less memory on a 164k-vertex sphere for ~10% more time.
  int release_windows_from = 50'000;
};

namespace detail {
struct ExactFieldData;
}
struct GeodesicPath;

/// One exact solve with its windows kept: the distance at every surface point, not only at the
/// vertices (for isocontours drawn exactly and for the Princeton error). Cheap to copy (shared,
/// immutable); independent of the solver's lifetime.
class ExactField {
 public:
  /// The #V vertex distances, as ExactSolver::solve gives them.
  const DistanceField& vertices() const { return vertices_; }

  /// The exact geodesic distance at p: the minimum over the windows on p's face's edges that see
  /// p (σ + |S − p| for a point window, σ + n·p for a segment's band), over the face's corners
  /// (d(v) + |v − p|) and over source pieces inside the face. Equals vertices() at the corners;
  /// +infinity where unreached or beyond max_radius. Throws InvalidArgument for a face out of
  /// range or barycentrics that are not finite, negative or do not sum to 1 (±1e-6).
  double distance_at(const SurfacePoint& p) const;

  /// The total length of the exact level set {d = r} at each of `radii` (ascending, finite,
  /// >= 0), one value a radius: 0 where it is empty (beyond the largest distance or
  /// max_radius) or a point (r = 0 from a point source). Summed over faces in closed form:
  /// inside a face the distance is the minimum of distance_at's candidates, so the level set is
  /// made of arcs of the circles σ + |S − p| = r (point windows, corners, source points) and
  /// pieces of the lines σ + n·p = r (line windows, a segment's sides). Each curve is cut where
  /// it leaves the part of the face its candidate sees, where it crosses another candidate's
  /// level curve and where another one's ends on its wedge or band; a piece counts, ρ·Δφ or
  /// Δt, where its midpoint is below no other candidate (of candidates equal there to 1e-12,
  /// as one pseudo-source's windows over two edges, the first counts it). A face is visited
  /// only for the radii within its distance range, and the corners of vertices that are
  /// neither pseudo-sources nor sources are left out, a path through them being never shorter
  /// (all are kept when max_radius is finite, where windows stop).
  /// Exact to rounding but in degenerate configurations: where a level circle touches an edge
  /// the crossings are ill-conditioned (~1e-8 of r); where two candidates cross at a grazing
  /// angle α the tie band spreads over ~1e-12·r/α; in the rare slivers (~1e-9 rad) between
  /// windows that the solver leaves uncovered distance_at jumps, and so does its level set;
  /// a level set running along an edge is counted in both its faces. 100 radii on 5k-vertex
  /// TOSCA meshes cost 1.3–1.6× the solve_field() that made the field.
  /// Throws InvalidArgument when a radius is not finite, is negative or is below the previous.
  Eigen::VectorXd level_set_lengths(std::span<const double> radii) const;

  /// How many windows it keeps (48 bytes each).
  std::size_t window_count() const;

 private:
  friend class ExactSolver;
  friend GeodesicPath exact_path(const ExactField& field, const SurfacePoint& target);
  DistanceField vertices_;
  std::shared_ptr<const detail::ExactFieldData> data_;
};

/// Exact polyhedral geodesics: the shortest paths on the piecewise flat surface, computed by
/// continuous-Dijkstra window propagation (Chen & Han 1990; Surazhsky et al. 2005, "Fast exact
/// and approximate geodesics on meshes"; the vertex filters of Xin & Wang 2009, "Improving Chen
/// and Han's algorithm on the discrete geodesic problem").
///
/// A window is an interval [b0, b1] of an edge with the planar unfolding S of its (pseudo-)source
/// and the source's distance σ: the distance at p is σ + |S − p|. Windows are popped from one
/// queue by their smallest distance (in buckets a quarter of the mean edge length wide: the order
/// changes the work, never the result) and propagated across the face beyond their edge into at
/// most two child windows; the vertex they see gets σ + |S − C|. Saddle vertices (total
/// angle > 2π) and boundary vertices with angle > π become pseudo-sources that emit new windows
/// once their distance is final, into the faces where a path arriving along the recorded last
/// segment of their shortest path can go on straight (angle ≥ π on both sides, with 1e-6 rad of
/// slack), the only directions in which a shortest path can leave a vertex. Why MMP's windows
/// rather than VTP's triangle-oriented wavefront: MMP's invariants are local to one edge, so each
/// pruning step below can be proven on its own, which is what exactness with double precision
/// needs; and on man_6890 97.6% of the windows MMP keeps lie on the final lower envelope of
/// their edge, so VTP's pruning would have little left to remove. A window is cut only where it
/// is provably useless: (1) where another window of the same edge (queued earlier; or, when it is
/// popped, queued later) is at most as long — MMP's trimming, solved as a quadratic and polished by
/// Newton steps, and applied only to the newer window at queueing time, so that two equal windows
/// never erase each other; (2) where an end of its edge reaches every point of it at least as
/// cheaply (d(X) + |X p|, a real path; Xin & Wang 2009's vertex filter); (3) on the rays that cross
/// a cheaper window's ray to the opposite vertex (Xin & Wang's "one angle, one split", applied only
/// where the triangle inequality proves it). A shortest path cannot bend in the interior of an
/// edge, so none of these drops a ray that carries one, and the vertex distances are exact up to
/// rounding (~1e-12 relative; tolerances are relative to the edge length).
///
/// Sources: vertices, points inside faces or on edges (windows on the edges of every face that
/// holds the point, exact distances to its corners), polylines, and sets of them. A polyline is
/// cut into segments inside faces (source_segments), each a line source (Bommes & Kobbelt 2007):
/// in any unfolding the distance to a segment AB is min(|X − A|, |X − B|, the perpendicular
/// distance where X's foot falls inside AB), so a segment seeds point windows from A and B and,
/// on each edge of its face, a line window carrying the band of rays that leave AB
/// perpendicularly (distance σ + n·X for the unit normal n: parallel rays, unfolded exactly like
/// a point source's). Window trimming takes the minimum of the three, exactly.
/// Memory: the windows are 48 bytes each, and a solve creates about 0.5·V^1.5 of them (a
/// 41k-vertex sphere from one vertex: 4.0M; 164k vertices: 32M), which MMP keeps to trim later
/// arrivals. On meshes of ExactOptions::release_windows_from vertices or more, solve() releases
/// the windows of an edge once every window still queued is longer than all of them (and the
/// edge's ends bound its uncovered gaps): a later window would be trimmed to nothing there, so
/// it is dropped at once, and the distances do not change by a bit. The store is compacted as
/// windows are released, so the memory follows the wavefront rather than the surface: peak
/// RSS of `gics geodesic -m exact` on the 41k sphere 238 → 57 MB, on the 164k one 1.74 GB →
/// 180 MB, for about 10% more time (the release bookkeeping). solve_field() keeps every window,
/// since they are its result.
/// Concurrent solve() calls are safe: each takes its own workspace from the solver's pool (one per
/// solve running at once, reused by the next solve and freed with the solver); solve_many() is
/// the base class's thread pool.
class ExactSolver final : public GeodesicSolver {
 public:
  /// Precomputes the planar layout of every face seen from each of its edges and the vertices
  /// that are pseudo-sources. Throws InvalidArgument when max_radius is not > 0 (or is NaN).
  explicit ExactSolver(const Mesh& mesh, ExactOptions options = {});
  ~ExactSolver() override;

  Method method() const override { return Method::exact; }
  const ExactOptions& options() const;

  using GeodesicSolver::solve;

  /// #V exact geodesic distances; +infinity on components the source does not touch and beyond
  /// max_radius. Throws InvalidArgument on an invalid source.
  DistanceField solve(const Source& source) const override;

  /// solve(), calling `progress` (when not empty) with 0 first, then every 4096 windows popped
  /// (~1 ms on refined_elephant, ~2 ms on its 178k-vertex subdivision) with the fraction of the
  /// vertices reached so far (whose distance is set, final or not; at most 0.999, so a solve
  /// bounded by max_radius or with unreachable components ends below it), then with 1. The work
  /// grows with the wavefront's length, so the fraction runs ahead of the time (3/4 at half the
  /// time on a sphere). Throws Cancelled, no later than the next poll, once a call returns false.
  DistanceField solve(const Source& source, const Progress& progress) const override;

  /// What one solve() held: windows at its peak and at the end (48 bytes each).
  struct SolveStats {
    long long peak_windows = 0, final_windows = 0;
  };
  /// solve(), reporting its window counts (for benchmarks and memory estimates), and polling
  /// `progress` as the overload above does.
  DistanceField solve(const Source& source, SolveStats& stats, const Progress& progress = {}) const;

  /// Memory solve_field() is expected to hold on a mesh of n vertices: 0.5·n^1.5 windows of 48
  /// bytes (measured on 41k- and 164k-vertex spheres: 0.48·n^1.5), for limits checked first.
  static double estimated_field_bytes(int n_vertices);

  /// The same solve, keeping the windows so that the distance can be evaluated anywhere on the
  /// surface (ExactField::distance_at). Costs the windows' memory (window_count() × 48 bytes).
  /// Polls `progress` as solve() does (1 once the windows are gathered); throws Cancelled.
  ExactField solve_field(const Source& source, const Progress& progress = {}) const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace gics
