// SPDX-License-Identifier: MIT
// The exact solver against closed forms on polyhedra (planes, a cube, an isometrically bent
// strip), against CGAL's exact Surface_mesh_shortest_path on real meshes, and for the metric
// properties every exact distance has. Tolerances are 1e-9 relative: rounding, not resolution.
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/fmm_solver.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include "cgal_geodesic.h"
#include "test_paths.h"

#include "progress_log.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace gics {
namespace {

constexpr double kRel = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// |a − b| within kRel of the larger, or of `scale` near zero.
void expect_close(const Eigen::VectorXd& d, const Eigen::VectorXd& expected, double scale) {
  ASSERT_EQ(d.size(), expected.size());
  int bad = 0;
  for (int v = 0; v < d.size(); ++v) {
    const double tol = kRel * std::max(std::abs(expected[v]), scale);
    if (!(std::abs(d[v] - expected[v]) <= tol) && ++bad <= 5)
      ADD_FAILURE() << "vertex " << v << ": " << d[v] << " vs " << expected[v];
  }
  EXPECT_EQ(bad, 0);
}

Eigen::VectorXd euclidean_from(const Mesh& mesh, const Eigen::Vector3d& x) {
  Eigen::VectorXd d(mesh.n_vertices());
  for (int v = 0; v < mesh.n_vertices(); ++v) d[v] = (mesh.V().row(v).transpose() - x).norm();
  return d;
}

TEST(ExactSolver, PlaneIsEuclideanFromVerticesAndPoints) {
  for (const double jitter : {0.0, 0.3}) {
    const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, jitter);
    // The jitter must not fold a triangle over (the patch would no longer be a flat disc).
    for (int f = 0; f < mesh.n_faces(); ++f) {
      const Eigen::RowVector3d a = mesh.V().row(mesh.F()(f, 0));
      ASSERT_GT((mesh.V().row(mesh.F()(f, 1)) - a).cross(mesh.V().row(mesh.F()(f, 2)) - a).z(), 0.0)
          << f;
    }
    const ExactSolver solver(mesh);
    for (const int v : {0, 7 * 25 + 11, mesh.n_vertices() - 1, 12 * 25 + 3}) {
      SCOPED_TRACE("jitter " + std::to_string(jitter) + " vertex " + std::to_string(v));
      const Eigen::VectorXd d = solver.solve(Source::vertex(v)).values;
      EXPECT_EQ(d[v], 0.0);
      expect_close(d, euclidean_from(mesh, mesh.V().row(v).transpose()), 1.0);
    }
    for (const int f : {0, 101, mesh.n_faces() / 2, mesh.n_faces() - 1}) {
      const SurfacePoint p{f, Eigen::Vector3d(0.2, 0.3, 0.5)};
      SCOPED_TRACE("jitter " + std::to_string(jitter) + " face " + std::to_string(f));
      expect_close(solver.solve(Source::point(p)).values, euclidean_from(mesh, position(mesh, p)),
                   1.0);
    }
    // A point on an edge (b2 = 0) spreads into both faces of the edge.
    const SurfacePoint on_edge{57, Eigen::Vector3d(0.4, 0.6, 0.0)};
    expect_close(solver.solve(Source::point(on_edge)).values,
                 euclidean_from(mesh, position(mesh, on_edge)), 1.0);
  }
}

/// Distances from the 3D polyline through `points` (straight segments between them).
Eigen::VectorXd euclidean_from_polyline(const Mesh& mesh,
                                        const std::vector<Eigen::Vector3d>& points) {
  Eigen::VectorXd d = Eigen::VectorXd::Constant(mesh.n_vertices(), kInf);
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    for (int v = 0; v < mesh.n_vertices(); ++v) {
      const Eigen::Vector3d x = mesh.V().row(v).transpose(), a = points[i], t = points[i + 1] - a;
      const double s = std::clamp((x - a).dot(t) / t.squaredNorm(), 0.0, 1.0);
      d[v] = std::min(d[v], (x - (a + s * t)).norm());
    }
  return d;
}

