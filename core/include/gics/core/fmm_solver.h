// SPDX-License-Identifier: MIT
// Fast marching on triangle meshes (Kimmel & Sethian 1998) with obtuse-triangle unfolding.
#pragma once

#include "gics/core/geodesic.h"

#include <memory>

namespace gics {

class FmmSolver final : public GeodesicSolver {
 public:
  explicit FmmSolver(const Mesh& mesh);
  ~FmmSolver() override;

  Method method() const override { return Method::fmm; }
  DistanceField solve(const Source& source) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gics
