// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/heat_solver.h"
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

using Exact = std::function<double(const Eigen::Vector3d&)>;

/// Mean relative error of `d` against `exact` over the vertices farther than 2h from the
/// source (METHOD.md excludes the source's one-ring).
double mean_relative_error(const Mesh& mesh, const Eigen::VectorXd& d, const Exact& exact) {
  double sum = 0.0;
  int count = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const double e = exact(mesh.V().row(v).transpose());
    if (e <= 2.0 * mesh.mean_edge_length()) continue;
    sum += std::abs(d[v] - e) / e;
    ++count;
  }
  return sum / count;
}

/// The vertex closest to p.
int nearest_vertex(const Mesh& mesh, const Eigen::Vector3d& p) {
  Eigen::Index best = 0;
  (mesh.V().rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

double sphere_error(int subdivisions) {
  const double R = 2.0;
  const Mesh mesh = procedural::icosphere(R, subdivisions);
  const int s = 0;
  const Eigen::Vector3d p = mesh.V().row(s);
  const DistanceField field = HeatSolver(mesh).solve(Source::vertex(s));
  return mean_relative_error(mesh, field.values, [&](const Eigen::Vector3d& q) {
    return R * std::acos(std::clamp(p.dot(q) / (R * R), -1.0, 1.0));
  });
}

TEST(HeatSolver, PlaneGivesEuclideanDistance) {
  const Mesh mesh = procedural::plane_patch(2.0, 2.0, 40, 40, 0.25, 4);
  const int s = nearest_vertex(mesh, Eigen::Vector3d(1.0, 1.0, 0.0));
  const Eigen::Vector3d p = mesh.V().row(s);
  const DistanceField field = HeatSolver(mesh).solve(Source::vertex(s));
  EXPECT_EQ(field.method, Method::heat);
  EXPECT_EQ(field.values[s], 0.0);
  EXPECT_GE(field.values.minCoeff(), 0.0);
  // t = h² smooths the distance by O(h) near the source; far away the error is a few percent.
  EXPECT_LT(mean_relative_error(mesh, field.values,
                                [&](const Eigen::Vector3d& q) { return (q - p).norm(); }),
            0.05);
}

TEST(HeatSolver, SphereGivesGreatCircleDistanceAndConvergesUnderRefinement) {
  const double e3 = sphere_error(3), e4 = sphere_error(4), e5 = sphere_error(5);
  EXPECT_LT(e4, e3);
  EXPECT_LT(e5, e4);
  EXPECT_LT(e5, 0.02);
}

TEST(HeatSolver, CylinderGivesUnrolledDistance) {
  const double R = 1.0, H = 4.0;
  const Mesh mesh = procedural::cylinder(R, H, 64, 64);
  const int s = nearest_vertex(mesh, Eigen::Vector3d(R, 0.0, H / 2));
  const Eigen::Vector3d p = mesh.V().row(s);
  const Exact exact = [&](const Eigen::Vector3d& q) {
    const double angle = std::abs(std::atan2(q.y(), q.x()) - std::atan2(p.y(), p.x()));
    const double arc = R * std::min(angle, 2 * std::numbers::pi - angle);
    return std::hypot(arc, q.z() - p.z());
  };
  for (const HeatBoundary boundary : {HeatBoundary::neumann, HeatBoundary::averaged}) {
    HeatOptions options;
    options.boundary = boundary;
    const DistanceField field = HeatSolver(mesh, options).solve(Source::vertex(s));
    EXPECT_LT(mean_relative_error(mesh, field.values, exact), 0.03);
  }
}

TEST(HeatSolver, ZeroOnSourceNonNegativeAndNearlySymmetric) {
  const Mesh mesh = procedural::icosphere(1.0, 4);
  const HeatSolver solver(mesh);
  const std::vector<int> vertices = {0, 17, 400, 1234, 2500};
  std::vector<Eigen::VectorXd> d;
  for (const int v : vertices) {
    d.push_back(solver.solve(Source::vertex(v)).values);
    EXPECT_EQ(d.back()[v], 0.0);
    EXPECT_GE(d.back().minCoeff(), 0.0);
    EXPECT_TRUE(d.back().allFinite());
  }
  for (size_t a = 0; a < vertices.size(); ++a)
    for (size_t b = a + 1; b < vertices.size(); ++b)
      EXPECT_NEAR(d[a][vertices[b]], d[b][vertices[a]], mesh.mean_edge_length());
}

TEST(HeatSolver, SurfacePointAndSegmentSources) {
  const int n = 40;
  const Mesh mesh = procedural::plane_patch(2.0, 2.0, n, n);
  const HeatSolver solver(mesh);
  // A point inside a face near the middle.
  const int f = 2 * ((n / 2) * n + n / 2);
  const SurfacePoint point{f, Eigen::Vector3d(0.2, 0.3, 0.5)};
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int c = 0; c < 3; ++c) p += point.bary[c] * mesh.V().row(mesh.F()(f, c)).transpose();
  const DistanceField from_point = solver.solve(Source::point(point));
  EXPECT_LT(mean_relative_error(mesh, from_point.values,
                                [&](const Eigen::Vector3d& q) { return (q - p).norm(); }),
            0.05);
}

TEST(HeatSolver, SegmentSourceConvergesToDistanceFromTheSegment) {
  // The segment y = 1, x in [0.5, 1.5], through grid vertices j = n/2, i = n/4 .. 3n/4. The heat
  // method's φ is not constant along a curve source: near the ends it rises by O(h).
  const Exact exact = [](const Eigen::Vector3d& q) {
    return std::hypot(std::max({0.5 - q.x(), q.x() - 1.5, 0.0}), q.y() - 1.0);
  };
  double previous = std::numeric_limits<double>::infinity();
  for (const int n : {40, 80}) {
    const Mesh mesh = procedural::plane_patch(2.0, 2.0, n, n);
    SurfacePolyline line;
    for (int i = n / 4; i <= 3 * n / 4; ++i)
      line.points.push_back(vertex_point(mesh, (n / 2) * (n + 1) + i));
    const DistanceField field = HeatSolver(mesh).solve(Source::polyline(line));
    const double error = mean_relative_error(mesh, field.values, exact);
    EXPECT_LT(error, 0.1);
    EXPECT_LT(error, previous);
    previous = error;
    for (int i = n / 4; i <= 3 * n / 4; ++i)
      EXPECT_LT(field.values[(n / 2) * (n + 1) + i], 2.0 * mesh.mean_edge_length());
  }
}

TEST(HeatSolver, IntrinsicDelaunayHelpsOnASkewedMesh) {
  const Mesh flat = procedural::plane_patch(1.0, 1.0, 30, 30, 0.2, 5);
  Eigen::MatrixX3d V = flat.V();
  V.col(0) += 3.0 * V.col(1);
  const Mesh mesh = make_mesh(V, flat.F(), "skewed");
  const int s = nearest_vertex(mesh, Eigen::Vector3d(2.0, 0.5, 0.0));
  const Eigen::Vector3d p = mesh.V().row(s);
  const Exact exact = [&](const Eigen::Vector3d& q) { return (q - p).norm(); };
  HeatOptions extrinsic;
  extrinsic.intrinsic_delaunay = false;
  const HeatSolver with(mesh), without(mesh, extrinsic);
  EXPECT_GT(with.intrinsic_flips(), 0);
  EXPECT_EQ(without.intrinsic_flips(), 0);
  EXPECT_LT(mean_relative_error(mesh, with.solve(Source::vertex(s)).values, exact),
            mean_relative_error(mesh, without.solve(Source::vertex(s)).values, exact));
}

TEST(HeatSolver, OtherComponentsAndUnusedVerticesAreUnreachable) {
  const Mesh a = procedural::icosphere(1.0, 2);
  Eigen::MatrixX3d V(2 * a.n_vertices() + 1, 3);
  V << a.V(), a.V().rowwise() + Eigen::RowVector3d(5.0, 0.0, 0.0),
      Eigen::RowVector3d(9.0, 9.0, 9.0);
  Eigen::MatrixX3i F(2 * a.n_faces(), 3);
  F << a.F(), a.F().array() + a.n_vertices();
  const Mesh mesh = make_mesh(V, F, "two spheres");
  ASSERT_EQ(mesh.n_vertices(), 2 * a.n_vertices() + 1);
  const HeatSolver solver(mesh);
  for (const int s : {3, a.n_vertices() + 3}) {
    const Eigen::VectorXd d = solver.solve(Source::vertex(s)).values;
    const Eigen::VectorXd single = HeatSolver(a).solve(Source::vertex(3)).values;
    const int own = s < a.n_vertices() ? 0 : a.n_vertices(), other = a.n_vertices() - own;
    EXPECT_EQ(d[s], 0.0);
    EXPECT_TRUE(d.segment(own, a.n_vertices()).allFinite());
    EXPECT_LE((d.segment(own, a.n_vertices()) - single).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_TRUE(
        (d.segment(other, a.n_vertices()).array() == std::numeric_limits<double>::infinity())
            .all());
    EXPECT_EQ(d[mesh.n_vertices() - 1], std::numeric_limits<double>::infinity());
  }
  // A source on both spheres: each is shifted to zero on its own part.
  const Source both{{SourceElement(3), SourceElement(a.n_vertices() + 10)}};
  const Eigen::VectorXd d = solver.solve(both).values;
  EXPECT_EQ(d[3], 0.0);
  EXPECT_EQ(d[a.n_vertices() + 10], 0.0);
}

std::vector<Source> some_sources(const Mesh& mesh, int count) {
  std::vector<Source> sources;
  for (int i = 0; i < count; ++i) {
    if (i % 5 == 4)
      sources.push_back(
          Source::point({(i * 37) % mesh.n_faces(), Eigen::Vector3d(0.5, 0.25, 0.25)}));
    else
      sources.push_back(Source::vertex((i * 97) % mesh.n_vertices()));
  }
  return sources;
}

TEST(HeatSolver, SolveManyIsBitIdenticalToSolveForAnyThreadsAndBatch) {
  const Mesh mesh = procedural::cylinder(1.0, 2.0, 32, 16);
  const std::vector<Source> sources = some_sources(mesh, 37);
  HeatOptions small_batches;
  small_batches.batch_size = 5;
  small_batches.boundary = HeatBoundary::averaged;
  for (const HeatOptions& options : {HeatOptions{}, small_batches}) {
    const HeatSolver solver(mesh, options);
    std::vector<Eigen::VectorXd> single;
    for (const Source& s : sources) single.push_back(solver.solve(s).values);
    for (const int threads : {1, 2}) {
      const std::vector<DistanceField> many = solver.solve_many(sources, {.threads = threads});
      ASSERT_EQ(many.size(), sources.size());
      for (size_t i = 0; i < sources.size(); ++i)
        EXPECT_TRUE((many[i].values.array() == single[i].array()).all())
            << "source " << i << ", threads " << threads;
    }
  }
}

TEST(HeatSolver, HeatThatUnderflowsToZeroStillGivesFiniteDistances) {
  // With a tiny t the heat decays by ~t/h² per ring and is exactly 0 far from the source, so
  // ∇u = 0 there: X must be 0, not −∇u/0. Sources at both ends of a strip share each batch,
  // so vectorized lanes with and without heat meet in one face.
  const Mesh mesh = procedural::plane_patch(20.0, 0.4, 200, 4);
  const HeatSolver solver(mesh, {.t_factor = 1e-3});
  const std::vector<Source> sources = {Source::vertex(0), Source::vertex(mesh.n_vertices() - 1),
                                       Source::vertex(3), Source::vertex(mesh.n_vertices() - 4)};
  const std::vector<DistanceField> many = solver.solve_many(sources, {.threads = 1});
  for (size_t i = 0; i < sources.size(); ++i) {
    const Eigen::VectorXd single = solver.solve(sources[i]).values;
    EXPECT_TRUE(single.allFinite()) << "source " << i;
    EXPECT_GE(single.minCoeff(), 0.0);
    EXPECT_TRUE((many[i].values.array() == single.array()).all()) << "source " << i;
  }
}

TEST(HeatSolver, ProgressReachesOneAndCancellationThrows) {
  const Mesh mesh = procedural::icosphere(1.0, 2);
  const HeatSolver solver(mesh);
  const std::vector<Source> sources = some_sources(mesh, 40);
  std::vector<double> reported;
  solver.solve_many(sources, {.threads = 2, .progress = [&](double f) {
                                reported.push_back(f);
                                return true;
                              }});
  ASSERT_FALSE(reported.empty());
  EXPECT_TRUE(std::is_sorted(reported.begin(), reported.end()));
  EXPECT_DOUBLE_EQ(reported.back(), 1.0);
  size_t received = 0;
  EXPECT_THROW(solver.solve_many(sources, [&](std::size_t, DistanceField&&) { ++received; },
                                 {.threads = 2, .progress = [](double) { return false; }}),
               Cancelled);
  EXPECT_LT(received, sources.size());
}

TEST(HeatSolver, RejectsInvalidSourcesAndOptions) {
  const Mesh mesh = procedural::icosphere(1.0, 1);
  const HeatSolver solver(mesh);
  EXPECT_THROW(solver.solve(Source::vertex(-1)), InvalidArgument);
  EXPECT_THROW(solver.solve(Source::vertex(mesh.n_vertices())), InvalidArgument);
  EXPECT_THROW(solver.solve(Source{}), InvalidArgument);
  EXPECT_THROW(solver.solve(Source::point({mesh.n_faces(), Eigen::Vector3d(1, 0, 0)})),
               InvalidArgument);
  const std::vector<Source> sources = {Source::vertex(0), Source::vertex(-5)};
  size_t received = 0;
  EXPECT_THROW(solver.solve_many(sources, [&](std::size_t, DistanceField&&) { ++received; }),
               InvalidArgument);
  EXPECT_EQ(received, 0U);
  EXPECT_THROW(HeatSolver(mesh, {.t_factor = 0.0}), InvalidArgument);
  EXPECT_THROW(HeatSolver(mesh, {.batch_size = 0}), InvalidArgument);
}

TEST(HeatSolver, RealMeshFieldIsSaneAndSymmetric) {
  GICS_REQUIRE_DATA();
  const Mesh mesh = load_mesh(test::data_dir() / "single/cgal/man_6890.off").mesh;
  ASSERT_EQ(mesh.n_vertices(), 6889);
  const HeatSolver solver(mesh);
  const int a = 100, b = 5000;
  const Eigen::VectorXd da = solver.solve(Source::vertex(a)).values,
                        db = solver.solve(Source::vertex(b)).values;
  EXPECT_TRUE(da.allFinite());
  EXPECT_EQ(da[a], 0.0);
  EXPECT_GE(da.minCoeff(), 0.0);
  EXPECT_NEAR(da[b], db[a], 0.02 * da[b]);
  // The distance is 1-Lipschitz along edges, up to the method's smoothing.
  for (int e = 0; e < mesh.n_edges(); ++e)
    EXPECT_LE(std::abs(da[mesh.E()(e, 0)] - da[mesh.E()(e, 1)]), 1.5 * mesh.edge_lengths()[e]);
}

}  // namespace
}  // namespace gics