/// The surface point of a flat (z = 0) mesh at (x, y), inside some face.
SurfacePoint locate(const Mesh& mesh, const Eigen::Vector2d& x) {
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const auto corner = [&](int k) {
      return Eigen::Vector2d(mesh.V().row(mesh.F()(f, k)).head<2>());
    };
    const Eigen::Vector2d a = corner(0), u = corner(1) - a, w = corner(2) - a, q = x - a;
    const double det = u.x() * w.y() - u.y() * w.x();
    const double b1 = (q.x() * w.y() - q.y() * w.x()) / det,
                 b2 = (u.x() * q.y() - u.y() * q.x()) / det;
    if (b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0)
      return {f, Eigen::Vector3d(1.0 - b1 - b2, b1, b2)};
  }
  ADD_FAILURE() << "no face holds (" << x.transpose() << ")";
  return {};
}

/// The straight polyline through `corners` on a flat mesh, as a surface polyline: the corners
/// and every crossing of an edge, so that consecutive points share a face.
SurfacePolyline flat_polyline(const Mesh& mesh, const std::vector<Eigen::Vector2d>& corners) {
  SurfacePolyline line;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    line.points.push_back(locate(mesh, corners[i]));
    const Eigen::Vector2d p = corners[i], r = corners[i + 1] - p;
    std::vector<std::pair<double, SurfacePoint>> hits;
    for (int f = 0; f < mesh.n_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d e0 = mesh.V().row(mesh.F()(f, k)).head<2>(),
                              e = Eigen::Vector2d(
                                      mesh.V().row(mesh.F()(f, (k + 1) % 3)).head<2>()) -
                                  e0,
                              q = e0 - p;
        const double den = r.x() * e.y() - r.y() * e.x();
        if (den == 0.0) continue;
        const double t = (q.x() * e.y() - q.y() * e.x()) / den,
                     s = (q.x() * r.y() - q.y() * r.x()) / den;
        if (!(t > 1e-9 && t < 1.0 - 1e-9 && s >= 0.0 && s <= 1.0)) continue;
        SurfacePoint hit{f, Eigen::Vector3d::Zero()};
        hit.bary[k] = 1.0 - s;
        hit.bary[(k + 1) % 3] = s;
        hits.emplace_back(t, hit);
      }
    std::sort(hits.begin(), hits.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t j = 0; j < hits.size(); ++j)
      if (j == 0 || hits[j].first - hits[j - 1].first > 1e-9) line.points.push_back(hits[j].second);
  }
  line.points.push_back(locate(mesh, corners.back()));
  return line;
}

TEST(ExactSolver, PlaneSegmentIsEuclideanPointSegmentDistance) {
  for (const double jitter : {0.0, 0.3}) {
    const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, jitter);
    const ExactSolver solver(mesh);
    // Inside one face, in several directions; from a vertex to a point; along an edge.
    for (const int f : {0, 101, mesh.n_faces() / 2, mesh.n_faces() - 1}) {
      for (const auto& [a, b] :
           {std::pair{Eigen::Vector3d(0.2, 0.3, 0.5), Eigen::Vector3d(0.6, 0.3, 0.1)},
            std::pair{Eigen::Vector3d(0.1, 0.1, 0.8), Eigen::Vector3d(0.45, 0.45, 0.1)},
            std::pair{Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(0.2, 0.5, 0.3)},
            std::pair{Eigen::Vector3d(0.0, 1.0, 0.0), Eigen::Vector3d(0.0, 0.0, 1.0)}}) {
        const SurfacePoint pa{f, a}, pb{f, b};
        SCOPED_TRACE("jitter " + std::to_string(jitter) + " face " + std::to_string(f));
        expect_close(solver.solve(Source::polyline({{pa, pb}})).values,
                     euclidean_from_polyline(mesh, {position(mesh, pa), position(mesh, pb)}), 1.0);
      }
    }
  }
}

