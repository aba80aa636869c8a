// SPDX-License-Identifier: MIT
// Euler characteristic, genus, components and boundary loops on meshes of known topology.
#include "gics/core/mesh/topology.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"

#include <gtest/gtest.h>

namespace gics {
namespace {

TEST(Topology, PlanePatchIsADisk) {
  const Topology t = topology(procedural::plane_patch(2.0, 1.0, 8, 4));
  EXPECT_EQ(t.vertices, 9 * 5);
  EXPECT_EQ(t.faces, 2 * 8 * 4);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.boundary_loops, 1);
  EXPECT_EQ(t.boundary_edges, 2 * (8 + 4));
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, IcosphereCounts) {
  for (int k = 0; k <= 4; ++k) {
    const Topology t = topology(procedural::icosphere(1.0, k));
    const int p = 1 << (2 * k);
    EXPECT_EQ(t.vertices, 10 * p + 2);
    EXPECT_EQ(t.faces, 20 * p);
    EXPECT_EQ(t.edges, 30 * p);
    EXPECT_EQ(t.euler_characteristic, 2);
    EXPECT_EQ(t.genus, 0);
    EXPECT_EQ(t.boundary_loops, 0);
  }
}

TEST(Topology, UvSphereIsASphere) {
  const Topology t = topology(procedural::uv_sphere(1.0, 10, 16));
  EXPECT_EQ(t.vertices, 2 + 9 * 16);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.boundary_loops, 0);
}

TEST(Topology, TorusHasGenusOne) {
  const Topology t = topology(procedural::torus(3.0, 1.0, 24, 12));
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(t.boundary_loops, 0);
}

TEST(Topology, CylinderHasTwoBoundaryLoops) {
  const Topology t = topology(procedural::cylinder(1.0, 2.0, 16, 5));
  EXPECT_EQ(t.boundary_loops, 2);
  EXPECT_EQ(t.boundary_edges, 32);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, CountsComponents) {
  // Two disjoint tetrahedra.
  Eigen::MatrixX3d V(8, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 0, 0, 6, 0, 0, 5, 1, 0, 5, 0, 1;
  Eigen::MatrixX3i F(8, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 4, 6, 5, 4, 5, 7, 4, 7, 6, 5, 6, 7;
  const Topology t = topology(make_mesh(V, F));
  EXPECT_EQ(t.components, 2);
  EXPECT_EQ(t.euler_characteristic, 4);
  EXPECT_EQ(t.genus, 0);
}

}  // namespace
}  // namespace gics
