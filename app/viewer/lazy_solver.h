// SPDX-License-Identifier: MIT
// gics::viewer::LazySolver: a geodesic solver built on first use, on whichever thread first
// solves. The heat method's prefactorization takes 31 s on a 711k-vertex mesh (2 cores): the
// viewer's shapes get a LazySolver so that it runs in the first background job, never in the
// UI thread that loads the shape.
#pragma once

#include "gics/core/geodesic/geodesic.h"

#include <memory>
#include <mutex>

namespace gics::viewer {

class LazySolver final : public GeodesicSolver {
 public:
  LazySolver(const Mesh& mesh, Method method) : GeodesicSolver(mesh), method_(method) {}

  Method method() const override { return method_; }
  /// Build the solver first (waiting for a build another thread started); a build that throws
  /// (a degenerate face) throws here and is tried again on the next call.
  DistanceField solve(const Source& source) const override;
  /// The built solver's solve with progress (the exact method polls it along its wavefront).
  DistanceField solve(const Source& source, const Progress& progress) const override;
  void solve_many(std::span<const Source> sources, const FieldSink& sink,
                  const SolveManyOptions& options = {}) const override;
  using GeodesicSolver::solve_many;

 private:
  const GeodesicSolver& built() const;

  Method method_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<GeodesicSolver> solver_;
};

/// The solver the viewer gives a shape: a LazySolver for the heat method (whose precompute is
/// the slow part), the method's own for the others — the exact one is needed as itself, for its
/// exact isocontours (app::solve_drawn_field), and builds in milliseconds.
std::shared_ptr<const GeodesicSolver> viewer_solver(const Mesh& mesh, Method method);

}  // namespace gics::viewer