TEST(ExactSolver, PolylineAcrossFacesAndSetWithAVertex) {
  for (const double jitter : {0.0, 0.3}) {
    const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, jitter);
    const ExactSolver solver(mesh);
    const std::vector<Eigen::Vector2d> corners{{0.313, 0.217}, {1.121, 0.771}, {1.737, 0.149}};
    const SurfacePolyline line = flat_polyline(mesh, corners);
    ASSERT_GT(line.points.size(), 20u);  // it crosses many faces
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector2d& c : corners) points.emplace_back(c.x(), c.y(), 0.0);
    const Eigen::VectorXd expected = euclidean_from_polyline(mesh, points);
    SCOPED_TRACE("jitter " + std::to_string(jitter));
    expect_close(solver.solve(Source::polyline(line)).values, expected, 1.0);
    // With a vertex: the minimum of both.
    Source both = Source::polyline(line);
    const int v = 10 * 25 + 3;
    both.elements.emplace_back(v);
    expect_close(solver.solve(both).values,
                 expected.cwiseMin(euclidean_from(mesh, mesh.V().row(v).transpose())), 1.0);
  }
}

TEST(ExactSolver, BentStripKeepsSegmentDistances) {
  const Mesh flat = procedural::plane_patch(3.0, 1.0, 30, 10);
  const Mesh bent = procedural::bent_strip(3.0, 1.0, 30, 10, 1.5 * std::numbers::pi);
  const SurfacePolyline line = flat_polyline(flat, {{0.21, 0.13}, {2.43, 0.87}});
  std::vector<Eigen::Vector3d> ends{{0.21, 0.13, 0.0}, {2.43, 0.87, 0.0}};
  expect_close(ExactSolver(bent).solve(Source::polyline(line)).values,
               euclidean_from_polyline(flat, ends), 1.0);
}

TEST(ExactSolver, SegmentOnACurvedSurfaceIsTheLimitOfItsPoints) {
  // On a torus (saddles inside), the distance from an edge is the minimum over its points: it
  // lies between that minimum over n sample points and the same less half their spacing.
  const Mesh mesh = procedural::torus(2.0, 0.7, 40, 16);
  const ExactSolver solver(mesh);
  const TriMesh& m = mesh.halfedges();
  for (const int v0 : {0, 8, 200}) {
    // The edge from v0 to a neighbour (in both its faces), and a segment inside a face.
    const auto heh = *m.voh_range(TriMesh::VertexHandle(v0)).begin();
    const int f = m.face_handle(heh).idx(), v1 = m.to_vertex_handle(heh).idx();
    SurfacePoint a{f, Eigen::Vector3d::Zero()}, b{f, Eigen::Vector3d::Zero()};
    for (int k = 0; k < 3; ++k) {
      a.bary[k] = mesh.F()(f, k) == v0 ? 1.0 : 0.0;
      b.bary[k] = mesh.F()(f, k) == v1 ? 1.0 : 0.0;
    }
    const SurfacePoint c{f, Eigen::Vector3d(0.2, 0.3, 0.5)}, e{f, Eigen::Vector3d(0.6, 0.3, 0.1)};
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{c, e}}) {
      SCOPED_TRACE("vertex " + std::to_string(v0));
      const double length = (position(mesh, q) - position(mesh, p)).norm();
      const Eigen::VectorXd d = solver.solve(Source::polyline({{p, q}})).values;
      constexpr int n = 64;
      Source samples;
      for (int i = 0; i <= n; ++i)
        samples.elements.emplace_back(SurfacePoint{f, ((n - i) * p.bary + i * q.bary) / n});
      const Eigen::VectorXd upper = solver.solve(samples).values;
      for (int v = 0; v < mesh.n_vertices(); ++v) {
        EXPECT_LE(d[v], upper[v] + 1e-12) << v;
        EXPECT_GE(d[v], upper[v] - 0.5 * length / n - 1e-12) << v;
      }
    }
  }
}

