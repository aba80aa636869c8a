// SPDX-License-Identifier: MIT
// The heat method for geodesic distance (Crane, Weischedel, Wardetzky 2013), METHOD.md.
#pragma once

#include "gics/core/geodesic/geodesic.h"

#include <memory>

namespace gics {

/// Boundary condition of the heat step (the Poisson step is always Neumann).
enum class HeatBoundary {
  neumann,   ///< natural (zero-flux) boundary: the cotan Laplacian as it is
  averaged,  ///< mean of the Neumann and the Dirichlet (u = 0 on the boundary) heat solutions,
             ///< Crane et al. 2013 §3.3; costs a second factorization and heat solve
};

struct HeatOptions {
  /// t = t_factor · h², h the mean edge length of the triangulation the operators are built on
  /// (the intrinsic Delaunay one when intrinsic_delaunay is on, whose flipped edges are shorter).
  double t_factor = 1.0;
  bool intrinsic_delaunay = true;  ///< Laplacian of the intrinsic Delaunay triangulation
  HeatBoundary boundary = HeatBoundary::neumann;  ///< heat-step boundary condition
  int batch_size = 16;  ///< sources per multi-right-hand-side solve in solve_many (1–64)
};

/// Prefactors (M + tL) and L once per mesh (sparse Cholesky); solve() then costs two pairs of
/// triangular solves plus a gradient and a divergence.
///
/// Steps: u = (M + tL)⁻¹ δ_Ω; X = −∇u/|∇u| per face; L φ = ∇·X; φ shifted per connected
/// component so that its minimum over the source points is 0, and clamped at 0. Components the
/// source does not touch, and vertices no face uses, get +infinity. With intrinsic_delaunay,
/// L, M, ∇ and ∇· all live on the intrinsic Delaunay triangulation (faces laid out in the plane
/// from their edge lengths); sources are spread onto vertices with the input mesh's barycentric
/// hat functions (exact for vertex sources). δ_Ω: unit mass per isolated point, and per segment
/// inside a face its length / h times the mean barycentric weights of its ends (the integral of
/// the hat functions along it, in units of h).
///
/// solve_many() gives fields bit-identical to solve(), whatever the batch size and thread count:
/// every column of a batch goes through the same floating-point operations as a lone column.
class HeatSolver final : public GeodesicSolver {
 public:
  /// Throws InvalidArgument on t_factor ≤ 0 or non-finite, or batch_size outside 1–64, and
  /// MeshError when a face is degenerate.
  explicit HeatSolver(const Mesh& mesh, HeatOptions options = {});
  ~HeatSolver() override;

  Method method() const override { return Method::heat; }
  const HeatOptions& options() const;
  /// Edge flips made by the intrinsic Delaunay triangulation (0 when it is off).
  long long intrinsic_flips() const;

  DistanceField solve(const Source& source) const override;
  using GeodesicSolver::solve;  // solve(source, progress): the default, called around it
  /// Batched: several right-hand sides per triangular solve, one batch per worker.
  void solve_many(std::span<const Source> sources, const FieldSink& sink,
                  const SolveManyOptions& options = {}) const override;
  using GeodesicSolver::solve_many;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gics
