// SPDX-License-Identifier: MIT
// exact_isocontours: curves on the exact level set. On a plane the exact distance from a point is
// Euclidean, so every point drawn must lie on the circle of the radius (and from a segment, on
// its stadium); the piecewise-linear level set the signature measures does not, which is what
// makes the check able to fail. On a curved surface the points must lie on the level set as
// distance_at (checked against CGAL in exact_field_test) evaluates it, and the topology must be
// the linear level set's.
#include "gics/core/signature/exact_isocontours.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gics {
namespace {

double point_segment(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d t = b - a;
  const double s =
      t.squaredNorm() > 0.0 ? std::clamp((x - a).dot(t) / t.squaredNorm(), 0.0, 1.0) : 0.0;
  return (x - (a + s * t)).norm();
}

/// The largest |distance(point) − radius| over the curves' points.
template <class Distance>
double worst_offset(const Isocontours& c, const Distance& distance) {
  double worst = 0.0;
  for (const IsoCurve& curve : c.curves)
    for (const Eigen::Vector3d& x : curve.points)
      worst = std::max(worst, std::abs(distance(x) - c.radius));
  return worst;
}

TEST(ExactIsocontours, PlaneCirclesFromAPointAndStadiumsFromASegment) {
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, 0.3);
  const ExactSolver solver(mesh);
  const SurfacePoint p{301, Eigen::Vector3d(0.2, 0.3, 0.5)}, q{301, Eigen::Vector3d(0.6, 0.2, 0.2)};
  const Eigen::Vector3d a = position(mesh, p), b = position(mesh, q);
  const auto from_point = [&](const Eigen::Vector3d& x) { return (x - a).norm(); };
  const auto from_segment = [&](const Eigen::Vector3d& x) { return point_segment(x, a, b); };
  const double r = 0.3;  // the circle stays inside the 2 × 1 patch
  for (int sub : {1, 4}) {
    const ExactIsocontours point =
        exact_isocontours(mesh, solver.solve_field(Source::point(p)), r, sub);
    ASSERT_EQ(point.contours.components(), 1);
    EXPECT_TRUE(point.contours.curves[0].closed);
    EXPECT_EQ(point.unplaced, 0);
    EXPECT_LT(worst_offset(point.contours, from_point), 1e-9 * r) << sub;
    const ExactIsocontours segment =
        exact_isocontours(mesh, solver.solve_field(Source::polyline({{p, q}})), r, sub);
    ASSERT_EQ(segment.contours.components(), 1);
    EXPECT_EQ(segment.unplaced, 0);
    EXPECT_LT(worst_offset(segment.contours, from_segment), 1e-9 * r) << sub;
  }
  // The linear level set of the same field is off the circle by far more.
  const Isocontours linear = isocontours(mesh, solver.solve(Source::point(p)).values, r);
  EXPECT_GT(worst_offset(linear, from_point), 1e-4 * r);
  // Subdividing makes the length converge to the circle's from below: a chord of an arc of
  // angle θ falls short by O(θ³), so 16 pieces per face cut the deficit ~256-fold.
  const ExactField field = solver.solve_field(Source::point(p));
  const double coarse = exact_isocontours(mesh, field, r, 1).contours.length,
               fine = exact_isocontours(mesh, field, r, 16).contours.length;
  const double circle = 2.0 * std::numbers::pi * r;
  EXPECT_LT(coarse, fine);
  EXPECT_LT(fine, circle);
  EXPECT_LT(circle - fine, (circle - coarse) / 100.0);
}

TEST(ExactIsocontours, CurvedSurfaceKeepsTheLinearTopologyOnTheExactSet) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 40, 16);  // saddles on the inner side
  const ExactSolver solver(mesh);
  const ExactField field = solver.solve_field(Source::vertex(5));
  for (const double r : {0.8, 2.5, 4.0}) {  // one loop; two after the split; around the far side
    const ExactIsocontours exact = exact_isocontours(mesh, field, r, 4);
    const Isocontours linear = isocontours(mesh, field.vertices().values, r);
    ASSERT_EQ(exact.contours.components(), linear.components()) << r;
    for (int c = 0; c < linear.components(); ++c) {
      EXPECT_EQ(exact.contours.curves[c].closed, linear.curves[c].closed);
      EXPECT_EQ(exact.contours.curves[c].points.size(), 4 * linear.curves[c].points.size());
    }
    // Every point placed lies on the level set of distance_at, within the root's tolerance; a
    // chord point kept where none was found is counted.
    int off = 0;
    for (const IsoCurve& curve : exact.contours.curves)
      for (const Eigen::Vector3d& x : curve.points) {
        // The nearest face holding x: the one whose barycentric decomposition is valid.
        double best = std::numeric_limits<double>::infinity();
        for (int f = 0; f < mesh.n_faces(); ++f) {
          const Eigen::Vector3d A = mesh.V().row(mesh.F()(f, 0)).transpose(),
                                B = mesh.V().row(mesh.F()(f, 1)).transpose(),
                                C = mesh.V().row(mesh.F()(f, 2)).transpose();
          const Eigen::Vector3d n = (B - A).cross(C - A);
          if (std::abs((x - A).dot(n.normalized())) > 1e-9) continue;
          const double area = n.norm();
          const Eigen::Vector3d bary((B - x).cross(C - x).dot(n) / (area * area),
                                     (C - x).cross(A - x).dot(n) / (area * area),
                                     (A - x).cross(B - x).dot(n) / (area * area));
          if (bary.minCoeff() < -1e-9) continue;
          best = std::min(
              best,
              std::abs(field.distance_at({f, bary.cwiseMax(0.0) / bary.cwiseMax(0.0).sum()}) - r));
        }
        off += !(best < 1e-8 * r);
      }
    EXPECT_LE(off, exact.unplaced) << r;
    EXPECT_LT(exact.unplaced, 3 * static_cast<int>(exact.contours.curves[0].points.size()) / 100);
  }
  EXPECT_THROW(exact_isocontours(mesh, field, 1.0, 0), InvalidArgument);
}

}  // namespace
}  // namespace gics
