// SPDX-License-Identifier: MIT
// ExactField::level_set_lengths: the exact length of {d = r}, against closed forms on a plane
// (circles, clipped circles, stadiums) and on a polyhedral cone (θ·r), against 2πR·sin(r/R) in
// the limit of finer spheres, against the limit of exact_isocontours' polylines on real and
// curved meshes, and for its input checks.
//
// On flat pieces the windows are unfolded exactly up to rounding (~1e-15 of the distances) and
// each arc's ends are closed-form intersections, so where a closed form exists the length must
// match it to far better than the 1e-9 relative asked here; 1e-9 still fails for any arc
// dropped, counted twice, or approximated by a chord (a chord of the smallest arcs here, a few
// degrees, is short by ~1e-4 of it).
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/exact_isocontours.h"
#include "gics/core/signature/isocontour.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace gics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRel = 1e-9;

/// The length of the circle of radius r about c inside the rectangle [0, w] × [0, h]: its arcs
/// between the crossings with the four sides whose midpoints lie inside.
double clipped_circle(const Eigen::Vector2d& c, double r, double w, double h) {
  std::vector<double> angles;
  const auto cross = [&](double offset, bool vertical) {  // the side x = offset or y = offset
    const double s = offset - (vertical ? c.x() : c.y());
    if (std::abs(s) >= r) return;
    const double a = std::acos(s / r);  // angle from the side's normal direction
    const double base = vertical ? 0.0 : 0.5 * kPi;
    angles.push_back(base + a);
    angles.push_back(base - a);
  };
  cross(0.0, true), cross(w, true), cross(0.0, false), cross(h, false);
  if (angles.empty()) return 2.0 * kPi * r;  // (callers only ask for circles that cross)
  for (double& a : angles) a = std::remainder(a, 2.0 * kPi);
  std::sort(angles.begin(), angles.end());
  double length = 0.0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double a = angles[i];
    const double b = i + 1 < angles.size() ? angles[i + 1] : angles[0] + 2.0 * kPi;
    const double m = 0.5 * (a + b);
    const Eigen::Vector2d x = c + r * Eigen::Vector2d(std::cos(m), std::sin(m));
    if (x.x() > 0.0 && x.x() < w && x.y() > 0.0 && x.y() < h) length += r * (b - a);
  }
  return length;
}

TEST(ExactLevelSets, PlaneCirclesAndClippedCircles) {
  const double w = 2.0, h = 1.0;
  const Mesh mesh = procedural::plane_patch(w, h, 24, 13, 0.3);  // irregular triangles
  ASSERT_EQ(mesh.n_vertices(), 25 * 14);
  const ExactSolver solver(mesh);
  const SurfacePoint inside{301, Eigen::Vector3d(0.2, 0.3, 0.5)};
  const int vertex = 7 * 25 + 11;
  for (const Source& source : {Source::vertex(vertex), Source::point(inside)}) {
    const Eigen::Vector3d at = std::holds_alternative<int>(source.elements[0])
                                   ? Eigen::Vector3d(mesh.V().row(vertex).transpose())
                                   : position(mesh, inside);
    const Eigen::Vector2d c = at.head<2>();
    const double wall = std::min({c.x(), w - c.x(), c.y(), h - c.y()});
    const double far = std::max(c.norm(), (c - Eigen::Vector2d(w, h)).norm());  // bounds radii
    ASSERT_GT(wall, 0.4);
    // Circles inside the patch, then circles cut by one, two and three of its sides.
    std::vector<double> radii;
    for (const double f : {0.02, 0.25, 0.5, 0.75, 0.99}) radii.push_back(f * wall);
    for (const double f : {1.1, 1.4, 1.8}) radii.push_back(f * wall);
    for (const double f : {0.55, 0.75, 0.95}) radii.push_back(f * far);
    std::sort(radii.begin(), radii.end());
    const ExactField field = solver.solve_field(source);
    const Eigen::VectorXd lengths = field.level_set_lengths(radii);
    ASSERT_EQ(lengths.size(), static_cast<Eigen::Index>(radii.size()));
    for (std::size_t i = 0; i < radii.size(); ++i) {
      const double r = radii[i];
      const double expected = r < wall ? 2.0 * kPi * r : clipped_circle(c, r, w, h);
      EXPECT_NEAR(lengths[static_cast<Eigen::Index>(i)], expected, kRel * 2.0 * kPi * r) << r;
    }
  }
}

