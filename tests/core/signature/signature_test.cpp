// SPDX-License-Identifier: MIT
// Radius sampling, signatures of analytic fields, and the signature distance.
#include "gics/core/signature/signature.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gics {
namespace {

constexpr double pi = std::numbers::pi;

/// The exact signature of a point on a sphere of radius R: l(r) = 2πR sin(r/R), d_max = πR.
Signature analytic_sphere(double R, const SignatureOptions& options = {}) {
  Signature s;
  s.dmax = pi * R;
  s.radii = signature_radii(s.dmax, options);
  s.lengths = s.radii.unaryExpr([&](double r) { return 2 * pi * R * std::sin(r / R); });
  s.lengths[s.lengths.size() - 1] = 0.0;  // the level d_max is the antipode alone
  return s;
}

TEST(SignatureRadii, FollowTheSamplingFunction) {
  SignatureOptions o;
  const Eigen::VectorXd r4 = signature_radii(3.0, o);
  ASSERT_EQ(r4.size(), 100);
  for (int i = 1; i <= 100; ++i) EXPECT_NEAR(r4[i - 1], std::pow(i / 100.0, 4) * 3.0, 1e-12);
  EXPECT_EQ(r4[99], 3.0);
  o.sampling = Sampling::power(1);
  o.samples = 10;
  const Eigen::VectorXd r1 = signature_radii(2.0, o);
  for (int i = 1; i <= 10; ++i) EXPECT_NEAR(r1[i - 1], 0.2 * i, 1e-12);
  // A user-given function: r_i = f(i δ) d_max / f(l_s), δ = l_s / n.
  o.sampling = Sampling::custom([](double x) { return std::exp(x) - 1; }, "exp");
  o.ls = 1.0;
  const Eigen::VectorXd re = signature_radii(1.0, o);
  EXPECT_NEAR(re[4], (std::exp(0.5) - 1) / (std::exp(1.0) - 1), 1e-12);
}

TEST(SignatureRadii, RefuseBadOptions) {
  SignatureOptions o;
  o.samples = 0;
  EXPECT_THROW(signature_radii(1.0, o), InvalidArgument);
  o = {};
  o.sampling = Sampling::custom([](double x) { return std::cos(x); }, "cos");
  EXPECT_THROW(signature_radii(1.0, o), InvalidArgument);
  EXPECT_THROW(Sampling::power(-1), InvalidArgument);
  // n is bounded, so that a typo is refused before n radii of every vertex are allocated.
  o = {};
  o.samples = SignatureOptions::kMaxSamples;
  EXPECT_EQ(signature_radii(1.0, o).size(), SignatureOptions::kMaxSamples);
  o.samples = SignatureOptions::kMaxSamples + 1;
  try {
    signature_radii(1.0, o);
    FAIL() << "no InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("100000"), std::string::npos) << e.what();
  }
}

TEST(Signature, OfAGreatCircleFieldMatchesTheSphere) {
  const double R = 1.0;
  const Mesh m = procedural::icosphere(R, 5);
  Eigen::VectorXd d(m.n_vertices());
  for (int i = 0; i < m.n_vertices(); ++i)
    d[i] = R * std::acos(std::clamp(m.V().row(i).dot(m.V().row(0)) / (R * R), -1.0, 1.0));
  const Signature s = signature(m, d);
  EXPECT_NEAR(s.dmax, pi * R, 1e-9);
  ASSERT_EQ(s.lengths.size(), 100);
  for (int i = 0; i < 99; ++i) {
    const double exact = 2 * pi * R * std::sin(s.radii[i] / R);
    if (s.radii[i] > 6 * m.mean_edge_length()) {  // below, only a few triangles resolve it
      EXPECT_NEAR(s.lengths[i], exact, 0.01 * exact + 1e-3) << i;
    }
    EXPECT_EQ(s.components[i], 1) << i;
  }
  EXPECT_EQ(s.lengths[99], 0.0);  // the level d_max collapses onto the antipode
}

TEST(Signature, NormalizedLengthsAreScaleInvariant) {
  SignatureOptions o;
  o.normalized = true;
  const Mesh small = procedural::icosphere(1.0, 3);
  const Mesh big = procedural::icosphere(3.0, 3);
  const auto field = [](const Mesh& m, double R) {
    Eigen::VectorXd d(m.n_vertices());
    for (int i = 0; i < m.n_vertices(); ++i)
      d[i] = R * std::acos(std::clamp(m.V().row(i).dot(m.V().row(0)) / (R * R), -1.0, 1.0));
    return d;
  };
  const Signature a = signature(small, field(small, 1.0), o);
  const Signature b = signature(big, field(big, 3.0), o);
  EXPECT_LT((a.lengths - b.lengths).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(signature_distance(a, b), 0.0, 1e-6);
}

TEST(SignatureDistance, IsZeroOnItselfAndSymmetric) {
  const Signature a = analytic_sphere(1.0);
  Signature b = analytic_sphere(1.3);
  b.lengths *= 0.9;
  EXPECT_EQ(signature_distance(a, a), 0.0);
  EXPECT_GT(signature_distance(a, b), 0.0);
  EXPECT_DOUBLE_EQ(signature_distance(a, b), signature_distance(b, a));
}

TEST(SignatureDistance, SpheresOfRadiiRAnd2R) {
  const Signature x = analytic_sphere(1.0), y = analytic_sphere(2.0);
  // Compared at the same fraction of d_max, lengths differ by a factor 2 everywhere: each of
  // the 99 terms is 1/3 and the last (0/0) is skipped.
  EXPECT_NEAR(signature_distance(x, y, RadiusMatching::relative), 33.0, 1e-9);
  // Compared at absolute radii (the paper's rule): with l_y exact, a term of D_g(x, y) is
  // |2 sin(πt) − 4 sin(πt/2)| / (2 sin(πt) + 4 sin(πt/2)) = tan²(πt/4) at t = r/(πR), and one of
  // D_g(y, x) is tan²(πt/2) for t up to 1/2. Interpolating y between its samples perturbs this
  // by well under 2%.
  double closed = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double t = std::pow(i / 100.0, 4);
    closed += std::pow(std::tan(pi * t / 4), 2);
    if (t <= 0.5) closed += std::pow(std::tan(pi * t / 2), 2);
  }
  closed /= 2;
  EXPECT_NEAR(signature_distance(x, y), closed, 0.02 * closed);
}

TEST(SignatureDistance, ComparesOnlyUpToTheSmallerDmax) {
  const Signature x = analytic_sphere(1.0);
  // y follows the same length function but ends at d_max = π/2: x's 16 samples beyond π/2
  // (those with (i/100)^4 > 1/2) would each add about 1 if they were compared.
  Signature y;
  y.dmax = pi / 2;
  y.radii = signature_radii(y.dmax);
  y.lengths = y.radii.unaryExpr([](double r) { return 2 * pi * std::sin(r); });
  EXPECT_LT(signature_distance_directed(x, y), 0.5);
  EXPECT_THROW(
      signature_distance(x, analytic_sphere(1.0, {.samples = 50}), RadiusMatching::relative),
      InvalidArgument);
}

TEST(SignatureDistance, DmaxDifferingByRoundingGivesZero) {
  // Two copies of one field (the same curve on a rigidly moved mesh) differ in the last bits of
  // d_max; the length at d_max is 0 in both, so the top sample must not compare 0 with a tiny
  // interpolated length (a term of 1).
  const Signature x = analytic_sphere(1.0);
  Signature y = x;
  y.dmax *= 1.0 + 1e-13;
  y.radii *= 1.0 + 1e-13;
  ASSERT_EQ(x.lengths[x.lengths.size() - 1], 0.0);
  EXPECT_LT(signature_distance(x, y), 1e-9);
}

TEST(SignatureDistance, ZeroLeadingLengthsDifferingByRoundingGiveZero) {
  // A curve source off the vertices has l(r) = 0 below its nearest vertex's distance. On a
  // rigidly moved copy the radii differ in the last bits, so x's last zero sample falls just
  // past y's and interpolating towards y's first non-zero length gives ~1e-20: a term of 1
  // against x's 0. Samples within rounding of each other must compare directly.
  Signature x = analytic_sphere(1.0, {.samples = 20});
  for (int i = 0; i < 5; ++i) x.lengths[i] = 0.0;
  for (const double scale : {1.0 + 1e-15, 1.0 - 1e-15}) {
    Signature y = x;
    y.dmax *= scale;
    y.radii *= scale;
    EXPECT_LT(signature_distance(x, y), 1e-9) << scale;
  }
  // A real difference in where the lengths start still counts.
  Signature z = x;
  z.lengths[4] = 0.5 * z.lengths[5];
  EXPECT_GT(signature_distance(x, z), 0.4);
}

}  // namespace
}  // namespace gics
