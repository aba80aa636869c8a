// SPDX-License-Identifier: MIT
// Decimation keeps what the stability study relies on: the vertex count asked for, surviving
// vertices at their exact positions and in their order, the topology, and a vertex map that
// round-trips through its .vts-style file.
#include "gics/core/mesh/decimation.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/mesh/topology.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

namespace gics {
namespace {

TEST(Decimation, ReachesTheTargetAndKeepsSurvivorsInPlace) {
  const Mesh sphere = procedural::icosphere(1.0, 3);
  ASSERT_EQ(sphere.n_vertices(), 642);
  const Decimation d = decimate(sphere, 200);
  EXPECT_EQ(d.mesh.n_vertices(), 200);
  ASSERT_EQ(d.vertex_map.size(), 200u);
  for (size_t k = 0; k < d.vertex_map.size(); ++k) {
    const int h = d.vertex_map[k];
    ASSERT_GE(h, 0);
    ASSERT_LT(h, sphere.n_vertices());
    if (k > 0) {
      EXPECT_LT(d.vertex_map[k - 1], h) << "survivors keep their relative order";
    }
    EXPECT_EQ(d.mesh.V().row(static_cast<Eigen::Index>(k)), sphere.V().row(h))
        << "vertex " << k << " moved";
  }
  // A closed genus-0 surface stays one: V - E + F = 2.
  EXPECT_EQ(d.mesh.n_vertices() - d.mesh.n_edges() + d.mesh.n_faces(), 2);
}

TEST(Decimation, KeepsTheGenusOfATorus) {
  const Mesh torus = procedural::torus(2.0, 0.8, 40, 16);
  const Decimation d = decimate(torus, 300);
  EXPECT_EQ(d.mesh.n_vertices(), 300);
  EXPECT_EQ(d.mesh.n_vertices() - d.mesh.n_edges() + d.mesh.n_faces(), 0);
}

TEST(Decimation, TargetAtOrAboveTheCountIsTheIdentityAndTooFewIsRefused) {
  const Mesh sphere = procedural::icosphere(1.0, 2);
  const Decimation same = decimate(sphere, sphere.n_vertices() + 5);
  EXPECT_EQ(same.mesh.n_vertices(), sphere.n_vertices());
  for (int k = 0; k < sphere.n_vertices(); ++k) EXPECT_EQ(same.vertex_map[k], k);
  EXPECT_THROW(decimate(sphere, 3), InvalidArgument);
}

TEST(Decimation, NearestVertexMapRecoversTheCollapseMap) {
  const Mesh sphere = procedural::icosphere(1.0, 3);
  const Decimation d = decimate(sphere, 150);
  EXPECT_EQ(nearest_vertex_map(d.mesh, sphere), d.vertex_map);
  const std::vector<int> self = nearest_vertex_map(sphere, sphere);
  for (int k = 0; k < sphere.n_vertices(); ++k) EXPECT_EQ(self[k], k);
}

TEST(Decimation, OffAndVertexMapFilesRoundTrip) {
  const Mesh torus = procedural::torus(2.0, 0.8, 30, 12);
  const Decimation d = decimate(torus, 120);
  const auto off = test::temp_dir() / "low.off";
  write_off(off, d.mesh);
  write_vertex_map(vertex_map_path(off), d.vertex_map);
  EXPECT_EQ(vertex_map_path(off).filename(), "low.vmap");
  const Mesh back = load_mesh(off).mesh;
  EXPECT_EQ(back.V(), d.mesh.V()) << "OFF coordinates are written to round-trip precision";
  EXPECT_EQ(back.F(), d.mesh.F());
  EXPECT_EQ(read_vts(vertex_map_path(off), torus.n_vertices()), d.vertex_map);
}

}  // namespace
}  // namespace gics
