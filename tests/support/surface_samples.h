// SPDX-License-Identifier: MIT
// Random surface points for tests that probe fields and paths inside faces.
#pragma once

#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"

#include <random>
#include <vector>

namespace gics::test {

/// `count` points of random faces, barycentrics uniform on the triangle; seeded, so the same
/// points every run.
inline std::vector<SurfacePoint> random_points(const Mesh& mesh, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> face(0, mesh.n_faces() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SurfacePoint> points;
  for (int i = 0; i < count; ++i) {
    double u = unit(rng), v = unit(rng);
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
    points.push_back({face(rng), Eigen::Vector3d(1.0 - u - v, u, v)});
  }
  return points;
}

}  // namespace gics::test
