// SPDX-License-Identifier: MIT
// Principal curvatures against analytic values: sphere (1/R, 1/R), cylinder (1/R, 0).
#include "gics/core/applications/curvature.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace gics {
namespace {

Mesh flipped(const Mesh& m) {
  Eigen::MatrixX3i F = m.F();
  F.col(1).swap(F.col(2));
  return make_mesh(m.V(), F);
}

TEST(Curvature, SmoothingRoundsAreBounded) {
  const Mesh sphere = procedural::icosphere(1.0, 1);
  EXPECT_NO_THROW(check_curvature_options({.smoothing = CurvatureOptions::kMaxSmoothing}));
  // A million rounds ran for hours: refused before the first.
  EXPECT_THROW(principal_curvatures(sphere, {.smoothing = CurvatureOptions::kMaxSmoothing + 1}),
               InvalidArgument);
  EXPECT_THROW(principal_curvatures(sphere, {.smoothing = -1}), InvalidArgument);
}

TEST(Curvature, SphereIsUmbilicWithCurvatureOneOverR) {
  const double R = 2.0;
  const Mesh m = procedural::icosphere(R, 4);
  ASSERT_EQ(m.n_vertices(), 2562);
  const Curvature c = principal_curvatures(m);
  // With Max's normal weights the normals of vertices on a sphere are exact, and then so is
  // every face's fit: only rounding remains.
  const double tol = 1e-9 / R;
  for (int v = 0; v < m.n_vertices(); ++v) {
    EXPECT_NEAR(c.k_max[v], 1.0 / R, tol) << v;
    EXPECT_NEAR(c.k_min[v], 1.0 / R, tol) << v;
    EXPECT_NEAR(c.normals.row(v).dot(m.V().row(v)) / R, 1.0, 1e-3) << v;
  }
  const Curvature inward = principal_curvatures(flipped(m));
  EXPECT_NEAR(inward.k_max.mean(), -1.0 / R, tol);
}

TEST(Curvature, CylinderHasCurvatureOneOverRAcrossAndZeroAlong) {
  const double R = 1.5;
  const Mesh m = procedural::cylinder(R, 6.0, 64, 40);
  const Curvature c = principal_curvatures(m);
  const Curvature smooth = principal_curvatures(m, {.smoothing = 2});
  const double tol = 0.02 / R;
  int checked = 0;
  for (int v = 0; v < m.n_vertices(); ++v) {
    const double z = m.V()(v, 2);
    if (z < 0.5 || z > 5.5) continue;  // the fit is one-sided at the boundary rings
    ++checked;
    EXPECT_NEAR(c.k_max[v], 1.0 / R, tol) << v;
    EXPECT_NEAR(c.k_min[v], 0.0, tol) << v;
    EXPECT_NEAR(std::abs(c.d_min(v, 2)), 1.0, 1e-6) << v;  // along the axis
    EXPECT_NEAR(std::abs(c.d_max(v, 2)), 0.0, 1e-3) << v;
    EXPECT_NEAR(smooth.k_max[v], 1.0 / R, tol) << v;
  }
  EXPECT_GT(checked, 64 * 30);
}

TEST(Curvature, GradientOfALinearFunctionIsExactInTheInterior) {
  const Mesh m = procedural::plane_patch(2.0, 1.0, 20, 10, 0.3, 4);
  const Eigen::VectorXd f = 3.0 * m.V().col(0) - 2.0 * m.V().col(1);
  const Curvature c = principal_curvatures(m);
  const Eigen::MatrixX3d g = vertex_gradient(m, f, c.normals);
  for (int v = 0; v < m.n_vertices(); ++v) {
    EXPECT_NEAR(g(v, 0), 3.0, 1e-9);
    EXPECT_NEAR(g(v, 1), -2.0, 1e-9);
    EXPECT_NEAR(c.k_max[v], 0.0, 1e-9);
  }
  EXPECT_THROW(vertex_gradient(m, Eigen::VectorXd::Zero(3), c.normals), Error);
}

TEST(Curvature, TorusErrorShrinksUnderRefinement) {
  // Tube radius r around a circle of radius R: k = 1/r across the tube and
  // cos φ / (R + r cos φ) along it, φ the angle around the tube (0 outside).
  const double R = 2.0, r = 0.8;
  double previous = 1e300;
  for (const int n : {1, 2, 4}) {
    const Mesh m = procedural::torus(R, r, 36 * n, 16 * n);
    const Curvature c = principal_curvatures(m);
    double err = 0.0;
    for (int v = 0; v < m.n_vertices(); ++v) {
      const double cos_phi = (m.V().row(v).head<2>().norm() - R) / r;
      err = std::max({err, std::abs(c.k_max[v] - 1.0 / r),
                      std::abs(c.k_min[v] - cos_phi / (R + r * cos_phi))});
    }
    EXPECT_LT(err, n == 1 ? 0.1 / r : 0.6 * previous) << "resolution x" << n;
    previous = err;
  }
}

}  // namespace
}  // namespace gics
