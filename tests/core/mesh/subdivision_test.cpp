// SPDX-License-Identifier: MIT
#include "gics/core/mesh/subdivision.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

namespace gics {
namespace {

int euler_characteristic(const Mesh& m) {
  return m.n_vertices() - m.n_edges() + m.n_faces();
}

TEST(LoopSubdivision, QuadruplesFacesAndKeepsTopology) {
  for (const Mesh& mesh : {procedural::icosphere(1.0, 1), procedural::torus(2.0, 0.6, 12, 6),
                           procedural::plane_patch(1.0, 1.0, 4, 3, 0.0)}) {
    const Mesh once = loop_subdivide(mesh, 1), twice = loop_subdivide(mesh, 2);
    EXPECT_EQ(once.n_vertices(), mesh.n_vertices() + mesh.n_edges());
    EXPECT_EQ(once.n_faces(), 4 * mesh.n_faces());
    EXPECT_EQ(twice.n_faces(), 16 * mesh.n_faces());
    EXPECT_EQ(euler_characteristic(once), euler_characteristic(mesh));
    EXPECT_EQ(euler_characteristic(twice), euler_characteristic(mesh));
    // Loop's masks are convex combinations: the result stays inside the input's hull.
    const BoundingBox a = mesh.bounding_box(), b = twice.bounding_box();
    EXPECT_TRUE((b.min.array() >= a.min.array() - 1e-12).all());
    EXPECT_TRUE((b.max.array() <= a.max.array() + 1e-12).all());
  }
  EXPECT_EQ(loop_subdivide(procedural::icosphere(1.0, 1), 0).n_vertices(), 42);
}

TEST(LoopSubdivision, SmoothsTowardsTheLimitSurface) {
  // On a unit icosphere every vertex starts on the sphere; Loop pulls them inside (convex
  // masks), by less than the coarse mesh's sagitta.
  const Mesh coarse = procedural::icosphere(1.0, 2);
  const Mesh fine = loop_subdivide(coarse, 2);
  for (int v = 0; v < fine.n_vertices(); ++v) {
    const double r = fine.V().row(v).norm();
    EXPECT_LE(r, 1.0 + 1e-12);
    EXPECT_GE(r, 0.95);
  }
}

TEST(LoopSubdivision, RejectsNegativeLevels) {
  EXPECT_THROW(loop_subdivide(procedural::icosphere(1.0, 1), -1), InvalidArgument);
  EXPECT_THROW(loop_subdivide(procedural::icosphere(1.0, 1), 20), InvalidArgument);
}

}  // namespace
}  // namespace gics