TEST(ExactSolver, SetOfSourcesIsTheMinimum) {
  const Mesh mesh = procedural::plane_patch(1.0, 1.0, 16, 16, 0.3);
  const ExactSolver solver(mesh);
  const SurfacePoint p{200, Eigen::Vector3d(0.3, 0.3, 0.4)};
  Source both = Source::vertex(5);
  both.elements.emplace_back(p);
  const Eigen::VectorXd d = solver.solve(both).values;
  const Eigen::VectorXd expected = euclidean_from(mesh, mesh.V().row(5).transpose())
                                       .cwiseMin(euclidean_from(mesh, position(mesh, p)));
  expect_close(d, expected, 1.0);
}

/// The surface of the unit cube [0, 1]³, two triangles a side.
Mesh unit_cube() {
  Eigen::MatrixX3d V(8, 3);
  for (int i = 0; i < 8; ++i) V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 3, 0, 3, 1,  // z = 0
      4, 5, 7, 4, 7, 6,   // z = 1
      0, 1, 5, 0, 5, 4,   // y = 0
      2, 6, 7, 2, 7, 3,   // y = 1
      0, 4, 6, 0, 6, 2,   // x = 0
      1, 3, 7, 1, 7, 5;   // x = 1
  return make_mesh(V, F, "cube");
}

TEST(ExactSolver, CubeUnfoldedDistances) {
  const Mesh mesh = unit_cube();
  const ExactSolver solver(mesh);
  // From corner 0: the three neighbours at 1, the face diagonals at √2, the opposite corner at
  // √5 (unfold two faces: a 1 × 2 rectangle's diagonal).
  const Eigen::VectorXd d = solver.solve(Source::vertex(0)).values;
  const double s2 = std::sqrt(2.0), s5 = std::sqrt(5.0);
  Eigen::VectorXd expected(8);
  expected << 0, 1, 1, s2, 1, s2, s2, s5;
  expect_close(d, expected, 1.0);
  // From the centre of the bottom face (on the diagonal 0–3 of its triangles): its corners at
  // √½; the top corners over one side face at √(½² + 1.5²).
  const SurfacePoint centre{0, Eigen::Vector3d(0.5, 0.0, 0.5)};
  ASSERT_TRUE(position(mesh, centre).isApprox(Eigen::Vector3d(0.5, 0.5, 0.0)));
  const Eigen::VectorXd c = solver.solve(Source::point(centre)).values;
  for (int v = 0; v < 8; ++v)
    EXPECT_NEAR(c[v], v < 4 ? std::sqrt(0.5) : std::sqrt(2.5), 1e-12) << v;
  // From the middle of a side face's diagonal to the opposite side's: 2 (half a side, a side,
  // half a side, over the top or bottom), seen at the corners as the same unfoldings.
  const SurfacePoint side{4, Eigen::Vector3d(0.5, 0.0, 0.5)};  // face 0 1 5: midpoint of 0–5
  ASSERT_TRUE(position(mesh, side).isApprox(Eigen::Vector3d(0.5, 0.0, 0.5)));
  const Eigen::VectorXd s = solver.solve(Source::point(side)).values;
  for (const int v : {2, 3, 6, 7}) EXPECT_NEAR(s[v], std::sqrt(0.25 + 1.5 * 1.5), 1e-12) << v;
}

TEST(ExactSolver, BentStripKeepsFlatDistances) {
  const Mesh flat = procedural::plane_patch(3.0, 1.0, 30, 10);
  const Mesh bent = procedural::bent_strip(3.0, 1.0, 30, 10, 1.5 * std::numbers::pi);
  ASSERT_EQ(flat.n_vertices(), bent.n_vertices());
  const ExactSolver on_flat(flat), on_bent(bent);
  for (const int v : {0, 5 * 31 + 15, 10 * 31 + 30}) {
    const Eigen::VectorXd expected = euclidean_from(flat, flat.V().row(v).transpose());
    expect_close(on_bent.solve(Source::vertex(v)).values, expected, 1.0);
    expect_close(on_flat.solve(Source::vertex(v)).values, expected, 1.0);
  }
  const SurfacePoint p{123, Eigen::Vector3d(0.1, 0.6, 0.3)};
  expect_close(on_bent.solve(Source::point(p)).values, euclidean_from(flat, position(flat, p)),
               1.0);
}

