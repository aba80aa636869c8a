// SPDX-License-Identifier: MIT
// Geodesic paths: exact paths against closed forms (plane, unrolled cylinder, around a reflex
// boundary corner, near great circles), against their own field and CGAL on a real mesh, through
// saddle vertices; every point on the surface; descent paths as approximations.
#include "gics/core/geodesic/geodesic_path.h"

#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include "cgal_geodesic.h"
#include "surface_samples.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <vector>

namespace gics {
namespace {

/// The bound: a traced length equals the exact distance to 1e-12 relative.
constexpr double kRel = 1e-12;

using test::random_points;

/// Every point is a valid surface point, consecutive points share a face (validate() of the
/// path as a polyline source checks both), the last is the target, and the length is the sum
/// of the segments in space.
void expect_well_formed(const Mesh& mesh, const GeodesicPath& path, const SurfacePoint& target) {
  ASSERT_TRUE(path.reachable());
  if (path.points.size() >= 2) {
    EXPECT_NO_THROW(validate(Source::polyline({path.points}), mesh));
  }
  EXPECT_EQ(path.points.back().face, target.face);
  EXPECT_TRUE(path.points.back().bary.isApprox(target.bary, 1e-12));
  const Eigen::MatrixX3d x = path_positions(mesh, path);
  double sum = 0.0;
  for (Eigen::Index i = 1; i < x.rows(); ++i) sum += (x.row(i) - x.row(i - 1)).norm();
  EXPECT_NEAR(sum, path.length, 1e-12 * (1.0 + path.length));
}

TEST(ExactPath, PlaneIsAStraightSegment) {
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, 0.3);
  const ExactSolver solver(mesh);
  const int source = 6 * 25 + 5;
  const ExactField field = solver.solve_field(Source::vertex(source));
  const Eigen::Vector3d s = mesh.V().row(source).transpose();
  for (const SurfacePoint& t : random_points(mesh, 40, 3)) {
    const GeodesicPath path = exact_path(field, t);
    expect_well_formed(mesh, path, t);
    EXPECT_TRUE(path.exact);
    const Eigen::Vector3d x = position(mesh, t);
    EXPECT_NEAR(path.length, (x - s).norm(), kRel * (x - s).norm());
    // Every point on the segment from the source to the target.
    const Eigen::MatrixX3d p = path_positions(mesh, path);
    EXPECT_LT((p.row(0).transpose() - s).norm(), 1e-12);
    const Eigen::Vector3d u = (x - s).normalized();
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      const Eigen::Vector3d r = p.row(i).transpose() - s;
      EXPECT_LT((r - r.dot(u) * u).norm(), 1e-12);
    }
  }
}

TEST(ExactPath, CylinderUnrolls) {
  // The prism's side faces unroll isometrically onto a strip of width n·chord.
  const int n = 24;
  const double radius = 1.0, chord = 2.0 * radius * std::sin(std::numbers::pi / n);
  const Mesh mesh = procedural::cylinder(radius, 3.0, n, 12);
  const ExactSolver solver(mesh);
  const int ring = n;  // vertex (ring j, column i) is j·n + i
  const ExactField field = solver.solve_field(Source::vertex(2 * ring + 0));
  for (const auto& [j, i] : std::vector<std::pair<int, int>>{{10, 7}, {2, 12}, {11, 3}, {5, 20}}) {
    const int v = j * ring + i;
    const GeodesicPath path = exact_path(field, vertex_point(mesh, v));
    expect_well_formed(mesh, path, vertex_point(mesh, v));
    const double dz = mesh.V()(v, 2) - mesh.V()(2 * ring, 2);
    const double around = std::min(i, n - i) * chord;
    EXPECT_NEAR(path.length, std::hypot(around, dz), kRel * std::hypot(around, dz))
        << j << "," << i;
  }
}

/// An L-shaped plane: [0, 2]² without (1, 2]², a grid of h = 1/8.
Mesh l_shape() {
  const Mesh square = procedural::plane_patch(2.0, 2.0, 16, 16);
  std::vector<Eigen::Vector3i> faces;
  for (int f = 0; f < square.n_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += square.V().row(square.F()(f, k)).transpose() / 3.0;
    if (!(c.x() > 1.0 && c.y() > 1.0)) faces.push_back(square.F().row(f).transpose());
  }
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = faces[i];
  return make_mesh(square.V(), F);
}

