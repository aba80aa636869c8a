// SPDX-License-Identifier: MIT
// Decimation keeps what the stability study relies on: the vertex count asked for, surviving
// vertices at their exact positions and in their order, the topology, and a vertex map that
// round-trips through its .vts-style file.
#include "gics/core/mesh/decimation.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/mesh/topology.h"
#include "gics/core/support/error.h"
#include "gics/core/support/progress.h"

#include "test_paths.h"

#include "progress_log.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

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

using test::expect_rising_to_one;
using test::ProgressLog;

// The progress is polled along the collapses (through a decimater module that allows every
// collapse) and changes nothing: the same mesh and map, with normal flips refused or not.
TEST(Decimation, ProgressRisesToOneAndChangesNothing) {
  const Mesh sphere = procedural::icosphere(1.0, 4);
  for (const bool flips : {true, false}) {
    const Decimation plain = decimate(sphere, 500, {.prevent_normal_flips = flips});
    ProgressLog log;
    const Decimation polled =
        decimate(sphere, 500, {.prevent_normal_flips = flips, .progress = log.accept()});
    EXPECT_EQ(polled.mesh.V(), plain.mesh.V());
    EXPECT_EQ(polled.mesh.F(), plain.mesh.F());
    EXPECT_EQ(polled.vertex_map, plain.vertex_map);
    expect_rising_to_one(log.fractions);
    EXPECT_GE(log.fractions.size(), 10u) << "polled along the collapses";
    EXPECT_GT(log.fractions[log.fractions.size() - 2], 0.9);
  }
  ProgressLog same;
  decimate(sphere, sphere.n_vertices(), {.progress = same.accept()});
  EXPECT_EQ(same.fractions, (std::vector<double>{0.0, 1.0}));
}

// The call that returns false is the last, wherever it falls (before the copy, while the
// queue is set up, amid the collapses, at the end); what the progress throws comes out as is.
TEST(Decimation, ProgressReturningFalseThrowsCancelledAtOnce) {
  const Mesh sphere = procedural::icosphere(1.0, 4);
  ProgressLog full;
  decimate(sphere, 500, {.progress = full.accept()});
  const std::size_t calls = full.fractions.size();
  ASSERT_GE(calls, 10u);
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}, calls / 2, calls - 1, calls}) {
    ProgressLog log;
    EXPECT_THROW(decimate(sphere, 500, {.progress = log.stop_at(n)}), Cancelled) << n;
    EXPECT_EQ(log.fractions.size(), n);
  }
  int seen = 0;
  const Progress throwing = [&](double) {
    if (++seen == 3) throw std::runtime_error("from the progress");
    return true;
  };
  EXPECT_THROW(decimate(sphere, 500, {.progress = throwing}), std::runtime_error);
  EXPECT_EQ(seen, 3);
}

/// nearest_vertex_map() as it was: every pair compared, the first strictly nearer one kept.
std::vector<int> brute_force_map(const Mesh& low, const Mesh& high) {
  std::vector<int> map(static_cast<std::size_t>(low.n_vertices()));
  for (int k = 0; k < low.n_vertices(); ++k) {
    const Eigen::RowVector3d p = low.V().row(k);
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < high.n_vertices(); ++j) {
      const double d = (high.V().row(j) - p).squaredNorm();
      if (d < best) {
        best = d;
        map[static_cast<std::size_t>(k)] = j;
      }
    }
  }
  return map;
}

/// Two coincident copies of `mesh`: every vertex has a twin at the same place.
Mesh doubled(const Mesh& mesh) {
  const int n = mesh.n_vertices();
  Eigen::MatrixX3d V(2 * n, 3);
  V << mesh.V(), mesh.V();
  Eigen::MatrixX3i F(2 * mesh.n_faces(), 3);
  F << mesh.F(), mesh.F().array() + n;
  return make_mesh(V, F, "doubled");
}

// The k-d tree gives the brute-force map exactly, ties included (to the lowest id): vertices
// at cell centres of a square grid (four corners at the same distance, exactly), meshes with a
// twin of every vertex, points far outside the other mesh.
TEST(Decimation, NearestVertexMapIsTheBruteForceMapTiesToTheLowestId) {
  const Mesh grid = procedural::plane_patch(1.0, 1.0, 8, 8);  // spacing 1/8, exact
  Eigen::MatrixX3d centres = grid.V();
  centres.col(0).array() += 1.0 / 16;
  centres.col(1).array() += 1.0 / 16;
  const Mesh shifted = make_mesh(centres, grid.F(), "shifted");
  const std::vector<int> at_centres = nearest_vertex_map(shifted, grid);
  EXPECT_EQ(at_centres, brute_force_map(shifted, grid));
  // The centre of cell (0, 0) is as near to its four corners: the lowest id is vertex 0.
  EXPECT_EQ(at_centres[0], 0);
  const Mesh sphere = procedural::icosphere(1.0, 3), twins = doubled(sphere);
  const std::vector<int> to_twins = nearest_vertex_map(sphere, twins);
  EXPECT_EQ(to_twins, brute_force_map(sphere, twins));
  for (int k = 0; k < sphere.n_vertices(); ++k) EXPECT_EQ(to_twins[k], k);
  const Mesh inner = procedural::icosphere(0.7, 4), far = procedural::icosphere(40.0, 2);
  const Mesh torus = procedural::torus(2.0, 0.8, 40, 16);
  for (const auto& [low, high] : {std::pair{&inner, &twins}, std::pair{&far, &torus},
                                  std::pair{&torus, &inner}, std::pair{&twins, &grid}})
    EXPECT_EQ(nearest_vertex_map(*low, *high), brute_force_map(*low, *high));
}

TEST(Decimation, NearestVertexMapProgressAndCancel) {
  const Mesh low = procedural::icosphere(0.9, 5), high = procedural::icosphere(1.0, 4);
  ASSERT_EQ(low.n_vertices(), 10242);  // three blocks of 4096
  ProgressLog log;
  EXPECT_EQ(nearest_vertex_map(low, high, log.accept()), nearest_vertex_map(low, high));
  expect_rising_to_one(log.fractions);
  EXPECT_EQ(log.fractions.size(), 4u);
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{4}}) {
    ProgressLog stop;
    EXPECT_THROW(nearest_vertex_map(low, high, stop.stop_at(n)), Cancelled) << n;
    EXPECT_EQ(stop.fractions.size(), n);
  }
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
