// SPDX-License-Identifier: MIT
// Fast marching against analytic distances. FMM is first order: every bound below is a small
// multiple of the mean edge length h of the mesh it is checked on.
#include "gics/core/geodesic/fmm_solver.h"
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

namespace gics {
namespace {

struct Errors {
  double mean = 0.0;  ///< mean absolute error
  double max = 0.0;   ///< largest absolute error
};

Errors errors(const Eigen::VectorXd& d, const std::function<double(int)>& exact) {
  Errors e;
  for (int v = 0; v < d.size(); ++v) {
    const double err = std::abs(d[v] - exact(v));
    e.mean += err / static_cast<double>(d.size());
    e.max = std::max(e.max, err);
  }
  return e;
}

/// FMM from vertex v on a plane patch, against the Euclidean distance.
Errors plane_errors(const Mesh& mesh, int source, FmmOptions options = {}) {
  const Eigen::VectorXd d = FmmSolver(mesh, options).solve(Source::vertex(source)).values;
  const Eigen::RowVector3d x = mesh.V().row(source);
  return errors(d, [&](int v) { return (mesh.V().row(v) - x).norm(); });
}

int centre_vertex(int n) {
  return (n / 2) * (n + 1) + n / 2;
}

TEST(FmmSolver, ZeroAtSourceNonNegativeAndBelowDijkstra) {
  const Mesh mesh = procedural::plane_patch(1.0, 1.0, 20, 20, 0.3);
  const Source s = Source::vertex(centre_vertex(20));
  const Eigen::VectorXd fmm = FmmSolver(mesh).solve(s).values;
  const Eigen::VectorXd graph = DijkstraSolver(mesh).solve(s).values;
  EXPECT_EQ(fmm[centre_vertex(20)], 0.0);
  EXPECT_GE(fmm.minCoeff(), 0.0);
  // Every edge path is among FMM's candidates, so it never exceeds the graph distance.
  for (int v = 0; v < mesh.n_vertices(); ++v) EXPECT_LE(fmm[v], graph[v] + 1e-12);
}

TEST(FmmSolver, PlaneIsEuclideanWithinFirstOrderError) {
  for (const int n : {16, 32}) {
    const Mesh mesh = procedural::plane_patch(2.0, 2.0, n, n);
    const double h = mesh.mean_edge_length();
    const Errors e = plane_errors(mesh, centre_vertex(n));
    EXPECT_LT(e.max, 0.5 * h) << "n = " << n;
    EXPECT_LT(e.mean, 0.25 * h) << "n = " << n;
  }
}

TEST(FmmSolver, ErrorDecreasesUnderRefinement) {
  // First order up to a logarithmic factor: each halving of h must cut the mean error.
  std::vector<double> means;
  for (const int n : {8, 16, 32, 64}) {
    const Mesh mesh = procedural::plane_patch(2.0, 2.0, n, n, 0.25);
    means.push_back(plane_errors(mesh, centre_vertex(n)).mean);
    if (means.size() > 1) {
      EXPECT_LT(means.back(), 0.9 * means[means.size() - 2]) << "n = " << n;
    }
  }
  EXPECT_LT(means[3], 0.6 * means[1]);
}

TEST(FmmSolver, SphereGivesGreatCircleDistances) {
  const double R = 2.0;
  const Mesh mesh = procedural::icosphere(R, 4);
  ASSERT_EQ(mesh.n_vertices(), 2562);
  const double h = mesh.mean_edge_length();
  const int source = 0;
  const Eigen::Vector3d x = mesh.V().row(source);
  const Eigen::VectorXd d = FmmSolver(mesh).solve(Source::vertex(source)).values;
  const Errors e = errors(d, [&](int v) {
    return R * std::acos(std::clamp(mesh.V().row(v).dot(x) / (R * R), -1.0, 1.0));
  });
  EXPECT_LT(e.max, 1.0 * h);
  EXPECT_LT(e.mean, 0.5 * h);
}

TEST(FmmSolver, CylinderGivesUnrolledDistances) {
  const double R = 1.0, height = 3.0;
  const int around = 64, along = 48;
  const Mesh mesh = procedural::cylinder(R, height, around, along);
  const double h = mesh.mean_edge_length();
  const int source = (along / 2) * around;  // angle 0, half height
  const Eigen::VectorXd d = FmmSolver(mesh).solve(Source::vertex(source)).values;
  // The polygon's side replaces the arc: unroll with the polygon's perimeter.
  const double side = 2.0 * R * std::sin(std::numbers::pi / around);
  const Errors e = errors(d, [&](int v) {
    const int i = v % around, j = v / around;
    const double du = std::min(i, around - i) * side, dz = (j - along / 2) * height / along;
    return std::hypot(du, dz);
  });
  EXPECT_LT(e.max, 1.5 * h);
  EXPECT_LT(e.mean, 0.5 * h);
}

TEST(FmmSolver, StraightPolylineGivesDistanceToTheSegment) {
  const int n = 32;
  const Mesh mesh = procedural::plane_patch(2.0, 2.0, n, n);
  const double h = mesh.mean_edge_length();
  SurfacePolyline line;  // along the grid line y = 1 from x = 0.5 to x = 1.5
  for (int i = 8; i <= 24; ++i) line.points.push_back(vertex_point(mesh, (n / 2) * (n + 1) + i));
  const Eigen::VectorXd d = FmmSolver(mesh).solve(Source::polyline(line)).values;
  const Errors e = errors(d, [&](int v) {
    const Eigen::Vector3d p = mesh.V().row(v);
    const double x = std::clamp(p.x(), 0.5, 1.5);
    return std::hypot(p.x() - x, p.y() - 1.0);
  });
  EXPECT_LT(e.max, 0.5 * h);
  EXPECT_LT(e.mean, 0.15 * h);
  for (int i = 8; i <= 24; ++i) EXPECT_EQ(d[(n / 2) * (n + 1) + i], 0.0);
}

/// Rows of thin isosceles triangles: row j is shifted by half a cell when j is odd, cells are
/// `aspect` times wider than rows are high. With aspect 4 every triangle has a 127° corner.
Mesh sheared_lattice(int nx, int ny, double aspect) {
  const double dx = 1.0 / nx, dy = dx / aspect;
  Eigen::MatrixX3d V((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) V.row(j * (nx + 1) + i) << (i + 0.5 * (j % 2)) * dx, j * dy, 0.0;
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      if (j % 2 == 0) {
        faces.emplace_back(a, b, c);
        faces.emplace_back(b, d, c);
      } else {
        faces.emplace_back(a, d, c);
        faces.emplace_back(a, b, d);
      }
    }
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) F.row(static_cast<Eigen::Index>(f)) = faces[f];
  return make_mesh(V, F, "sheared lattice");
}

TEST(FmmSolver, ObtuseTrianglesAreUnfolded) {
  const int nx = 24, ny = 96;
  const Mesh mesh = sheared_lattice(nx, ny, 4.0);
  const double dx = 1.0 / nx;
  const int source = (ny / 2) * (nx + 1) + nx / 2;
  const Errors unfolded = plane_errors(mesh, source);
  const Errors naive = plane_errors(mesh, source, {.unfolding_depth = 0});
  // Half the longest edge: without unfolding, fronts crossing the obtuse corners fall back to
  // edge paths, whose error does not shrink under refinement, and exceed it several times.
  EXPECT_LT(unfolded.mean, 0.5 * dx);
  EXPECT_LT(unfolded.max, 1.0 * dx);
  EXPECT_GT(naive.mean, 0.5 * dx);
}

TEST(FmmSolver, RejectsInvalidSource) {
  const Mesh mesh = procedural::plane_patch(1.0, 1.0, 4, 4);
  EXPECT_THROW(FmmSolver(mesh).solve(Source::vertex(25)), InvalidArgument);
}

TEST(FmmSolver, SolveManyMatchesSolveForAnyThreadCount) {
  const Mesh mesh = procedural::icosphere(1.0, 3);
  const FmmSolver solver(mesh);
  std::vector<Source> sources;
  for (int v = 0; v < mesh.n_vertices(); v += 61) sources.push_back(Source::vertex(v));
  sources.push_back(Source::point({5, {0.2, 0.3, 0.5}}));
  const auto one = solver.solve_many(sources, {.threads = 1});
  const auto two = solver.solve_many(sources, {.threads = 2});
  for (std::size_t i = 0; i < sources.size(); ++i) {
    EXPECT_EQ(one[i].values, solver.solve(sources[i]).values);
    EXPECT_EQ(one[i].values, two[i].values);
    EXPECT_EQ(one[i].method, Method::fmm);
  }
}

TEST(FmmSolver, RealMeshIsConnectedAndBelowGraphDistance) {
  GICS_REQUIRE_DATA();
  const Mesh mesh = load_mesh(test::data_dir() / "single/cgal/man_6890.off").mesh;
  ASSERT_EQ(mesh.n_vertices(), 6889);
  const Source s = Source::vertex(1377);
  const Eigen::VectorXd fmm = FmmSolver(mesh).solve(s).values;
  const Eigen::VectorXd graph = DijkstraSolver(mesh).solve(s).values;
  EXPECT_TRUE(fmm.allFinite());
  for (int v = 0; v < mesh.n_vertices(); ++v) EXPECT_LE(fmm[v], graph[v] + 1e-12);
  // Geodesic distance is at least the straight-line distance; first-order FMM may undershoot
  // it by a fraction of an edge.
  const double h = mesh.mean_edge_length();
  for (int v = 0; v < mesh.n_vertices(); ++v)
    EXPECT_GE(fmm[v], (mesh.V().row(v) - mesh.V().row(1377)).norm() - 0.5 * h) << v;
}

}  // namespace
}  // namespace gics