int vertex_at(const Mesh& mesh, double x, double y) {
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (std::abs(mesh.V()(v, 0) - x) < 1e-12 && std::abs(mesh.V()(v, 1) - y) < 1e-12) return v;
  ADD_FAILURE() << "no vertex at " << x << ", " << y;
  return 0;
}

TEST(ExactPath, BendsAroundAReflexBoundaryCorner) {
  const Mesh mesh = l_shape();
  const ExactSolver solver(mesh);
  const int a = vertex_at(mesh, 1.75, 0.5), b = vertex_at(mesh, 0.25, 1.875);
  const int corner = vertex_at(mesh, 1.0, 1.0);
  const ExactField field = solver.solve_field(Source::vertex(a));
  const GeodesicPath path = exact_path(field, vertex_point(mesh, b));
  expect_well_formed(mesh, path, vertex_point(mesh, b));
  const Eigen::Vector3d pa = mesh.V().row(a), pb = mesh.V().row(b), pc = mesh.V().row(corner);
  const double expected = (pa - pc).norm() + (pc - pb).norm();
  EXPECT_NEAR(path.length, expected, kRel * expected);
  // The path goes through the corner, where it bends.
  const Eigen::MatrixX3d p = path_positions(mesh, path);
  double nearest = 1.0;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    nearest = std::min(nearest, (p.row(i).transpose() - pc).norm());
  EXPECT_LT(nearest, 1e-12);
}

TEST(ExactPath, EqualsItsFieldAndPassesSaddles) {
  // The torus's inner half has saddle vertices (angle > 2π): some shortest paths bend there.
  const Mesh mesh = procedural::torus(1.0, 0.45, 40, 16);
  const ExactSolver solver(mesh);
  const ExactField field = solver.solve_field(Source::vertex(0));
  int through_a_vertex = 0;
  for (const SurfacePoint& t : random_points(mesh, 60, 11)) {
    const GeodesicPath path = exact_path(field, t);
    expect_well_formed(mesh, path, t);
    const double d = field.distance_at(t);
    EXPECT_NEAR(path.length, d, kRel * d);
    for (std::size_t i = 1; i + 1 < path.points.size(); ++i)
      if (path.points[i].bary.maxCoeff() == 1.0) ++through_a_vertex;
  }
  EXPECT_GT(through_a_vertex, 0);
}

TEST(ExactPath, EverySourceKind) {
  const Mesh mesh = procedural::icosphere(1.0, 3);
  const ExactSolver solver(mesh);
  const SurfacePoint p{17, Eigen::Vector3d(0.2, 0.5, 0.3)};
  const SurfacePolyline line{
      {{40, Eigen::Vector3d(0.6, 0.2, 0.2)}, {40, Eigen::Vector3d(0.2, 0.2, 0.6)}}};
  const std::vector<Source> sources{Source::vertex(5), Source::point(p), Source::polyline(line),
                                    Source{{SourceElement(100), SourceElement(p)}}};
  for (const Source& source : sources) {
    const ExactField field = solver.solve_field(source);
    for (const SurfacePoint& t : random_points(mesh, 25, 5)) {
      const GeodesicPath path = exact_path(field, t);
      expect_well_formed(mesh, path, t);
      const double d = field.distance_at(t);
      EXPECT_NEAR(path.length, d, kRel * d);
      // The path starts on the source: the field is 0 there.
      EXPECT_LT(field.distance_at(path.points.front()), 1e-12);
    }
  }
}

TEST(ExactPath, NearGreatCirclesOnAFineSphere) {
  const Mesh mesh = procedural::icosphere(1.0, 4);
  const ExactSolver solver(mesh);
  const ExactField field = solver.solve_field(Source::vertex(0));
  const Eigen::Vector3d s = mesh.V().row(0).transpose();
  for (const SurfacePoint& t : random_points(mesh, 10, 2)) {
    const GeodesicPath path = exact_path(field, t);
    const Eigen::Vector3d x = position(mesh, t);
    const double arc = std::acos(std::clamp(s.dot(x.normalized()), -1.0, 1.0));
    if (arc > 2.8) continue;  // near the antipode the great circle is not unique
    // The polyhedral sphere is within its h²-sized sagitta of the round one (h ≈ 0.08).
    EXPECT_NEAR(path.length, arc, 0.01 * arc + 1e-3);
    const Eigen::Vector3d normal = s.cross(x).normalized();
    const Eigen::MatrixX3d q = path_positions(mesh, path);
    for (Eigen::Index i = 0; i < q.rows(); ++i) EXPECT_LT(std::abs(q.row(i).dot(normal)), 0.02);
  }
}