TEST(ExactSolver, AgreesWithCgalOnRealMeshes) {
  GICS_REQUIRE_DATA();
  for (const char* path : {"single/cgal/elephant.off", "single/keenan_crane/spot_triangulated.obj",
                           "tosca_5k_bcicp/vtx_5k/wolf0.off"}) {
    const Mesh mesh = load_mesh(test::data_dir() / path).mesh;
    const ExactSolver solver(mesh);
    const test::CgalGeodesic cgal(mesh);
    const double scale = mesh.bounding_box().diagonal();
    for (const int v : {0, mesh.n_vertices() / 3, (2 * mesh.n_vertices()) / 3 + 1}) {
      SCOPED_TRACE(std::string(path) + " vertex " + std::to_string(v));
      expect_close(solver.solve(Source::vertex(v)).values, cgal.from_vertex(v), scale);
    }
    const SurfacePoint p{mesh.n_faces() / 2, Eigen::Vector3d(0.25, 0.35, 0.4)};
    ASSERT_TRUE(cgal.point(p).isApprox(position(mesh, p), 1e-12));
    SCOPED_TRACE(std::string(path) + " point");
    expect_close(solver.solve(Source::point(p)).values, cgal.from_point(p), scale);
  }
}

TEST(ExactSolver, ReleasingFinishedEdgesChangesNoDistanceAndBoundsTheWindows) {
  // solve() frees the windows of edges no later window can improve; solve_field() keeps all.
  // Same vertex distances to the bit, on closed and open meshes, with saddles (torus,
  // elephant), for vertex, point and polyline sources and with a radius.
  const Mesh elephant = load_mesh(test::resources_dir() / "meshes" / "elephant.off").mesh;
  const Mesh torus = procedural::torus(2.0, 0.7, 40, 16);
  const Mesh patch = procedural::plane_patch(2.0, 1.0, 30, 15, 0.3, 4);
  const Mesh sphere = procedural::icosphere(1.0, 4);
  for (const Mesh* mesh : {&elephant, &torus, &patch, &sphere}) {
    for (const double radius : {std::numeric_limits<double>::infinity(), 0.4}) {
      const double r = radius * mesh->bounding_box().diagonal();
      const ExactSolver solver(*mesh, {.max_radius = r, .release_windows_from = 0});
      const SurfacePoint p{mesh->n_faces() / 3, Eigen::Vector3d(0.2, 0.3, 0.5)};
      const SurfacePoint q{mesh->n_faces() / 3, Eigen::Vector3d(0.6, 0.1, 0.3)};
      for (const Source& source :
           {Source::vertex(mesh->n_vertices() / 2), Source::point(p), Source::polyline({{p, q}})}) {
        ExactSolver::SolveStats stats;
        const Eigen::VectorXd released = solver.solve(source, stats).values;
        const Eigen::VectorXd kept = solver.solve_field(source).vertices().values;
        ASSERT_EQ(released.size(), kept.size());
        EXPECT_TRUE((released.array() == kept.array()).all())
            << "largest difference " << (released - kept).cwiseAbs().maxCoeff();
        EXPECT_GT(stats.peak_windows, 0);
        EXPECT_LE(stats.final_windows, stats.peak_windows);
        if (std::isinf(radius) && mesh == &sphere) {
          // The wavefront's windows, not the surface's: most are gone by the end.
          EXPECT_LT(stats.final_windows, stats.peak_windows / 2);
        }
      }
    }
  }
}

