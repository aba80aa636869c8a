// SPDX-License-Identifier: MIT
// The cone model of SignatureOptions::cone_radius (issue 19): θ·r below the cone radius, θ the
// source's cone angle, and the paper's lengths above it; the cone angles of every kind of point
// source; the "r" descriptors and their sidecars.
#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/curve_signature.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/support/error.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace gics {
namespace {

constexpr double kPi = std::numbers::pi;

/// A regular pyramid without its base: the apex (vertex 0) at height h over a ring of m
/// vertices of radius rho. Its apex angle is m times the apex angle of one isosceles face.
Mesh pyramid(int m, double rho, double h) {
  Eigen::MatrixX3d V(m + 1, 3);
  Eigen::MatrixX3i F(m, 3);
  V.row(0) << 0.0, 0.0, h;
  for (int k = 0; k < m; ++k) {
    const double a = 2.0 * kPi * k / m;
    V.row(k + 1) << rho * std::cos(a), rho * std::sin(a), 0.0;
    F.row(k) << 0, k + 1, (k + 1) % m + 1;
  }
  return make_mesh(V, F, "pyramid");
}

double pyramid_apex_angle(int m, double rho, double h) {
  const double slant = std::hypot(rho, h), base = 2.0 * rho * std::sin(kPi / m);
  return m * 2.0 * std::asin(base / (2.0 * slant));
}

SignatureOptions cone_options(double cone_radius, double exponent = 4.0) {
  SignatureOptions o;
  o.sampling = Sampling::power(exponent);
  o.cone_radius = cone_radius;
  return o;
}

TEST(SignatureCone, BelowTheConeRadiusTheLengthIsThetaRAndAboveItThePapers) {
  const Mesh mesh = pyramid(7, 1.0, 0.6);
  const double theta = pyramid_apex_angle(7, 1.0, 0.6);
  EXPECT_NEAR(source_cone_angle(mesh, Source::vertex(0)), theta, 1e-12);
  const HeatSolver solver(mesh);
  const SignatureOptions plain = cone_options(0.0), cone = cone_options(0.5);
  const Signature a = signature(solver, Source::vertex(0), plain);
  const Signature b = signature(solver, Source::vertex(0), cone);
  const double limit = 0.5 * mesh.mean_edge_length();
  ASSERT_EQ(a.radii, b.radii);
  int below = 0, above = 0;
  for (Eigen::Index i = 0; i < a.radii.size(); ++i) {
    if (a.radii[i] < limit) {
      ++below;
      EXPECT_NEAR(b.lengths[i], theta * a.radii[i], 1e-12 * theta * a.radii[i]) << i;
    } else {
      ++above;
      EXPECT_EQ(b.lengths[i], a.lengths[i]) << i;  // untouched, bit for bit
    }
  }
  // x⁴ puts most of its 100 radii near the source: both sides are exercised.
  EXPECT_GT(below, 10);
  EXPECT_GT(above, 10);
}

TEST(SignatureCone, TwoMeshingsOfAPlaneAgreeNearTheSourceOnlyWithTheConeModel) {
  // The same square, meshed on a regular grid and with jittered vertices: the level-set
  // polygons of the first ring differ with the triangulation, θ·r = 2πr does not.
  const Mesh regular = procedural::plane_patch(2.0, 2.0, 20, 20);
  const Mesh jittered = procedural::plane_patch(2.0, 2.0, 20, 20, 0.35, 7);
  const int centre = 10 * 21 + 10;  // vertex (10, 10), not moved far by the jitter
  const HeatSolver sr(regular), sj(jittered);
  const SignatureOptions plain = cone_options(0.0), cone = cone_options(1.0);
  const Signature pr = signature(sr, Source::vertex(centre), plain);
  const Signature pj = signature(sj, Source::vertex(centre), plain);
  const Signature cr = signature(sr, Source::vertex(centre), cone);
  const Signature cj = signature(sj, Source::vertex(centre), cone);
  // The first radius is far inside the first ring on both meshes.
  const double r0 = cr.radii[0] / cr.dmax;
  ASSERT_LT(r0 * cr.dmax, 0.5 * regular.mean_edge_length());
  // Relative lengths per unit radius at the first sample (radii differ with d_max).
  const double plain_r = pr.lengths[0] / pr.radii[0], plain_j = pj.lengths[0] / pj.radii[0];
  const double cone_r = cr.lengths[0] / cr.radii[0], cone_j = cj.lengths[0] / cj.radii[0];
  EXPECT_NEAR(cone_r, 2.0 * kPi, 1e-12);
  EXPECT_NEAR(cone_j, 2.0 * kPi, 1e-12);
  // The level-set polygons of the heat field are not the surface's length: the smoothed field
  // near its source (RESULTS.md §5) and the chords of the first ring put them more than 1% off
  // 2πr on both meshings, and they change with the triangulation (by far more than rounding).
  EXPECT_GT(std::abs(plain_r - 2.0 * kPi) / (2.0 * kPi), 0.01);
  EXPECT_GT(std::abs(plain_j - 2.0 * kPi) / (2.0 * kPi), 0.01);
  EXPECT_GT(std::abs(plain_r - plain_j) / plain_r, 1e-3);
}

TEST(SignatureCone, TheConeModelIsTheExactIsocurveLengthInsideTheStar) {
  // With exact geodesics the level set of a vertex source inside its star is a union of arcs
  // about the vertex: θ·r exactly. Checked on the pyramid's apex against the exact level set of
  // the window propagation, which is independent of the signature code.
  const Mesh mesh = pyramid(9, 1.0, 0.4);
  const double theta = pyramid_apex_angle(9, 1.0, 0.4);
  const ExactSolver solver(mesh);
  const ExactField field = solver.solve_field(Source::vertex(0));
  // The star's inradius: the distance from the apex to the base edges.
  const double slant = std::hypot(1.0, 0.4), half_base = std::sin(kPi / 9);
  const double inradius = std::sqrt(slant * slant - half_base * half_base);
  const double radii[] = {0.1 * inradius, 0.5 * inradius, 0.99 * inradius};
  const Eigen::VectorXd exact = field.level_set_lengths(radii);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(exact[i], theta * radii[i], 1e-9 * theta * radii[i]) << radii[i];
}

TEST(SignatureCone, ConeAnglesOfPointSources) {
  const Mesh plane = procedural::plane_patch(1.0, 1.0, 4, 4);
  // Inside a face, on an interior edge, on a boundary edge, at a corner of the square.
  EXPECT_NEAR(source_cone_angle(plane, Source::point({0, {0.2, 0.3, 0.5}})), 2 * kPi, 1e-15);
  EXPECT_NEAR(source_cone_angle(plane, Source::vertex(0)), kPi / 2, 1e-12);
  EXPECT_NEAR(source_cone_angle(plane, Source::vertex(6)), 2 * kPi, 1e-12);
  EXPECT_NEAR(source_cone_angle(plane, Source::vertex(1)), kPi, 1e-12);
  int interior_edge_faces = 0, boundary_edge_faces = 0;
  for (int f = 0; f < plane.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d b = Eigen::Vector3d::Constant(0.5);
      b[k] = 0.0;  // the midpoint of the edge opposite corner k
      const int a = plane.F()(f, (k + 1) % 3), c = plane.F()(f, (k + 2) % 3);
      const Eigen::Vector3d mid = 0.5 * (plane.V().row(a) + plane.V().row(c)).transpose();
      const bool on_boundary =
          (mid.x() == 0.0 || mid.x() == 1.0 || mid.y() == 0.0 || mid.y() == 1.0) &&
          (plane.V()(a, 0) == plane.V()(c, 0) || plane.V()(a, 1) == plane.V()(c, 1));
      const double angle = source_cone_angle(plane, Source::point({f, b}));
      EXPECT_NEAR(angle, on_boundary ? kPi : 2 * kPi, 1e-15) << f << " " << k;
      ++(on_boundary ? boundary_edge_faces : interior_edge_faces);
    }
  EXPECT_EQ(boundary_edge_faces, 16);  // 4 sides of 4 edges, each in one face
  EXPECT_GT(interior_edge_faces, 0);
  // The angle sums of all vertices: 2π inside, π on the sides, π/2 at the corners.
  const Eigen::VectorXd sums = vertex_angle_sums(plane);
  EXPECT_NEAR(sums.sum(), 9 * 2 * kPi + 12 * kPi + 4 * kPi / 2, 1e-10);
  // No cone: a polyline, a set of two vertices.
  const Source line = Source::polyline({{vertex_point(plane, 6), vertex_point(plane, 7)}});
  EXPECT_EQ(source_cone_angle(plane, line), 0.0);
  EXPECT_EQ(source_cone_angle(plane, Source{{6, 7}}), 0.0);
  EXPECT_THROW(source_cone_angle(plane, Source::vertex(plane.n_vertices())), InvalidArgument);
}

TEST(SignatureCone, SourcesWithoutAConeKeepTheFieldsLengths) {
  const Mesh plane = procedural::plane_patch(1.0, 1.0, 8, 8);
  const HeatSolver solver(plane);
  const SurfacePolyline line{{vertex_point(plane, 20), vertex_point(plane, 21)}};
  EXPECT_EQ(signature(solver, Source::polyline(line), cone_options(1.0)).lengths,
            signature(solver, Source::polyline(line), cone_options(0.0)).lengths);
  const Source pair{{20, 40}};
  EXPECT_EQ(signature(solver, pair, cone_options(1.0)).lengths,
            signature(solver, pair, cone_options(0.0)).lengths);
  // A bare field does not say what its source is.
  const Eigen::VectorXd field = solver.solve(Source::vertex(20)).values;
  EXPECT_THROW(signature(plane, field, cone_options(1.0)), InvalidArgument);  // no angle given
  const auto with = curve_signatures(solver, std::span(&line, 1), cone_options(1.0));
  const auto without = curve_signatures(solver, std::span(&line, 1), cone_options(0.0));
  EXPECT_EQ(with[0].lengths, without[0].lengths);
  for (const double bad :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(signature_radii(1.0, cone_options(bad)), InvalidArgument) << bad;
}

TEST(SignatureCone, DescriptorRowsAreTheSignaturesAndKeepTheirOptionsOnDisk) {
  const Mesh mesh = procedural::torus(3.0, 1.0, 24, 12);
  const HeatSolver solver(mesh);
  const SignatureOptions cone = cone_options(1.5);
  const std::vector<int> vertices = {0, 37, 100};
  const Descriptors d = compute_descriptors(solver, vertices, {.signature = cone});
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const Signature s = signature(solver, Source::vertex(vertices[k]), cone);
    EXPECT_TRUE(d.lengths.row(static_cast<Eigen::Index>(k))
                    .isApprox(s.lengths.transpose().cast<float>(), 1e-7f));
  }
  const auto path = test::temp_dir() / "cone.npy";
  save_descriptors(path, d);
  const Descriptors back = load_descriptors(path);
  EXPECT_EQ(back.options.cone_radius, 1.5);
  EXPECT_TRUE(same_signature_options(back.options, cone));
  EXPECT_FALSE(same_signature_options(back.options, cone_options(0.0)));
  // Parts with and without the model are not one descriptor set.
  const Descriptors plain = compute_descriptors(solver, std::vector<int>{1}, {});
  const Descriptors* parts[] = {&d, &plain};
  EXPECT_THROW(merge_descriptors(parts), InvalidArgument);
}

TEST(SignatureCone, DescriptorNames) {
  EXPECT_EQ(make_descriptor("gics:x4r")->name(), "gics:x4r1");
  EXPECT_EQ(make_descriptor("gics:x2r2.5")->name(), "gics:x2r2.5");
  EXPECT_EQ(make_descriptor("gics:xr")->name(), "gics:xr1");
  EXPECT_EQ(make_descriptor("gics:x4")->name(), "gics:x4");  // the paper's, unchanged
  EXPECT_EQ(make_descriptor(make_descriptor("gics:x4r3")->name())->name(), "gics:x4r3");
  for (const char* bad : {"gics:x4r0", "gics:x4r-1", "gics:x4rabc", "gics:x4rr", "gics:r"})
    EXPECT_THROW(make_descriptor(bad), InvalidArgument) << bad;
}

}  // namespace
}  // namespace gics