/// A polyhedral cone: an apex above a regular m-gon of radius 1 at height `height`, each fan
/// triangle cut in its own plane into n² smaller ones (a barycentric grid whose inner points are
/// moved by up to 0.15 of a cell, seeded). The surface is the same for every n and seed.
Mesh cone(int m, double height, int n, unsigned seed) {
  std::vector<Eigen::Vector3d> points{Eigen::Vector3d(0.0, 0.0, height)};
  const auto base = [&](int k) {
    const double a = 2.0 * kPi * k / m;
    return Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  };
  // The points on spoke k (apex to base vertex k) at steps 1..n, shared by two fans.
  std::vector<std::vector<int>> spoke(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k)
    for (int s = 1; s <= n; ++s) {
      spoke[static_cast<std::size_t>(k)].push_back(static_cast<int>(points.size()));
      points.push_back(points[0] + (static_cast<double>(s) / n) * (base(k) - points[0]));
    }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  std::vector<Eigen::Vector3i> faces;
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector3d a = points[0], b = base(k), c = base((k + 1) % m);
    std::vector<std::vector<int>> id(static_cast<std::size_t>(n + 1));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        int v = 0;
        if (i == 0 && j == 0) {
          v = 0;
        } else if (j == 0) {
          v = spoke[static_cast<std::size_t>(k)][static_cast<std::size_t>(i - 1)];
        } else if (i == 0) {
          v = spoke[static_cast<std::size_t>((k + 1) % m)][static_cast<std::size_t>(j - 1)];
        } else {
          const bool rim = i + j == n;  // on the base edge: kept on it
          const double u = (i + (rim ? 0.0 : jitter(rng))) / n,
                       t = (j + (rim ? 0.0 : jitter(rng))) / n;
          v = static_cast<int>(points.size());
          points.push_back(a + u * (b - a) + t * (c - a));
        }
        id[static_cast<std::size_t>(i)].push_back(v);
      }
    const auto at = [&](int i, int j) {
      return id[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        faces.emplace_back(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j + 1 < n) faces.emplace_back(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
  }
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i)
    F.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  return make_mesh(V, F, "cone");
}

TEST(ExactLevelSets, ConeCirclesAreTheApexAngleTimesTheRadius) {
  const int m = 7;
  const double height = 0.8;
  const Mesh coarse = cone(m, height, 3, 1), fine = cone(m, height, 5, 7);
  ASSERT_EQ(coarse.n_faces(), m * 9);
  ASSERT_EQ(fine.n_faces(), m * 25);
  // The apex angle sum θ and the distance from the apex to the base polygon (to the middle of
  // a base edge, in the plane of its fan).
  const Eigen::Vector3d apex(0.0, 0.0, height), b0(1.0, 0.0, 0.0),
      b1(std::cos(2.0 * kPi / m), std::sin(2.0 * kPi / m), 0.0);
  const double theta = m * std::acos((b0 - apex).normalized().dot((b1 - apex).normalized()));
  ASSERT_LT(theta, 2.0 * kPi);
  const double rim = (0.5 * (b0 + b1) - apex).norm(), slant = (b0 - apex).norm();
  // Radii clear of the edges that lie on circles about the apex (the chords of the first
  // row of a cutting, at 1/n of the rim): there a level circle touches an edge, and where the
  // crossings are is ill-conditioned (~1e-8 of r, see level_set_lengths).
  std::vector<double> radii;
  for (const double f : {0.013, 0.23, 0.47, 0.71, 0.97}) radii.push_back(f * rim);
  for (const double f : {0.1, 0.4, 0.7, 0.95}) radii.push_back(rim + f * (slant - rim));  // cut
  std::sort(radii.begin(), radii.end());
  const Eigen::VectorXd a =
      ExactSolver(coarse).solve_field(Source::vertex(0)).level_set_lengths(radii);
  const Eigen::VectorXd b =
      ExactSolver(fine).solve_field(Source::vertex(0)).level_set_lengths(radii);
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double r = radii[i], circle = theta * r;
    if (r < rim) {
      EXPECT_NEAR(a[k], circle, kRel * circle) << r;
      EXPECT_NEAR(b[k], circle, kRel * circle) << r;
    } else {
      EXPECT_LT(a[k], circle) << r;  // the base cuts the circle
      EXPECT_GT(a[k], 0.0) << r;
      EXPECT_NEAR(a[k], b[k], kRel * circle) << r;
    }
  }
}

