// SPDX-License-Identifier: MIT
// The procedural meshes have the geometry they promise.
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gics {
namespace {

constexpr double pi = std::numbers::pi;

TEST(Procedural, PlanePatchAreaIsExactEvenWhenJittered) {
  for (const double jitter : {0.0, 0.3}) {
    const Mesh m = procedural::plane_patch(3.0, 2.0, 12, 9, jitter, 7);
    EXPECT_NEAR(m.total_area(), 6.0, 1e-12) << jitter;
    EXPECT_DOUBLE_EQ(m.V().col(2).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Procedural, StrongJitterNeverFoldsATriangle) {
  // Folds appeared from a jitter of about 0.35 before displacements were checked.
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u})
    for (const double jitter : {0.35, 0.45, 0.49}) {
      const Mesh m = procedural::plane_patch(2.0, 1.0, 24, 13, jitter, seed);
      for (int f = 0; f < m.n_faces(); ++f) {
        const Eigen::Vector3d u = m.V().row(m.F()(f, 1)) - m.V().row(m.F()(f, 0));
        const Eigen::Vector3d w = m.V().row(m.F()(f, 2)) - m.V().row(m.F()(f, 0));
        ASSERT_GT(u.x() * w.y() - u.y() * w.x(), 0.0) << "face " << f << " folded, seed " << seed;
      }
      EXPECT_NEAR(m.total_area(), 2.0, 1e-12);  // no overlap: the faces tile the rectangle
    }
}

TEST(Procedural, JitterIsDeterministicAndMovesInteriorVertices) {
  const Mesh a = procedural::plane_patch(1.0, 1.0, 6, 6, 0.25, 3);
  const Mesh b = procedural::plane_patch(1.0, 1.0, 6, 6, 0.25, 3);
  const Mesh flat = procedural::plane_patch(1.0, 1.0, 6, 6);
  EXPECT_EQ(a.V(), b.V());
  EXPECT_GT((a.V() - flat.V()).norm(), 0.01);
}

TEST(Procedural, SphereVerticesLieOnTheSphere) {
  const double R = 2.5;
  for (const Mesh& m : {procedural::icosphere(R, 3), procedural::uv_sphere(R, 12, 20)}) {
    for (int i = 0; i < m.n_vertices(); ++i) EXPECT_NEAR(m.V().row(i).norm(), R, 1e-12);
  }
}

TEST(Procedural, CylinderAreaIsThatOfItsInscribedPrism) {
  const double r = 1.0, h = 3.0;
  const int n = 24;
  const Mesh m = procedural::cylinder(r, h, n, 7);
  EXPECT_NEAR(m.total_area(), n * 2 * r * std::sin(pi / n) * h, 1e-12);
}

TEST(Procedural, TorusAreaConvergesTo4Pi2Rr) {
  const double R = 3.0, r = 1.0, exact = 4 * pi * pi * R * r;
  const double coarse = std::abs(procedural::torus(R, r, 24, 12).total_area() - exact);
  const double fine = std::abs(procedural::torus(R, r, 96, 48).total_area() - exact);
  EXPECT_LT(fine, coarse / 10);
  EXPECT_LT(fine / exact, 1e-2);
}

TEST(Procedural, BentStripIsIsometricToThePlanePatch) {
  const Mesh flat = procedural::plane_patch(4.0, 1.0, 16, 4);
  const Mesh bent = procedural::bent_strip(4.0, 1.0, 16, 4, 1.5 * pi);
  ASSERT_EQ(bent.F(), flat.F());
  ASSERT_EQ(bent.n_edges(), flat.n_edges());
  for (int e = 0; e < flat.n_edges(); ++e) {
    const int i = flat.E()(e, 0), j = flat.E()(e, 1);
    EXPECT_NEAR((bent.V().row(i) - bent.V().row(j)).norm(), flat.edge_lengths()[e], 1e-12);
  }
  EXPECT_NEAR(bent.total_area(), 4.0, 1e-12);
  // and it is really bent: the ends come close together.
  EXPECT_LT((bent.V().row(0) - bent.V().row(16)).norm(), 2.0);
}

TEST(Procedural, RefusesBadParameters) {
  EXPECT_THROW(procedural::plane_patch(1.0, 1.0, 0, 3), InvalidArgument);
  EXPECT_THROW(procedural::icosphere(-1.0, 2), InvalidArgument);
  EXPECT_THROW(procedural::torus(1.0, 2.0, 8, 8), InvalidArgument);
  EXPECT_THROW(procedural::cylinder(1.0, 1.0, 2, 3), InvalidArgument);
  EXPECT_THROW(procedural::bent_strip(1.0, 1.0, 4, 4, 7.0), InvalidArgument);
}

}  // namespace
}  // namespace gics