TEST(ExactSolver, SymmetricAndTriangleInequality) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 40, 16);  // saddles on the inner side
  const ExactSolver solver(mesh);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, mesh.n_vertices() - 1);
  std::vector<int> ids(8);
  for (int& v : ids) v = pick(rng);
  std::vector<Eigen::VectorXd> d;
  for (const int v : ids) d.push_back(solver.solve(Source::vertex(v)).values);
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = 0; j < ids.size(); ++j) {
      EXPECT_NEAR(d[i][ids[j]], d[j][ids[i]], kRel * (1.0 + d[i][ids[j]]));
      for (std::size_t k = 0; k < ids.size(); ++k)
        EXPECT_LE(d[i][ids[k]], d[i][ids[j]] + d[j][ids[k]] + kRel);
    }
}

TEST(ExactSolver, HeatAndFmmConvergeToIt) {
  double heat_before = std::numeric_limits<double>::infinity(), fmm_before = heat_before;
  for (const int k : {2, 3, 4}) {
    const Mesh mesh = procedural::icosphere(1.0, k);
    const Source s = Source::vertex(0);
    const Eigen::VectorXd exact = ExactSolver(mesh).solve(s).values;
    const auto error = [&](const Eigen::VectorXd& d) {
      double sum = 0.0;
      for (int v = 1; v < mesh.n_vertices(); ++v) sum += std::abs(d[v] - exact[v]) / exact[v];
      return sum / (mesh.n_vertices() - 1);
    };
    const double heat = error(HeatSolver(mesh).solve(s).values),
                 fmm = error(FmmSolver(mesh).solve(s).values);
    EXPECT_LT(heat, heat_before) << k;
    EXPECT_LT(fmm, fmm_before) << k;
    heat_before = heat;
    fmm_before = fmm;
    // The polyhedron is inscribed in the sphere, so its geodesics are at most the sphere's.
    for (int v = 0; v < mesh.n_vertices(); ++v)
      EXPECT_LE(exact[v],
                std::acos(std::clamp(mesh.V().row(v).dot(mesh.V().row(0)), -1.0, 1.0)) + 1e-12);
  }
}

TEST(ExactSolver, MaxRadiusCutsOffAndKeepsTheRest) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 40, 16);
  const Eigen::VectorXd full = ExactSolver(mesh).solve(Source::vertex(3)).values;
  const double radius = 2.0;
  const Eigen::VectorXd local =
      ExactSolver(mesh, {.max_radius = radius}).solve(Source::vertex(3)).values;
  int inside = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (full[v] <= radius) {
      ++inside;
      EXPECT_NEAR(local[v], full[v], 1e-12 * (1.0 + full[v])) << v;
    } else {
      EXPECT_EQ(local[v], std::numeric_limits<double>::infinity()) << v;
    }
  }
  EXPECT_GT(inside, 20);
  EXPECT_LT(inside, mesh.n_vertices() - 20);
  EXPECT_THROW(ExactSolver(mesh, {.max_radius = 0.0}), InvalidArgument);
  EXPECT_THROW(ExactSolver(mesh, {.max_radius = std::nan("")}), InvalidArgument);
}

// Each solve reuses the workspace (queue, windows, records) of the solver's previous one: what a
// solve leaves there must not change the next, so a reused solver equals a fresh one bit for bit,
// whatever ran before (a polyline source, a bounded radius on another solver).
TEST(ExactSolver, ReusedWorkspaceEqualsAFreshSolver) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 40, 16);
  const ExactSolver reused(mesh);
  const Source polyline = Source::polyline({{SurfacePoint{10, Eigen::Vector3d(0.2, 0.3, 0.5)},
                                             SurfacePoint{10, Eigen::Vector3d(0.6, 0.2, 0.2)}}});
  for (const Source& before : {Source::vertex(0), polyline}) {
    reused.solve(before);
    for (const Source& source : {Source::vertex(321), polyline}) {
      const Eigen::VectorXd again = reused.solve(source).values;
      const Eigen::VectorXd fresh = ExactSolver(mesh).solve(source).values;
      EXPECT_TRUE((again.array() == fresh.array()).all());
    }
  }
}