TEST(ExactLevelSets, SpheresConvergeToTheSmoothCircles) {
  // On a sphere of radius R the geodesic circle of radius r has length 2πR·sin(r/R). An
  // inscribed polyhedron with edges h is a metric perturbation of order (h/R)² (chords against
  // arcs), so its circles are off by a relative O((h/R)²): halving h divides the error by ~4;
  // we ask for a factor 2, and bound each error by (h/R)² of the length.
  const double R = 1.0;
  const std::vector<double> radii{R * kPi / 6.0, R * kPi / 3.0, R * kPi / 2.0, R * 2.0 * kPi / 3.0};
  const auto smooth = [&](double r) { return 2.0 * kPi * R * std::sin(r / R); };
  std::vector<double> error_at_third;  // at r = πR/3
  Eigen::VectorXd at_level_4;
  double h_4 = 0.0;
  for (const int k : {3, 4, 5}) {
    const Mesh mesh = procedural::icosphere(R, k);
    ASSERT_EQ(mesh.n_vertices(), 10 * (1 << (2 * k)) + 2);
    const Eigen::VectorXd lengths =
        ExactSolver(mesh).solve_field(Source::vertex(0)).level_set_lengths(radii);
    const double h = mesh.mean_edge_length() / R;
    for (std::size_t i = 0; i < radii.size(); ++i) {
      const double expected = smooth(radii[i]);
      EXPECT_NEAR(lengths[static_cast<Eigen::Index>(i)], expected, h * h * expected)
          << "k " << k << " r " << radii[i];
    }
    error_at_third.push_back(std::abs(lengths[1] - smooth(radii[1])));
    if (k == 4) at_level_4 = lengths, h_4 = h;
  }
  EXPECT_LT(error_at_third[1], error_at_third[0] / 2.0);
  EXPECT_LT(error_at_third[2], error_at_third[1] / 2.0);
  // A latitude-longitude sphere of about the same resolution, from a vertex on its equator:
  // both are within (h/R)² of the smooth circles, so within the sum of each other.
  const int rings = 32, segments = 64;
  const Mesh uv = procedural::uv_sphere(R, rings, segments);
  const int equator = 1 + (rings / 2 - 1) * segments;
  ASSERT_NEAR(uv.V()(equator, 2), 0.0, 1e-12);
  const Eigen::VectorXd lengths =
      ExactSolver(uv).solve_field(Source::vertex(equator)).level_set_lengths(radii);
  const double h_uv = uv.mean_edge_length() / R;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    EXPECT_NEAR(lengths[k], at_level_4[k], (h_4 * h_4 + h_uv * h_uv) * smooth(radii[i]))
        << radii[i];
  }
}

/// Sum of the angles at each vertex of a mesh.
Eigen::VectorXd angle_sums(const Mesh& mesh) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = mesh.V().row(mesh.F()(f, k)).transpose(),
                            a = mesh.V().row(mesh.F()(f, (k + 1) % 3)).transpose(),
                            b = mesh.V().row(mesh.F()(f, (k + 2) % 3)).transpose();
      sum[mesh.F()(f, k)] +=
          std::acos(std::clamp((a - p).normalized().dot((b - p).normalized()), -1.0, 1.0));
    }
  return sum;
}

TEST(ExactLevelSets, AgreeWithTheLimitOfExactIsocontoursOnARealMesh) {
  // exact_isocontours places its points on the exact level set, in order along it, so where
  // none is left unplaced its polyline is inscribed in the exact curve: never longer, and
  // converging to it as the subdivisions grow. Where the level set is smooth inside a face the
  // chords fall short by O(1/n²); where it has a corner (two wavefronts meeting at the cut
  // locus) by O(1/n) (the corner is cut), so from 16 to 256 subdivisions the deficit must
  // shrink at least 4-fold (16-fold for a corner alone, 256-fold for arcs alone).
  const Mesh mesh = load_mesh(test::resources_dir() / "meshes" / "elephant.off").mesh;
  ASSERT_EQ(mesh.n_vertices(), 2775);
  const ExactField field = ExactSolver(mesh).solve_field(Source::vertex(1000));
  const double top = field.vertices().values.maxCoeff();
  std::vector<double> radii;
  for (const double f : {0.1, 0.25, 0.4, 0.55, 0.7, 0.85}) radii.push_back(f * top);
  const Eigen::VectorXd lengths = field.level_set_lengths(radii);
  const Eigen::VectorXd linear =
      level_set_measures(mesh, field.vertices().values, radii, false).lengths;
  int checked = 0;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double r = radii[i], length = lengths[static_cast<Eigen::Index>(i)];
    ASSERT_GT(length, 0.0) << r;
    // Sanity: the piecewise-linear level set of the vertex values is a different curve, but
    // these radii span many edges (r ≥ 4 mean edges), where it is off by a few percent at most.
    EXPECT_NEAR(linear[static_cast<Eigen::Index>(i)], length, 0.1 * length) << r;
    const ExactIsocontours coarse = exact_isocontours(mesh, field, r, 16),
                           fine = exact_isocontours(mesh, field, r, 256);
    if (coarse.unplaced > 0 || fine.unplaced > 0) continue;
    ++checked;
    EXPECT_LE(coarse.contours.length, length * (1.0 + kRel)) << r;
    EXPECT_LE(fine.contours.length, length * (1.0 + kRel)) << r;
    EXPECT_LT(length - fine.contours.length,
              (length - coarse.contours.length) / 4.0 + kRel * length)
        << r;
  }
  EXPECT_GE(checked, 3);
}