TEST(ExactPath, AgreesWithCgalOnARealMesh) {
  const Mesh mesh = load_mesh(test::resources_dir() / "meshes" / "spot.obj").mesh;
  const ExactSolver solver(mesh);
  const test::CgalGeodesic cgal(mesh);
  const std::vector<SurfacePoint> targets = random_points(mesh, 30, 9);
  const std::vector<double> reference = cgal.from_vertex_at(123, targets);
  const ExactField field = solver.solve_field(Source::vertex(123));
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const GeodesicPath path = exact_path(field, targets[i]);
    expect_well_formed(mesh, path, targets[i]);
    EXPECT_NEAR(path.length, reference[i], 1e-9 * reference[i]);
  }
}

TEST(ExactPath, EqualsItsFieldOnEveryBundledMesh) {
  for (const char* name : {"spot.obj", "bob.obj", "elephant.off", "knot1.off"}) {
    const Mesh mesh = load_mesh(test::resources_dir() / "meshes" / name).mesh;
    const ExactSolver solver(mesh);
    const SurfacePoint p{mesh.n_faces() / 3, Eigen::Vector3d(0.25, 0.25, 0.5)};
    const SurfacePolyline line{{{mesh.n_faces() / 2, Eigen::Vector3d(0.8, 0.1, 0.1)},
                                {mesh.n_faces() / 2, Eigen::Vector3d(0.1, 0.1, 0.8)}}};
    for (const Source& source :
         {Source::vertex(mesh.n_vertices() / 5), Source::point(p), Source::polyline(line)}) {
      const ExactField field = solver.solve_field(source);
      for (const SurfacePoint& t : random_points(mesh, 100, 21)) {
        const GeodesicPath path = exact_path(field, t);
        expect_well_formed(mesh, path, t);
        const double d = field.distance_at(t);
        EXPECT_NEAR(path.length, d, kRel * d) << name;
      }
      for (int v = 0; v < mesh.n_vertices(); v += 97) {
        const GeodesicPath path = exact_path(field, vertex_point(mesh, v));
        EXPECT_NEAR(path.length, field.vertices().values[v], kRel * field.vertices().values[v])
            << name << " v:" << v;
      }
    }
  }
}

TEST(ExactPath, UnreachableIsEmpty) {
  const Mesh mesh = procedural::plane_patch(4.0, 1.0, 32, 8);
  const ExactSolver limited(mesh, ExactOptions{.max_radius = 1.0});
  const ExactField field = limited.solve_field(Source::vertex(0));
  const GeodesicPath far = exact_path(field, vertex_point(mesh, 32));  // at x = 4
  EXPECT_FALSE(far.reachable());
  EXPECT_TRUE(std::isinf(far.length));
  const GeodesicPath near = exact_path(field, vertex_point(mesh, 4));  // at x = 0.5
  EXPECT_NEAR(near.length, 0.5, kRel);
}

TEST(ExactPath, TargetOnTheSourceIsOnePoint) {
  const Mesh mesh = procedural::icosphere(1.0, 2);
  const ExactField field = ExactSolver(mesh).solve_field(Source::vertex(3));
  const GeodesicPath path = exact_path(field, vertex_point(mesh, 3));
  EXPECT_EQ(path.points.size(), 1u);
  EXPECT_EQ(path.length, 0.0);
}

TEST(ExactPath, BadTargetsAreRefused) {
  const Mesh mesh = procedural::icosphere(1.0, 1);
  const ExactField field = ExactSolver(mesh).solve_field(Source::vertex(0));
  EXPECT_THROW(exact_path(field, {-1, Eigen::Vector3d(1, 0, 0)}), InvalidArgument);
  EXPECT_THROW(exact_path(field, {mesh.n_faces(), Eigen::Vector3d(1, 0, 0)}), InvalidArgument);
  EXPECT_THROW(exact_path(field, {0, Eigen::Vector3d(0.5, 0.6, 0.0)}), InvalidArgument);
  EXPECT_THROW(exact_path(field, {0, Eigen::Vector3d(NAN, 0.5, 0.5)}), InvalidArgument);
}

