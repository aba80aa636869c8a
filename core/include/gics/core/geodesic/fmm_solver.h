// SPDX-License-Identifier: MIT
// Fast marching on triangle meshes (Kimmel & Sethian 1998) with obtuse-triangle unfolding.
#pragma once

#include "gics/core/geodesic/geodesic.h"

#include <memory>

namespace gics {

struct FmmOptions {
  /// Triangles unfolded at most across an obtuse corner's opposite edge to find the vertex that
  /// splits the corner into two acute ones; 0 disables the obtuse handling (for comparisons).
  int unfolding_depth = 16;
};

/// First-order fast marching: vertices are accepted in distance order, each triangle with two
/// accepted corners updates the third by the planar wavefront through them (when the front
/// enters through the opposite edge, else by the shorter edge path). Obtuse corners are split
/// by a virtual edge to a vertex found by unfolding neighbouring triangles (Kimmel & Sethian
/// 1998, "Computing geodesic paths on manifolds", PNAS 95), so every update is causal and monotone.
/// The constructor precomputes the (virtual) update triangles of every corner; solve() is
/// O(V log V). First order: errors shrink roughly linearly with the edge length.
class FmmSolver final : public GeodesicSolver {
 public:
  explicit FmmSolver(const Mesh& mesh, FmmOptions options = {});
  ~FmmSolver() override;

  Method method() const override { return Method::fmm; }
  /// Distances from the source's exact in-face seeds (seed_distances()). Throws
  /// InvalidArgument on an invalid source.
  DistanceField solve(const Source& source) const override;
  using GeodesicSolver::solve;  // solve(source, progress): the default, called around it

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gics
