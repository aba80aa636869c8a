// SPDX-License-Identifier: MIT
// Geodesic distance fields: the solver interface shared by every method (DESIGN.md §3).
// A solver precomputes once per mesh and answers many sources; solve_many() is the batched
// path for all-vertex descriptors.
#pragma once

#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"
#include "gics/core/support/progress.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace gics {

/// Geodesic method names as the CLI spells them.
enum class Method { exact, heat, fmm, dijkstra };

std::string_view to_string(Method method);
/// Throws InvalidArgument listing the valid names.
Method parse_method(std::string_view name);

/// Per-vertex geodesic distances from a source; +infinity where the source cannot reach
/// (another component, beyond a maximum radius).
struct DistanceField {
  Eigen::VectorXd values;  ///< #V distances
  Method method = Method::heat;
};

/// Options of solve_many().
struct SolveManyOptions {
  int threads = 0;         ///< worker threads; 0 = one per core
  Progress progress = {};  ///< fraction of sources done; returning false cancels
};

/// Receives the field of sources[index]; called in any order, never concurrently.
using FieldSink = std::function<void(std::size_t index, DistanceField&& field)>;

/// A geodesic solver bound to one mesh (which must outlive it). Thread-safe for concurrent
/// solve() calls once constructed.
class GeodesicSolver {
 public:
  virtual ~GeodesicSolver() = default;

  virtual Method method() const = 0;
  const Mesh& mesh() const { return mesh_; }

  /// Distance field of one source. Throws InvalidArgument on an invalid source.
  virtual DistanceField solve(const Source& source) const = 0;

  /// solve(), reporting to `progress` (when not empty) the fraction done, non-decreasing in
  /// [0, 1] and 1 last; throws Cancelled, returning no field, as soon as a call returns false.
  /// The default calls progress(0), solve(source), progress(1): right for methods that take
  /// milliseconds; the exact method polls all along (ExactSolver). Derived classes that declare
  /// solve(source) add `using GeodesicSolver::solve;` to keep this overload visible.
  virtual DistanceField solve(const Source& source, const Progress& progress) const;

  /// Fields of many sources, streamed to `sink` so they need not all be held at once. Gives
  /// exactly what repeated solve() gives, whatever the thread count. Throws Cancelled when
  /// the progress callback returns false (the sink may have received some fields by then).
  /// The default runs solve() on a pool of worker threads; methods that can batch override it.
  /// With a progress, the default gives each solve a progress of its own that stops it once
  /// the callback has returned false and that passes the fraction on (sources done plus the
  /// calling solve's share, at most every 20 ms), so that a cancel stops long solves at once.
  virtual void solve_many(std::span<const Source> sources, const FieldSink& sink,
                          const SolveManyOptions& options = {}) const;

  /// Convenience: all fields in source order.
  std::vector<DistanceField> solve_many(std::span<const Source> sources,
                                        const SolveManyOptions& options = {}) const;

 protected:
  explicit GeodesicSolver(const Mesh& mesh) : mesh_(mesh) {}

 private:
  const Mesh& mesh_;
};

/// A solver of the given method with default options.
std::unique_ptr<GeodesicSolver> make_solver(const Mesh& mesh, Method method);

/// One-shot: builds a solver and solves one source.
DistanceField geodesic_distance(const Mesh& mesh, const Source& source, Method method);

}  // namespace gics
