// SPDX-License-Identifier: MIT
// Soft maps: the heat operator keeps constants and positivity; a shape mapped to itself puts
// its mass near the identity or the mirror point; rows are distributions; marginals hold.
#include "gics/core/applications/soft_map.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gics {
namespace {

/// An icosphere with two bumps of different size in the xz plane: no symmetry but the mirror
/// y → −y, which maps the icosphere's vertices onto each other.
Mesh two_bump_blob() {
  const Mesh s = procedural::icosphere(1.0, 3);
  Eigen::MatrixX3d V = s.V();
  const Eigen::Vector3d a = Eigen::Vector3d(1.0, 0.0, 1.0).normalized(), b(-1.0, 0.0, 0.0);
  for (int i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d p = V.row(i).transpose();
    const double r = 1.0 + 0.6 * std::exp(-(p - a).squaredNorm() / 0.15) +
                     0.3 * std::exp(-(p - b).squaredNorm() / 0.3) + 0.2 * p.z() * p.z();
    V.row(i) = (r * p).transpose();
  }
  return make_mesh(V, s.F());
}

std::vector<int> mirror(const Mesh& m) {
  std::vector<int> s(m.n_vertices(), -1);
  for (int i = 0; i < m.n_vertices(); ++i) {
    const Eigen::RowVector3d q(m.V()(i, 0), -m.V()(i, 1), m.V()(i, 2));
    for (int j = 0; j < m.n_vertices(); ++j)
      if ((m.V().row(j) - q).norm() < 1e-9) s[i] = j;
  }
  return s;
}

TEST(HeatKernel, KeepsConstantsAndPositivity) {
  const Mesh m = two_bump_blob();
  const HeatKernel H(m);
  EXPECT_NEAR(H.mass().sum(), m.total_area(), 1e-9 * m.total_area());
  const Eigen::MatrixXd one = H.apply(Eigen::MatrixXd::Ones(m.n_vertices(), 1));
  EXPECT_NEAR((one.array() - 1.0).abs().maxCoeff(), 0.0, 1e-9);
  Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(m.n_vertices(), 70);  // wider than one block
  for (int k = 0; k < 70; ++k) delta(5 * k, k) = 1.0;
  const Eigen::MatrixXd spread = H.apply_transpose(delta);
  EXPECT_GT(spread.minCoeff(), -1e-12);
  for (int k = 0; k < 70; ++k) EXPECT_NEAR(spread.col(k).sum(), 1.0, 1e-9);  // mass kept
  EXPECT_THROW(HeatKernel(m, 0.0), InvalidArgument);
}

class SelfMap : public ::testing::TestWithParam<Compatibility> {};

TEST_P(SelfMap, ConcentratesNearTheIdentityOrItsMirror) {
  const Mesh m = two_bump_blob();
  ASSERT_EQ(m.n_vertices(), 642);
  const std::vector<int> s = mirror(m);
  ASSERT_EQ(std::count(s.begin(), s.end(), -1), 0);
  const Eigen::MatrixXd C =
      compatibility_matrix(m, m, {.kind = GetParam(), .signature = {.samples = 50}});
  ASSERT_EQ(C.rows(), 642);
  EXPECT_NEAR(C.diagonal().cwiseAbs().maxCoeff(), 0.0, 1e-9);
  const SoftMap map = soft_map(m, m, C, {.tolerance = 1e-7});
  const Eigen::MatrixXd& P = map.probabilities;
  ASSERT_EQ(P.rows(), 642);
  ASSERT_EQ(P.cols(), 642);
  EXPECT_GE(P.minCoeff(), 0.0);
  EXPECT_NEAR((P.rowwise().sum().array() - 1.0).abs().maxCoeff(), 0.0, 1e-9);
  EXPECT_LT(map.iterations, 2000);
  EXPECT_LE(map.marginal_error, 1e-6);  // the plan's column sums are μ_b
  // Expected distance from x's image to the nearer of x and its mirror, against the same for
  // a map that spreads x uniformly over the area.
  const HeatSolver solver(m);
  double mapped = 0.0, uniform = 0.0;
  for (int i = 0; i < m.n_vertices(); i += 3) {
    const Eigen::VectorXd d =
        solver.solve(Source::vertex(i)).values.cwiseMin(solver.solve(Source::vertex(s[i])).values);
    mapped += P.row(i).dot(d);
    uniform += map.target_mass.dot(d);
  }
  EXPECT_LT(mapped, 0.3 * uniform) << "mapped " << mapped << ", uniform " << uniform;
}

INSTANTIATE_TEST_SUITE_P(SoftMap, SelfMap,
                         ::testing::Values(Compatibility::gics, Compatibility::wks),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(SoftMap, LandmarksAndBadInput) {
  const Mesh m = procedural::icosphere(1.0, 2);
  const Eigen::MatrixXd C = compatibility_matrix(m, m, {.signature = {.samples = 20}});
  const SoftMap with = soft_map(m, m, C, {.landmarks = {{0, 0}, {5, 5}, {40, 40}}});
  // On a sphere the descriptor cannot tell points apart; three landmarks fix the identity.
  const SoftMap without = soft_map(m, m, C);
  EXPECT_GT(with.probabilities.diagonal().mean(), 2.0 * without.probabilities.diagonal().mean());
  EXPECT_THROW(soft_map(m, m, C, {.landmarks = {{0, 999}}}), InvalidArgument);
  EXPECT_THROW(soft_map(m, m, C.topRows(3)), InvalidArgument);
  EXPECT_THROW(soft_map(m, m, C, {.gamma = 0.0}), InvalidArgument);
  try {
    soft_map(m, m, C, {.max_vertices = 100});
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("decimate"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_compatibility("wks"), Compatibility::wks);
  EXPECT_THROW(parse_compatibility("hks"), InvalidArgument);
}

}  // namespace
}  // namespace gics
