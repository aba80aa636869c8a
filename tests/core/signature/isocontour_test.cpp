// SPDX-License-Identifier: MIT
// Level sets of analytic fields: circles on a plane, latitude circles on a sphere, ties.
#include "gics/core/signature/isocontour.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace gics {
namespace {

constexpr double pi = std::numbers::pi;

/// Plane patch [-1, 1]^2 with n cells a side; the centre is a vertex when n is even.
Mesh centred_patch(int n, double jitter = 0.0) {
  const Mesh m = procedural::plane_patch(2.0, 2.0, n, n, jitter, 5);
  Eigen::MatrixX3d V = m.V();
  V.col(0).array() -= 1.0;
  V.col(1).array() -= 1.0;
  return make_mesh(V, m.F());
}

Eigen::VectorXd distance_to(const Mesh& m, const Eigen::Vector3d& c) {
  return (m.V().rowwise() - c.transpose()).rowwise().norm();
}

/// Great-circle distance on a sphere of radius R centred at the origin.
Eigen::VectorXd great_circle(const Mesh& m, const Eigen::Vector3d& p, double R) {
  Eigen::VectorXd d(m.n_vertices());
  for (int i = 0; i < m.n_vertices(); ++i)
    d[i] = R * std::acos(std::clamp(m.V().row(i).dot(p) / (R * R), -1.0, 1.0));
  return d;
}

TEST(Isocontours, CircleOnAPlaneIsOneClosedLoopOfLength2PiR) {
  const Mesh m = centred_patch(80);
  const Eigen::VectorXd d = distance_to(m, Eigen::Vector3d::Zero());
  for (const double r : {0.2, 0.5, 0.9}) {
    const Isocontours c = isocontours(m, d, r);
    ASSERT_EQ(c.components(), 1) << r;
    EXPECT_TRUE(c.curves[0].closed);
    EXPECT_NEAR(c.length, 2 * pi * r, 0.01 * 2 * pi * r) << r;  // h = 0.025: chords + interpolation
    EXPECT_NEAR(c.curves[0].length(), c.length, 1e-12);
    for (const auto& p : c.curves[0].points) EXPECT_NEAR(p.norm(), r, 0.02 * r);
  }
}

TEST(Isocontours, ANonFiniteRadiusIsRefused) {
  // `gics isocontours -r nan` wrote an empty file and exited 0.
  const Mesh plane = procedural::plane_patch(1.0, 1.0, 4, 4);
  const Eigen::VectorXd field = plane.V().col(0);
  for (const double r : {std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(isocontours(plane, field, r), InvalidArgument) << r;
}

TEST(Isocontours, LengthErrorFallsUnderRefinement) {
  const double r = 0.6;
  double previous = 1.0;
  for (const int n : {10, 20, 40, 80}) {
    const Mesh m = centred_patch(n);
    const double error =
        std::abs(isocontours(m, distance_to(m, Eigen::Vector3d::Zero()), r).length - 2 * pi * r);
    EXPECT_LT(error, previous) << n;
    previous = error;
  }
  EXPECT_LT(previous, 2e-3);
}

TEST(Isocontours, CircleCutByTheBoundaryGivesFourOpenArcs) {
  const Mesh m = centred_patch(100);
  const double r = 1.2;
  const Isocontours c = isocontours(m, distance_to(m, Eigen::Vector3d::Zero()), r);
  ASSERT_EQ(c.components(), 4);
  for (const auto& curve : c.curves) EXPECT_FALSE(curve.closed);
  const double inside = r * (2 * pi - 8 * std::acos(1.0 / r));  // four arcs leave the square
  EXPECT_NEAR(c.length, inside, 0.01 * inside);
}

TEST(Isocontours, LatitudeCirclesOnASphere) {
  const double R = 2.0;
  const Mesh m = procedural::icosphere(R, 5);
  const Eigen::Vector3d pole = m.V().row(0).transpose();
  const Eigen::VectorXd d = great_circle(m, pole, R);
  EXPECT_NEAR(d.maxCoeff(), pi * R, 1e-9);  // the icosphere has the antipode as a vertex
  for (const double r : {0.3, 1.5, 3.0, 5.5}) {
    const Isocontours c = isocontours(m, d, r);
    EXPECT_EQ(c.components(), 1) << r;
    EXPECT_NEAR(c.length, 2 * pi * R * std::sin(r / R), 0.01 * 2 * pi * R * std::sin(r / R)) << r;
  }
}

TEST(Isocontours, VertexOnTheLevelGivesNeitherDoubleNorEmptySegments) {
  // field = x on a grid whose columns sit at x = i/8: the level x = 0.5 runs along mesh edges.
  const Mesh m = procedural::plane_patch(1.0, 0.75, 8, 6);
  const Eigen::VectorXd x = m.V().col(0);
  const Isocontours c = isocontours(m, x, 0.5);
  EXPECT_NEAR(c.length, 0.75, 1e-12);
  ASSERT_EQ(c.components(), 1);
  EXPECT_EQ(c.curves[0].points.size(), 7u);  // the 7 grid vertices on the line, once each
  EXPECT_NEAR(c.curves[0].length(), 0.75, 1e-12);
  // A level through a single vertex at a local maximum contributes nothing.
  const Eigen::VectorXd cone = -distance_to(m, Eigen::Vector3d(0.5, 0.375, 0));
  EXPECT_EQ(isocontours(m, cone, 0.0).components(), 0);
  EXPECT_EQ(isocontours(m, cone, 0.0).length, 0.0);
}

TEST(Isocontours, UnreachedVerticesContributeNothing) {
  const Mesh m = centred_patch(40);
  Eigen::VectorXd d = distance_to(m, Eigen::Vector3d::Zero());
  for (int i = 0; i < m.n_vertices(); ++i)
    if (m.V()(i, 0) > 0.0) d[i] = std::numeric_limits<double>::infinity();
  const Isocontours c = isocontours(m, d, 0.5);
  EXPECT_EQ(c.components(), 1);
  EXPECT_FALSE(c.curves[0].closed);
  EXPECT_NEAR(c.length, pi * 0.5, 0.03 * pi * 0.5);  // about half the circle survives
}

TEST(Isocontours, NanValuesAreTreatedLikeUnreachedOnes) {
  // A NaN once reached the float-to-index cast of the radius lookup (undefined behaviour).
  const Mesh m = centred_patch(20);
  Eigen::VectorXd inf_field = distance_to(m, Eigen::Vector3d::Zero());
  Eigen::VectorXd nan_field = inf_field;
  for (int i = 0; i < m.n_vertices(); i += 7) {
    inf_field[i] = std::numeric_limits<double>::infinity();
    nan_field[i] = std::numeric_limits<double>::quiet_NaN();
  }
  const std::vector<double> radii = {0.1, 0.4, 0.8};
  const LevelSetMeasures a = level_set_measures(m, inf_field, radii, true);
  const LevelSetMeasures b = level_set_measures(m, nan_field, radii, true);
  EXPECT_EQ(a.lengths, b.lengths);
  EXPECT_EQ(a.components, b.components);
  EXPECT_TRUE(b.lengths.allFinite());
}

TEST(Isocontours, ManyRadiiInOnePassAgreeWithSingleLevels) {
  const Mesh m = procedural::torus(2.0, 0.7, 60, 30);
  const Eigen::VectorXd d = distance_to(m, m.V().row(0).transpose());
  std::vector<double> radii;
  for (int i = 1; i <= 40; ++i) radii.push_back(d.maxCoeff() * i / 40.0);
  const LevelSetMeasures all = level_set_measures(m, d, radii, true);
  for (size_t i = 0; i < radii.size(); ++i) {
    const Isocontours one = isocontours(m, d, radii[i]);
    EXPECT_NEAR(all.lengths[i], one.length, 1e-9 * (1 + one.length)) << radii[i];
    EXPECT_EQ(all.components[i], one.components()) << radii[i];
  }
  // The Euclidean ball around a point of the outer equator cuts the torus in one loop first,
  // then in two (inner rim reached), then in one again on the far side.
  EXPECT_EQ(all.components[2], 1);
  EXPECT_GT(all.components.maxCoeff(), 1);
  EXPECT_EQ(all.components[38], 1);
}

TEST(Isocontours, ManyRadiiAgreeWithSingleLevelsWhereValuesTie) {
  // Distances rounded to multiples of 1/8: many faces have two equal corners, and radii at
  // those multiples put corners on the level; radii outside the field's range cross nothing.
  const Mesh m = centred_patch(24, 0.2);
  const Eigen::VectorXd d = (distance_to(m, Eigen::Vector3d(0.1, -0.2, 0)) * 8).array().round() / 8;
  std::vector<double> radii = {-1.0, 0.0};
  for (int i = 1; i <= 24; ++i) radii.push_back(i / 16.0);
  radii.push_back(d.maxCoeff() + 1.0);
  const LevelSetMeasures all = level_set_measures(m, d, radii, true);
  for (size_t i = 0; i < radii.size(); ++i) {
    const Isocontours one = isocontours(m, d, radii[i]);
    EXPECT_NEAR(all.lengths[i], one.length, 1e-12 * (1 + one.length)) << radii[i];
    EXPECT_EQ(all.components[i], one.components()) << radii[i];
  }
  EXPECT_EQ(all.lengths[0], 0.0);
  EXPECT_EQ(all.lengths[static_cast<Eigen::Index>(radii.size()) - 1], 0.0);
  EXPECT_GT(all.lengths.maxCoeff(), 1.0);
}

TEST(Isocontours, LengthsDoNotDependOnTheScaleOfTheField) {
  // Scaling field and radii alike moves no level set, even by factors whose squares under- or
  // overflow a double.
  const Mesh m = centred_patch(20, 0.2);
  const Eigen::VectorXd d = distance_to(m, Eigen::Vector3d(0.1, -0.2, 0));
  std::vector<double> radii;
  for (int i = 1; i <= 10; ++i) radii.push_back(i / 8.0);
  const LevelSetMeasures plain = level_set_measures(m, d, radii, false);
  ASSERT_GT(plain.lengths.minCoeff(), 0.0);
  for (const double scale : {1e-200, 1e200}) {
    std::vector<double> scaled_radii;
    for (const double r : radii) scaled_radii.push_back(r * scale);
    const LevelSetMeasures scaled = level_set_measures(m, d * scale, scaled_radii, false);
    for (size_t i = 0; i < radii.size(); ++i)
      EXPECT_NEAR(scaled.lengths[i], plain.lengths[i], 1e-12 * plain.lengths[i]) << scale;
  }
}

TEST(Isocontours, AValueOneUlpBelowARadiusIsBelowIt) {
  // A local minimum one ulp below the first radius r: the level r is a tiny loop around it.
  // For these pairs (r, d_max) r is, to the last bit, where a bucket of the radius lookup's
  // table began, and x·scale rounded up into that bucket, so the lookup took r to be <= x.
  const std::vector<std::pair<double, double>> cases = {
      {0x1.a835ee0a5d5aep-1, 0x1.4f2dc5901731bp+1},
      {0x1.75394542f7ab7p-1, 0x1.26e48f3812b3bp+1},
      {0x1.be13ffb1b1e36p-1, 0x1.6074eff4b27acp+1}};
  const Mesh m = centred_patch(4);
  const int centre = 12;
  ASSERT_EQ(m.V().row(centre).norm(), 0.0);
  for (const auto& [r, top] : cases) {
    Eigen::VectorXd d = Eigen::VectorXd::Constant(m.n_vertices(), top);
    d[centre] = std::nextafter(r, 0.0);
    const std::vector<double> radii = {r, top};
    const LevelSetMeasures all = level_set_measures(m, d, radii, true);
    EXPECT_EQ(isocontours(m, d, r).components(), 1);
    EXPECT_EQ(all.components[0], 1) << r;
    EXPECT_GT(all.lengths[0], 0.0) << r;
  }
}

TEST(Isocontours, InvariantUnderRigidMotion) {
  const Mesh m = procedural::icosphere(1.0, 4);
  const Eigen::VectorXd d = great_circle(m, m.V().row(3).transpose(), 1.0);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::MatrixX3d V = (m.V() * rotation.transpose()).rowwise() + Eigen::RowVector3d(5, -2, 1);
  const Mesh moved = make_mesh(V, m.F());
  for (const double r : {0.4, 1.1, 2.5})
    EXPECT_NEAR(isocontours(moved, d, r).length, isocontours(m, d, r).length, 1e-12);
}

TEST(Isocontours, RefusesMismatchedFieldsAndUnsortedRadii) {
  const Mesh m = procedural::plane_patch(1, 1, 2, 2);
  EXPECT_THROW(isocontours(m, Eigen::VectorXd::Zero(3), 0.5), InvalidArgument);
  const std::vector<double> radii = {0.5, 0.2};
  EXPECT_THROW(level_set_measures(m, m.V().col(0), radii, false), InvalidArgument);
}

}  // namespace
}  // namespace gics