TEST(ExactSolver, RefusesBadSources) {
  const Mesh mesh = procedural::plane_patch(1.0, 1.0, 4, 4);
  const ExactSolver solver(mesh);
  EXPECT_THROW(solver.solve(Source::polyline({{vertex_point(mesh, 0)}})), InvalidArgument);
  EXPECT_THROW(solver.solve(Source::vertex(mesh.n_vertices())), InvalidArgument);
  EXPECT_THROW(solver.solve(Source{}), InvalidArgument);
}

TEST(ExactSolver, UnreachedComponentIsInfiniteAndSolveManyMatchesSolve) {
  // Two disjoint triangles.
  Eigen::MatrixX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0;
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  const Mesh two = make_mesh(V, F, "two");
  const Eigen::VectorXd d = ExactSolver(two).solve(Source::vertex(0)).values;
  EXPECT_NEAR(d[1], 1.0, 1e-15);
  EXPECT_EQ(d[4], std::numeric_limits<double>::infinity());

  const Mesh mesh = procedural::torus(2.0, 0.7, 24, 12);
  const ExactSolver solver(mesh);
  std::vector<Source> sources;
  for (int v = 0; v < mesh.n_vertices(); v += 37) sources.push_back(Source::vertex(v));
  const std::vector<DistanceField> many = solver.solve_many(sources, {.threads = 2});
  for (std::size_t i = 0; i < sources.size(); ++i) {
    EXPECT_EQ(many[i].method, Method::exact);
    EXPECT_EQ(many[i].values, solver.solve(sources[i]).values) << i;
  }
  EXPECT_EQ(make_solver(mesh, Method::exact)->method(), Method::exact);
}

using test::expect_rising_to_one;
using test::ProgressLog;

// With a progress the solve polls it all along (every few thousand windows), and gives the
// same distances and windows bit for bit, whether it releases windows or keeps them.
TEST(ExactSolver, ProgressRisesToOneAndChangesNoDistance) {
  const Mesh mesh = procedural::icosphere(1.0, 4);
  ASSERT_EQ(mesh.n_vertices(), 2562);
  const Source polyline = Source::polyline({{SurfacePoint{10, Eigen::Vector3d(0.2, 0.3, 0.5)},
                                             SurfacePoint{10, Eigen::Vector3d(0.6, 0.2, 0.2)}}});
  for (const int release_from : {0, 50'000}) {
    const ExactSolver solver(mesh, {.release_windows_from = release_from});
    const GeodesicSolver& base = solver;
    for (const Source& source : {Source::vertex(7), polyline}) {
      const Eigen::VectorXd plain = solver.solve(source).values;
      ProgressLog log;
      EXPECT_EQ(base.solve(source, log.accept()).values, plain);
      expect_rising_to_one(log.fractions);
      EXPECT_GE(log.fractions.size(), 6u) << "polled along the propagation, through the base";
      EXPECT_GT(log.fractions[log.fractions.size() - 2], 0.5) << "most vertices reached";
    }
  }
  const ExactSolver solver(mesh);
  const ExactField plain = solver.solve_field(Source::vertex(7));
  ProgressLog log;
  const ExactField polled = solver.solve_field(Source::vertex(7), log.accept());
  EXPECT_EQ(polled.vertices().values, plain.vertices().values);
  EXPECT_EQ(polled.window_count(), plain.window_count());
  expect_rising_to_one(log.fractions);
  EXPECT_GE(log.fractions.size(), 6u);
}

// The call that returns false is the last: the solve throws at once, at whatever point
// (before seeding, amid the propagation, at the end), and the solver's next solve is as a
// fresh solver's.
TEST(ExactSolver, ProgressReturningFalseThrowsCancelledAtOnce) {
  const Mesh mesh = procedural::icosphere(1.0, 4);
  const ExactSolver solver(mesh);
  const Source source = Source::vertex(11);
  ProgressLog full;
  solver.solve(source, full.accept());
  const std::size_t calls = full.fractions.size();
  ASSERT_GE(calls, 6u);
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}, calls / 2, calls - 1, calls}) {
    ProgressLog log;
    EXPECT_THROW(solver.solve(source, log.stop_at(n)), Cancelled) << n;
    EXPECT_EQ(log.fractions.size(), n);
    ProgressLog field_log;
    EXPECT_THROW(solver.solve_field(source, field_log.stop_at(n)), Cancelled) << n;
    EXPECT_EQ(field_log.fractions.size(), n);
  }
  EXPECT_EQ(solver.solve(source).values, ExactSolver(mesh).solve(source).values);
  EXPECT_EQ(solver.solve(Source::vertex(900)).values,
            ExactSolver(mesh).solve(Source::vertex(900)).values);
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// A progress that returns false from its first call after `at` seconds from `start`,
/// recording when it did.
struct CancelAfter {
  Clock::time_point start = Clock::now();
  double at = 0.0, asked = -1.0;
  Progress progress() {
    return [this](double) {
      if (seconds_since(start) < at) return true;
      if (asked < 0.0) asked = seconds_since(start);
      return false;
    };
  }
};