TEST(ExactLevelSets, PseudoSourcesOnATorus) {
  // The inner side of a torus is made of saddle vertices (angle sum > 2π): pseudo-sources whose
  // windows carry the distance into their shadows. There every level set is smooth inside the
  // faces, so 64 chords per face fall short by O(θ²/24) of an arc of angle θ: ~1e-6 here, below
  // the 1e-4 asked.
  const Mesh mesh = procedural::torus(2.0, 0.7, 40, 16);
  const Eigen::VectorXd angles = angle_sums(mesh);
  EXPECT_GT((angles.array() > 2.0 * kPi + 1e-6).count(), mesh.n_vertices() / 4);
  const ExactField field = ExactSolver(mesh).solve_field(Source::vertex(5));
  const std::vector<double> radii{0.8, 2.5, 4.0, 5.5};  // around the tube, then the far side
  const Eigen::VectorXd lengths = field.level_set_lengths(radii);
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double length = lengths[static_cast<Eigen::Index>(i)];
    const ExactIsocontours polyline = exact_isocontours(mesh, field, radii[i], 64);
    ASSERT_EQ(polyline.unplaced, 0) << radii[i];
    EXPECT_LE(polyline.contours.length, length * (1.0 + kRel)) << radii[i];
    EXPECT_LT(length - polyline.contours.length, 1e-4 * length) << radii[i];
  }
}

TEST(ExactLevelSets, StadiumAroundASegment) {
  // The distance to a segment of length ℓ inside a plane: its level sets are stadiums of
  // length 2ℓ + 2πr while they stay inside the patch.
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, 0.3);
  const SurfacePoint p{301, Eigen::Vector3d(0.2, 0.3, 0.5)}, q{301, Eigen::Vector3d(0.6, 0.2, 0.2)};
  const double segment = (position(mesh, p) - position(mesh, q)).norm();
  ASSERT_GT(segment, 0.0);
  const ExactField field = ExactSolver(mesh).solve_field(Source::polyline({{p, q}}));
  const std::vector<double> radii{0.001, 0.05, 0.2, 0.4};
  const Eigen::VectorXd lengths = field.level_set_lengths(radii);
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double expected = 2.0 * segment + 2.0 * kPi * radii[i];
    EXPECT_NEAR(lengths[static_cast<Eigen::Index>(i)], expected, kRel * expected) << radii[i];
  }
}

TEST(ExactLevelSets, BadRadiiEmptyLevelsAndMaxRadius) {
  const Mesh mesh = procedural::plane_patch(2.0, 1.0, 24, 13, 0.3);
  const ExactSolver solver(mesh);
  const ExactField field = solver.solve_field(Source::vertex(7 * 25 + 11));
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  for (const std::vector<double>& bad :
       std::vector<std::vector<double>>{{nan}, {0.1, nan}, {-0.1}, {0.5, 0.2}, {0.1, inf}})
    EXPECT_THROW(field.level_set_lengths(bad), InvalidArgument);
  EXPECT_THROW(ExactField().level_set_lengths(std::vector<double>{0.1}), InternalError);
  EXPECT_EQ(field.level_set_lengths({}).size(), 0);
  // Beyond the largest distance (inside faces it is at most a vertex's plus an edge): nothing;
  // at 0 from a vertex, a point; equal radii, equal lengths.
  const double beyond = field.vertices().values.maxCoeff() + 2.0 * mesh.edge_lengths().maxCoeff();
  const std::vector<double> radii{0.0, 0.3, 0.3, beyond, 2.0 * beyond};
  const Eigen::VectorXd lengths = field.level_set_lengths(radii);
  EXPECT_EQ(lengths[0], 0.0);
  EXPECT_EQ(lengths[1], lengths[2]);
  EXPECT_EQ(lengths[3], 0.0);
  EXPECT_EQ(lengths[4], 0.0);
  // A field cut at max_radius has the same level sets below it (its windows there are the
  // same; it keeps every corner, so equal arcs may be counted by another candidate) and none
  // beyond, where distance_at is +infinity.
  const ExactField cut =
      ExactSolver(mesh, {.max_radius = 0.35}).solve_field(Source::vertex(7 * 25 + 11));
  const std::vector<double> around{0.1, 0.2, 0.3, 0.4, 0.6};
  const Eigen::VectorXd full = field.level_set_lengths(around),
                        part = cut.level_set_lengths(around);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(part[i], full[i], kRel * full[i]) << around[i];
  EXPECT_EQ(part[3], 0.0);
  EXPECT_EQ(part[4], 0.0);
}

}  // namespace
}  // namespace gics