TEST(ExactPath, IsAPolylineSourceOnWhichTheDistanceVanishes) {
  const Mesh mesh = procedural::torus(1.0, 0.4, 30, 12);
  const ExactSolver solver(mesh);
  const SurfacePoint target{200, Eigen::Vector3d(0.3, 0.3, 0.4)};
  const GeodesicPath path = exact_path(solver.solve_field(Source::vertex(7)), target);
  ASSERT_GE(path.points.size(), 2u);
  const ExactField along = solver.solve_field(Source::polyline({path.points}));
  for (const SurfacePoint& p : path.points) EXPECT_LT(along.distance_at(p), 1e-12);
}

TEST(DescentPath, ApproximatesTheStraightSegmentOnAPlane) {
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 60, 30, 0.2);
  const int source = 15 * 61 + 10;
  const Eigen::Vector3d s = mesh.V().row(source).transpose();
  for (const Method method : {Method::heat, Method::fmm, Method::exact}) {
    const std::unique_ptr<GeodesicSolver> solver = make_solver(mesh, method);
    const std::vector<SurfacePoint> targets = random_points(mesh, 10, 4);
    const std::vector<GeodesicPath> paths =
        geodesic_paths(*solver, Source::vertex(source), targets);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      expect_well_formed(mesh, paths[i], targets[i]);
      EXPECT_EQ(paths[i].exact, method == Method::exact);
      const double straight = (position(mesh, targets[i]) - s).norm();
      EXPECT_GE(paths[i].length, straight * (1.0 - 1e-12));
      // A descent of a field accurate to a few percent on this grid zigzags a little.
      EXPECT_LT(paths[i].length, straight * 1.05 + 2.0 * mesh.mean_edge_length())
          << to_string(method);
      EXPECT_LT((path_positions(mesh, paths[i]).row(0).transpose() - s).norm(), 1e-12);
    }
  }
}

TEST(DescentPath, EndsOnAPointSourceAndRefusesBadFields) {
  const Mesh mesh = procedural::icosphere(1.0, 3);
  const SurfacePoint p{50, Eigen::Vector3d(0.3, 0.3, 0.4)};
  const std::unique_ptr<GeodesicSolver> heat = make_solver(mesh, Method::heat);
  const DistanceField field = heat->solve(Source::point(p));
  const SurfacePoint t{400, Eigen::Vector3d(0.2, 0.3, 0.5)};
  const GeodesicPath path = descent_path(mesh, Source::point(p), field, t);
  expect_well_formed(mesh, path, t);
  EXPECT_FALSE(path.exact);
  EXPECT_LT((position(mesh, path.points.front()) - position(mesh, p)).norm(), 1e-12);
  DistanceField bad = field;
  bad.values[3] = NAN;
  EXPECT_THROW(descent_path(mesh, Source::point(p), bad, t), InvalidArgument);
  bad.values.resize(4);
  EXPECT_THROW(descent_path(mesh, Source::point(p), bad, t), InvalidArgument);
  DistanceField unreached = field;
  unreached.values.setConstant(std::numeric_limits<double>::infinity());
  EXPECT_FALSE(descent_path(mesh, Source::point(p), unreached, t).reachable());
}

TEST(DescentPath, GoesOnFromALocalMinimumOffTheSource) {
  // A dip in the field at a vertex away from the source, as the heat method leaves beside
  // its sources: the descent falls into it and must still end on the source.
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 20, 10);
  const int source = 5 * 21 + 2, dip = 5 * 21 + 15;
  const std::unique_ptr<GeodesicSolver> fmm = make_solver(mesh, Method::fmm);
  DistanceField field = fmm->solve(Source::vertex(source));
  field.values[dip] = 0.1;
  const SurfacePoint target{vertex_point(mesh, dip).face, Eigen::Vector3d(0.3, 0.3, 0.4)};
  const GeodesicPath path = descent_path(mesh, Source::vertex(source), field, target);
  expect_well_formed(mesh, path, target);
  const Eigen::MatrixX3d x = path_positions(mesh, path);
  bool through_dip = false;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    through_dip |= (x.row(i) - mesh.V().row(dip)).norm() < 1e-12;
  EXPECT_TRUE(through_dip);
  EXPECT_LT((x.row(0) - mesh.V().row(source)).norm(), 1e-12);
  EXPECT_GE(path.length, (position(mesh, target) - mesh.V().row(source).transpose()).norm());
}

}  // namespace
}  // namespace gics
