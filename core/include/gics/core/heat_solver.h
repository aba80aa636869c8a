// SPDX-License-Identifier: MIT
// The heat method for geodesic distance (Crane, Weischedel, Wardetzky 2013), METHOD.md.
#pragma once

#include "gics/core/geodesic.h"

#include <memory>

namespace gics {

struct HeatOptions {
  double t_factor = 1.0;            ///< t = t_factor · h², h the mean edge length
  bool intrinsic_delaunay = true;   ///< Laplacian of the intrinsic Delaunay triangulation
};

/// Prefactors (M + tL) and L once per mesh (sparse Cholesky); solve() then costs two
/// triangular solves plus a gradient and a divergence.
class HeatSolver final : public GeodesicSolver {
 public:
  explicit HeatSolver(const Mesh& mesh, HeatOptions options = {});
  ~HeatSolver() override;

  Method method() const override { return Method::heat; }
  DistanceField solve(const Source& source) const override;
  /// Batched: several right-hand sides per triangular solve, one batch per worker.
  void solve_many(std::span<const Source> sources, const FieldSink& sink,
                  const SolveManyOptions& options = {}) const override;
  using GeodesicSolver::solve_many;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gics
