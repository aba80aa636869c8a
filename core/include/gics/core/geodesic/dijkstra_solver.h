// SPDX-License-Identifier: MIT
// Shortest paths on the edge graph: the lower-quality baseline.
#pragma once

#include "gics/core/geodesic/geodesic.h"

#include <memory>

namespace gics {

class DijkstraSolver final : public GeodesicSolver {
 public:
  explicit DijkstraSolver(const Mesh& mesh);
  ~DijkstraSolver() override;

  Method method() const override { return Method::dijkstra; }
  DistanceField solve(const Source& source) const override;
  using GeodesicSolver::solve;  // solve(source, progress): the default, called around it

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gics
