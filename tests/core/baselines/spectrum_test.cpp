// SPDX-License-Identifier: MIT
// Laplace–Beltrami eigenpairs: the unit sphere's spectrum l(l+1) with multiplicity 2l+1 (and
// 4π·l(l+1) after scaling to unit area), A-orthonormal eigenvectors, invariance under scaling.
#include "gics/core/baselines/spectrum.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"
#include "gics/core/support/progress.h"

#include "progress_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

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

using test::expect_rising_to_one;
using test::ProgressLog;

// The progress is polled all along (every Lanczos step at least: more calls than the Krylov
// dimension) with fractions rising to 1, and changes nothing in the result, bit for bit.
TEST_F(SphereSpectrumTest, ProgressRisesToOneAndChangesNothing) {
  constexpr int kCount = 40;  // a Krylov space of 81 vectors
  const Spectrum plain = laplacian_spectrum(*sphere_, {.count = kCount});
  ProgressLog log;
  const Spectrum polled = laplacian_spectrum(*sphere_, {.count = kCount, .progress = log.accept()});
  EXPECT_EQ(polled.eigenvalues, plain.eigenvalues);
  EXPECT_EQ(polled.eigenvectors, plain.eigenvectors);
  EXPECT_EQ(polled.mass, plain.mass);
  expect_rising_to_one(log.fractions, 82);  // more calls than the Krylov dimension
}

// The call that returns false is the last, wherever it falls: before or after the
// factorization, in a Lanczos step, in a restart (the sphere's repeated eigenvalues take
// several), in the eigenvectors, or at the end.
TEST_F(SphereSpectrumTest, ProgressReturningFalseThrowsCancelledAtOnce) {
  constexpr int kCount = 40;
  ProgressLog full;
  laplacian_spectrum(*sphere_, {.count = kCount, .progress = full.accept()});
  const std::size_t calls = full.fractions.size();
  ASSERT_GT(calls, 2u * 81u) << "no restart to cancel in";
  for (std::size_t k = 0; k <= 12; ++k) {
    const std::size_t n = std::max<std::size_t>(1, k * calls / 12);
    ProgressLog log;
    EXPECT_THROW(laplacian_spectrum(*sphere_, {.count = kCount, .progress = log.stop_at(n)}),
                 Cancelled)
        << n << " of " << calls;
    EXPECT_EQ(log.fractions.size(), n);
  }
}

TEST(SpectrumTest, RejectsBadOptions) {
  const Mesh m = procedural::plane_patch(1.0, 1.0, 4, 4);
  EXPECT_THROW(laplacian_spectrum(m, {.count = 0}), InvalidArgument);
  EXPECT_THROW(laplacian_spectrum(m, {.shift = 0.0}), InvalidArgument);
}

}  // namespace
}  // namespace gics
