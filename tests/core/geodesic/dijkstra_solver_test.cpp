// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace gics {
namespace {

constexpr int kN = 12;       // cells per side
constexpr double kH = 0.25;  // cell size
// plane_patch cuts cell (i, j) along the diagonal from (i, j) to (i+1, j+1).
const Mesh& grid() {
  static const Mesh mesh = procedural::plane_patch(kN * kH, kN * kH, kN, kN);
  return mesh;
}
int vid(int i, int j) {
  return j * (kN + 1) + i;
}

/// The shortest path in a grid whose cells have one diagonal, in the (+,+) direction: steps
/// along the diagonal where both offsets have the same sign, axis steps for the rest.
double graph_distance(int di, int dj) {
  const int a = std::abs(di), b = std::abs(dj);
  if ((di >= 0) != (dj >= 0)) return kH * (a + b);
  return kH * (std::max(a, b) - std::min(a, b)) + kH * std::sqrt(2.0) * std::min(a, b);
}

TEST(DijkstraSolver, FixtureSizes) {
  ASSERT_EQ(grid().n_vertices(), (kN + 1) * (kN + 1));
}

TEST(DijkstraSolver, EqualsTheGraphDistanceOnAGrid) {
  const DijkstraSolver solver(grid());
  for (const auto& [i0, j0] : {std::pair{0, 0}, std::pair{5, 7}, std::pair{12, 3}}) {
    const Eigen::VectorXd d = solver.solve(Source::vertex(vid(i0, j0))).values;
    EXPECT_EQ(d[vid(i0, j0)], 0.0);
    for (int j = 0; j <= kN; ++j)
      for (int i = 0; i <= kN; ++i) {
        const int v = vid(i, j);
        EXPECT_NEAR(d[v], graph_distance(i - i0, j - j0), 1e-12) << "vertex " << v;
        const double euclid = (grid().V().row(v) - grid().V().row(vid(i0, j0))).norm();
        EXPECT_GE(d[v], euclid - 1e-12);
        if (i == i0 || j == j0 || i - i0 == j - j0) {  // straight along edges
          EXPECT_NEAR(d[v], euclid, 1e-12);
        }
      }
  }
}

TEST(DijkstraSolver, PointSourceStartsFromExactSeeds) {
  const DijkstraSolver solver(grid());
  const Source s = Source::point({10, {0.2, 0.3, 0.5}});
  const Eigen::VectorXd d = solver.solve(s).values;
  const Eigen::Vector3d x = position(grid(), {10, {0.2, 0.3, 0.5}});
  EXPECT_GE(d.minCoeff(), 0.0);
  for (int v = 0; v < grid().n_vertices(); ++v)
    EXPECT_GE(d[v], (grid().V().row(v).transpose() - x).norm() - 1e-12);
  for (const auto& [v, seed] : seed_distances(grid(), s)) EXPECT_EQ(d[v], seed);
}

TEST(DijkstraSolver, OtherComponentIsUnreachable) {
  Eigen::MatrixX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0;
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  const Mesh two = make_mesh(V, F);
  const Eigen::VectorXd d = DijkstraSolver(two).solve(Source::vertex(0)).values;
  EXPECT_EQ(d[1], 1.0);
  for (int v = 3; v < 6; ++v) EXPECT_TRUE(std::isinf(d[v]) && d[v] > 0);
}

TEST(DijkstraSolver, RejectsInvalidSource) {
  const DijkstraSolver solver(grid());
  EXPECT_THROW(solver.solve(Source::vertex(grid().n_vertices())), InvalidArgument);
  EXPECT_THROW(solver.solve(Source{}), InvalidArgument);
}

TEST(DijkstraSolver, SolveManyMatchesSolveForAnyThreadCount) {
  const DijkstraSolver solver(grid());
  std::vector<Source> sources;
  for (int v = 0; v < grid().n_vertices(); v += 17) sources.push_back(Source::vertex(v));
  const auto one = solver.solve_many(sources, {.threads = 1});
  const auto two = solver.solve_many(sources, {.threads = 2});
  ASSERT_EQ(one.size(), sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) {
    EXPECT_EQ(one[i].values, solver.solve(sources[i]).values);
    EXPECT_EQ(one[i].values, two[i].values);
    EXPECT_EQ(one[i].method, Method::dijkstra);
  }
}

// GeodesicSolver's default solve(source, progress), for the methods that do not poll: 0
// before, 1 after, the field of solve(), and Cancelled from either call returning false.
TEST(DijkstraSolver, DefaultProgressIsCalledBeforeAndAfter) {
  const DijkstraSolver solver(grid());
  const GeodesicSolver& base = solver;
  std::vector<double> fractions;
  const DistanceField field = base.solve(Source::vertex(vid(3, 4)), [&](double f) {
    fractions.push_back(f);
    return true;
  });
  EXPECT_EQ(field.values, solver.solve(Source::vertex(vid(3, 4))).values);
  EXPECT_EQ(fractions, (std::vector<double>{0.0, 1.0}));
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}}) {
    std::size_t calls = 0;
    EXPECT_THROW(base.solve(Source::vertex(0), [&](double) { return ++calls < n; }), Cancelled);
    EXPECT_EQ(calls, n);
  }
  EXPECT_THROW(base.solve(Source::vertex(-1), [](double) { return true; }), InvalidArgument);
}

}  // namespace
}  // namespace gics
