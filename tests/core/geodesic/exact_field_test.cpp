// SPDX-License-Identifier: MIT
// ExactField::distance_at: the exact distance inside faces, against closed forms on a plane and
// a cube, against the vertex values at the corners, and its Lipschitz bound on a curved surface.
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include "cgal_geodesic.h"
#include "surface_samples.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gics {
namespace {

constexpr double kRel = 1e-9;

using test::random_points;

double point_segment(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d t = b - a;
  const double s =
      t.squaredNorm() > 0.0 ? std::clamp((x - a).dot(t) / t.squaredNorm(), 0.0, 1.0) : 0.0;
  return (x - (a + s * t)).norm();
}

TEST(ExactField, PlaneIsEuclideanInsideFaces) {
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, 0.3);
  const ExactSolver solver(mesh);
  const SurfacePoint p{101, Eigen::Vector3d(0.2, 0.3, 0.5)}, q{300, Eigen::Vector3d(0.6, 0.3, 0.1)};
  const Eigen::Vector3d x0 = mesh.V().row(7 * 25 + 11).transpose();
  // A vertex, a point, and a segment (from p to a corner of its face).
  const SurfacePoint corner{101, Eigen::Vector3d(0.0, 1.0, 0.0)};
  struct Case {
    Source source;
    Eigen::Vector3d a, b;
  };
  const std::vector<Case> cases{
      {Source::vertex(7 * 25 + 11), x0, x0},
      {Source::point(q), position(mesh, q), position(mesh, q)},
      {Source::polyline({{p, corner}}), position(mesh, p), position(mesh, corner)}};
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const ExactField field = solver.solve_field(cases[c].source);
    EXPECT_GT(field.window_count(), 0u);
    int bad = 0;
    for (const SurfacePoint& x : random_points(mesh, 2000, 3 + static_cast<unsigned>(c))) {
      const double expected = point_segment(position(mesh, x), cases[c].a, cases[c].b);
      const double d = field.distance_at(x);
      if (!(std::abs(d - expected) <= kRel * std::max(expected, 1.0)) && ++bad <= 5)
        ADD_FAILURE() << "case " << c << " face " << x.face << ": " << d << " vs " << expected;
    }
    EXPECT_EQ(bad, 0) << c;
    // On the source's own face too.
    EXPECT_NEAR(field.distance_at({101, Eigen::Vector3d(0.4, 0.3, 0.3)}),
                point_segment(position(mesh, {101, Eigen::Vector3d(0.4, 0.3, 0.3)}), cases[c].a,
                              cases[c].b),
                1e-12);
  }
}

TEST(ExactField, MatchesVertexValuesAtCornersAndIsLipschitz) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 40, 16);  // saddles on the inner side
  const ExactSolver solver(mesh);
  SurfacePoint a{17, Eigen::Vector3d(0.2, 0.3, 0.5)}, b{17, Eigen::Vector3d(0.7, 0.1, 0.2)};
  for (const Source& source : {Source::vertex(5), Source::point(a), Source::polyline({{a, b}})}) {
    const ExactField field = solver.solve_field(source);
    const Eigen::VectorXd& d = field.vertices().values;
    EXPECT_EQ(d, solver.solve(source).values);
    for (int f = 0; f < mesh.n_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d unit = Eigen::Vector3d::Zero();
        unit[k] = 1.0;
        const int v = mesh.F()(f, k);
        ASSERT_NEAR(field.distance_at({f, unit}), d[v], 1e-12 * (1.0 + d[v])) << f << " " << k;
      }
    // Inside a face the distance is 1-Lipschitz, so within |x − v| of each corner's value.
    for (const SurfacePoint& x : random_points(mesh, 2000, 11)) {
      const double dx = field.distance_at(x);
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F()(x.face, k);
        const double gap = (position(mesh, x) - mesh.V().row(v).transpose()).norm();
        EXPECT_LE(std::abs(dx - d[v]), gap + 1e-12) << x.face;
      }
    }
  }
}

TEST(ExactField, AgreesWithCgalInsideFacesOnARealMesh) {
  GICS_REQUIRE_DATA();
  const Mesh mesh = load_mesh(test::data_dir() / "single/keenan_crane/spot_triangulated.obj").mesh;
  const ExactSolver solver(mesh);
  const test::CgalGeodesic cgal(mesh);
  const double scale = mesh.bounding_box().diagonal();
  const std::vector<SurfacePoint> points = random_points(mesh, 500, 5);
  for (const int v : {0, mesh.n_vertices() / 2}) {
    const ExactField field = solver.solve_field(Source::vertex(v));
    const std::vector<double> expected = cgal.from_vertex_at(v, points);
    int bad = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double d = field.distance_at(points[i]);
      if (!(std::abs(d - expected[i]) <= kRel * std::max(expected[i], scale)) && ++bad <= 5)
        ADD_FAILURE() << "vertex " << v << " face " << points[i].face << ": " << d << " vs "
                      << expected[i];
    }
    EXPECT_EQ(bad, 0) << v;
  }
}

TEST(ExactField, CubeAcrossFaces) {
  Eigen::MatrixX3d V(8, 3);
  for (int i = 0; i < 8; ++i) V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1,
      3, 7, 1, 7, 5;
  const Mesh mesh = make_mesh(V, F, "cube");
  const ExactField field = ExactSolver(mesh).solve_field(Source::point({0, {0.5, 0.0, 0.5}}));
  // From the bottom centre (0.5, 0.5, 0) to the top centre over a side: 0.5 + 1 + 0.5.
  const SurfacePoint top{2, Eigen::Vector3d(0.5, 0.0, 0.5)};  // face 4 5 7: midpoint of 4–7
  ASSERT_TRUE(position(mesh, top).isApprox(Eigen::Vector3d(0.5, 0.5, 1.0)));
  EXPECT_NEAR(field.distance_at(top), 2.0, 1e-12);
  // To (0.5, 0, 0.25) on the side y = 0: straight over the bottom's edge, 0.5 + 0.25.
  const SurfacePoint side{4, Eigen::Vector3d(0.5, 0.25, 0.25)};  // face 0 1 5
  ASSERT_TRUE(position(mesh, side).isApprox(Eigen::Vector3d(0.5, 0.0, 0.25)));
  EXPECT_NEAR(field.distance_at(side), 0.75, 1e-12);
}

TEST(ExactField, MaxRadiusAndBadPoints) {
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13);
  const ExactField field = ExactSolver(mesh, {.max_radius = 0.5}).solve_field(Source::vertex(0));
  EXPECT_NEAR(field.distance_at(vertex_point(mesh, 1)), 2.0 / 24, 1e-15);
  EXPECT_EQ(field.distance_at({mesh.n_faces() - 1, Eigen::Vector3d(0.3, 0.3, 0.4)}),
            std::numeric_limits<double>::infinity());
  EXPECT_THROW(field.distance_at({mesh.n_faces(), Eigen::Vector3d(1, 0, 0)}), InvalidArgument);
  EXPECT_THROW(field.distance_at({0, Eigen::Vector3d(0.5, 0.6, -0.1)}), InvalidArgument);
  EXPECT_THROW(field.distance_at({0, Eigen::Vector3d(0.5, 0.6, 0.1)}), InvalidArgument);
  EXPECT_THROW(ExactField().distance_at({0, Eigen::Vector3d(1, 0, 0)}), InternalError);
}

}  // namespace
}  // namespace gics
