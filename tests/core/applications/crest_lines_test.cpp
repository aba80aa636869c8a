// SPDX-License-Identifier: MIT
// Crest lines on an elliptic cylinder x = a cos θ, y = b sin θ (a > b), z in [0, H]. Its only
// crests are known in closed form: the curvature of the ellipse, ab/(a² sin²θ + b² cos²θ)^{3/2},
// peaks at the ends of the major axis (θ = 0, π: k = a/b²) and is minimal at the ends of the
// minor axis (k = b/a²), while k_min = 0 everywhere. So there are exactly two ridges, the
// straight lines (±a, 0, z), of strength (a/b²)·length; the minima must not be reported; and
// with the orientation reversed the same lines become valleys.
#include "gics/core/applications/crest_lines.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gics {
namespace {

constexpr double a = 2.0, b = 1.0, H = 4.0;

Mesh elliptic_cylinder(bool inward = false) {
  const Mesh c = procedural::cylinder(1.0, H, 96, 48);
  Eigen::MatrixX3d V = c.V();
  V.col(0) *= a;
  V.col(1) *= b;
  Eigen::MatrixX3i F = c.F();
  if (inward) F.col(1).swap(F.col(2));
  return make_mesh(V, F);
}

void expect_two_crests_on_the_major_axis(const Mesh& m, const CrestLines& lines, CrestType type) {
  ASSERT_EQ(lines.count(type), 2);
  ASSERT_EQ(lines.lines.size(), 2u);
  const double h = m.mean_edge_length();
  double sides = 0.0;
  for (const CrestLine& l : lines.lines) {
    EXPECT_EQ(l.type, type);
    ASSERT_EQ(l.points.size(), l.positions.size());
    ASSERT_GE(l.points.size(), 2u);
    for (const auto& p : l.positions) {
      EXPECT_NEAR(std::abs(p.x()), a, 0.01 * a);
      EXPECT_NEAR(p.y(), 0.0, h);
    }
    sides += l.positions.front().x() > 0 ? 1.0 : -1.0;
    EXPECT_GT(l.length, 0.8 * H);  // the boundary rows may be lost
    EXPECT_NEAR(l.strength, a / (b * b) * l.length, 0.1 * a / (b * b) * l.length);
    // Consecutive points share a face, so the line is a valid geodesic source.
    EXPECT_NO_THROW(validate(l.source(), m));
  }
  EXPECT_EQ(sides, 0.0);  // one on each side
}

TEST(CrestLines, EllipticCylinderHasTwoRidgesAtTheMajorAxis) {
  const Mesh m = elliptic_cylinder();
  const CrestLines lines = crest_lines(m);
  expect_two_crests_on_the_major_axis(m, lines, CrestType::ridge);
  EXPECT_EQ(lines.count(CrestType::valley), 0);
}

TEST(CrestLines, ReversedOrientationTurnsRidgesIntoValleys) {
  const Mesh m = elliptic_cylinder(true);
  const CrestLines lines = crest_lines(m);
  expect_two_crests_on_the_major_axis(m, lines, CrestType::valley);
  EXPECT_TRUE(crest_lines(m, {.valleys = false}).lines.empty());
}

TEST(CrestLines, ThresholdsFilterByStrengthAndLength) {
  const Mesh m = elliptic_cylinder();
  const CrestLines all = crest_lines(m);
  ASSERT_EQ(all.lines.size(), 2u);
  const double weakest = std::min(all.lines[0].strength, all.lines[1].strength);
  EXPECT_TRUE(crest_lines(m, {.threshold = weakest * 1.01}).lines.size() < 2u);
  EXPECT_TRUE(crest_lines(m, {.min_length = 2.0 * H}).lines.empty());
  EXPECT_THROW(crest_lines(m, {.threshold = -1.0}), InvalidArgument);
  EXPECT_EQ(parse_crest_type("valley"), CrestType::valley);
  EXPECT_THROW(parse_crest_type("crest"), InvalidArgument);
}

}  // namespace
}  // namespace gics
