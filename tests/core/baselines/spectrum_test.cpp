// SPDX-License-Identifier: MIT
// Laplace–Beltrami eigenpairs: the unit sphere's spectrum l(l+1) with multiplicity 2l+1 (and
// 4π·l(l+1) after scaling to unit area), A-orthonormal eigenvectors, invariance under scaling.
#include "gics/core/baselines/spectrum.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace gics {
namespace {

class SphereSpectrumTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sphere_ = new Mesh(procedural::icosphere(1.0, 4));
    ASSERT_EQ(sphere_->n_vertices(), 2562);
  }
  static void TearDownTestSuite() {
    delete sphere_;
    sphere_ = nullptr;
  }
  static Mesh* sphere_;
};
Mesh* SphereSpectrumTest::sphere_ = nullptr;

/// Eigenvalue k (0-based) of the unit sphere: l(l+1) where l² ≤ k < (l+1)².
double sphere_eigenvalue(int k) {
  const int l = static_cast<int>(std::floor(std::sqrt(static_cast<double>(k))));
  return l * (l + 1.0);
}

TEST_F(SphereSpectrumTest, UnscaledMatchesLTimesLPlusOne) {
  const Spectrum s = laplacian_spectrum(*sphere_, {.count = 30, .unit_area = false});
  ASSERT_EQ(s.eigenvalues.size(), 30);
  EXPECT_EQ(s.area_scale, 1.0);
  EXPECT_NEAR(s.eigenvalues[0], 0.0, 1e-8);
  // l ≤ 4: the first 25 eigenvalues, multiplicities 1, 3, 5, 7, 9.
  for (int k = 1; k < 25; ++k)
    EXPECT_NEAR(s.eigenvalues[k] / sphere_eigenvalue(k), 1.0, 0.01) << "eigenvalue " << k;
  // The next cluster (l = 5) is strictly above.
  EXPECT_GT(s.eigenvalues[25], 25.0);
}

TEST_F(SphereSpectrumTest, UnitAreaScalesEigenvaluesByTheArea) {
  const Spectrum s = laplacian_spectrum(*sphere_, {.count = 25});
  EXPECT_NEAR(s.area_scale * sphere_->total_area(), 1.0, 1e-12);
  EXPECT_NEAR(s.mass.sum(), 1.0, 1e-12);
  const double area = 4.0 * std::numbers::pi;
  for (int k = 1; k < 25; ++k)
    EXPECT_NEAR(s.eigenvalues[k] / (area * sphere_eigenvalue(k)), 1.0, 0.01) << "eigenvalue " << k;
}

TEST_F(SphereSpectrumTest, EigenvectorsAreMassOrthonormal) {
  const Spectrum s = laplacian_spectrum(*sphere_, {.count = 25});
  const Eigen::MatrixXd gram = s.eigenvectors.transpose() * s.mass.asDiagonal() * s.eigenvectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(25, 25)).cwiseAbs().maxCoeff(), 1e-8);
  // The first eigenvector is constant: 1/√area = 1 on the unit-area sphere.
  EXPECT_LT((s.eigenvectors.col(0).array() - 1.0).abs().maxCoeff(), 1e-6);
}

TEST_F(SphereSpectrumTest, AscendingAndFirstNonZeroSkipsTheConstant) {
  const Spectrum s = laplacian_spectrum(*sphere_, {.count = 10});
  for (int k = 1; k < 10; ++k) EXPECT_GE(s.eigenvalues[k], s.eigenvalues[k - 1]);
  EXPECT_EQ(first_nonzero_eigenvalue(s), 1);
}

TEST(SpectrumTest, UnitAreaEigenvaluesAreScaleInvariant) {
  const Mesh a = procedural::plane_patch(1.0, 1.6, 12, 15, 0.25, 3);
  const Mesh b = make_mesh(a.V() * 7.5, a.F());
  const Spectrum sa = laplacian_spectrum(a, {.count = 12});
  const Spectrum sb = laplacian_spectrum(b, {.count = 12});
  for (int k = 1; k < 12; ++k)
    EXPECT_NEAR(sb.eigenvalues[k] / sa.eigenvalues[k], 1.0, 1e-8) << "eigenvalue " << k;
}

TEST(SpectrumTest, CountIsClampedToTheVertexCount) {
  const Mesh m = procedural::plane_patch(1.0, 1.0, 2, 2);
  const Spectrum s = laplacian_spectrum(m, {.count = 300});
  EXPECT_EQ(s.eigenvalues.size(), m.n_vertices() - 1);
}

TEST(SpectrumTest, NonConvergenceIsAnError) {
  const Mesh m = procedural::icosphere(1.0, 3);
  try {
    laplacian_spectrum(m, {.count = 150, .max_iterations = 1, .tolerance = 1e-15});
    ADD_FAILURE() << "expected a convergence error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos) << e.what();
  }
}

TEST(SpectrumTest, RejectsBadOptions) {
  const Mesh m = procedural::plane_patch(1.0, 1.0, 4, 4);
  EXPECT_THROW(laplacian_spectrum(m, {.count = 0}), InvalidArgument);
  EXPECT_THROW(laplacian_spectrum(m, {.shift = 0.0}), InvalidArgument);
}

}  // namespace
}  // namespace gics