// A cancel stops a long solve within a poll, not at its end. Timed against a full solve of the
// same mesh in the same test (0.25 s in Release), with bounds far above a poll's ~1 ms, so that
// a loaded machine only loosens them: a solve that polled only at its start and end would stop
// at the full time.
TEST(ExactSolver, CancelStopsALongSolveWithinAPoll) {
  const Mesh mesh = procedural::icosphere(1.0, 5);
  ASSERT_EQ(mesh.n_vertices(), 10242);
  const ExactSolver solver(mesh);
  const Source source = Source::vertex(0);
  std::vector<double> times;
  const Clock::time_point start = Clock::now();
  solver.solve(source, [&](double) {
    times.push_back(seconds_since(start));
    return true;
  });
  const double full = seconds_since(start);
  double gap = times.front();
  for (std::size_t i = 1; i < times.size(); ++i) gap = std::max(gap, times[i] - times[i - 1]);
  EXPECT_LT(gap, full / 4) << "polls " << times.size() << " times in " << full << " s";

  CancelAfter cancel{.at = full / 8};
  EXPECT_THROW(solver.solve(source, cancel.progress()), Cancelled);
  const double stopped = seconds_since(cancel.start);
  ASSERT_GE(cancel.asked, cancel.at);
  EXPECT_LT(stopped - cancel.at, full / 2) << "full solve " << full << " s, cancel asked at "
                                           << cancel.at << " s, stopped at " << stopped << " s";
  EXPECT_LT(stopped, 0.75 * full);
}

// solve_many's default passes a progress to each solve: the fractions still rise to 1 (with
// calls from inside the solves), the fields are those of solve(), and a cancel stops the
// solves running, rather than waiting for them to finish.
TEST(ExactSolver, SolveManyProgressReachesIntoTheSolves) {
  const Mesh mesh = procedural::icosphere(1.0, 5);
  const ExactSolver solver(mesh);
  const std::vector<Source> sources = {Source::vertex(0), Source::vertex(5000)};
  std::mutex mutex;
  std::vector<double> fractions;
  const Clock::time_point start = Clock::now();
  const std::vector<DistanceField> many =
      solver.solve_many(sources, {.threads = 2, .progress = [&](double f) {
                                    const std::lock_guard lock(mutex);
                                    fractions.push_back(f);
                                    return true;
                                  }});
  const double full = seconds_since(start);
  for (std::size_t i = 0; i < sources.size(); ++i)
    EXPECT_EQ(many[i].values, solver.solve(sources[i]).values) << i;
  ASSERT_FALSE(fractions.empty());
  EXPECT_EQ(fractions.back(), 1.0);
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]);
  EXPECT_GT(fractions.size(), sources.size() + 1) << "calls from inside the solves";

  CancelAfter cancel{.at = full / 8};
  EXPECT_THROW(solver.solve_many(sources, {.threads = 2, .progress = cancel.progress()}),
               Cancelled);
  EXPECT_LT(seconds_since(cancel.start), 0.75 * full) << "full run " << full << " s";
}

}  // namespace
}  // namespace gics
