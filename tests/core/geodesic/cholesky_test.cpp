// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/cholesky.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

namespace gics {
namespace {

/// The heat-method matrix M + L of a small sphere: symmetric positive definite.
Eigen::SparseMatrix<double> spd_matrix() {
  const EdgeLengthMesh mesh = edge_length_mesh(procedural::icosphere(1.0, 3));
  Eigen::SparseMatrix<double> A = cotan_laplacian(mesh);
  A += Eigen::SparseMatrix<double>(lumped_mass(mesh).asDiagonal());
  return A;
}

TEST(SparseCholesky, SolvesToRoundOff) {
  const Eigen::SparseMatrix<double> A = spd_matrix();
  const SparseCholesky chol(A);
  ASSERT_EQ(chol.size(), A.rows());
  EXPECT_GE(chol.factor_nonzeros(), (A.nonZeros() + A.rows()) / 2);
  const RowMajorBlock B = RowMajorBlock::Random(A.rows(), 3);
  const RowMajorBlock X = chol.solve(B);
  const Eigen::MatrixXd residual = A * Eigen::MatrixXd(X) - Eigen::MatrixXd(B);
  EXPECT_LE(residual.cwiseAbs().maxCoeff(),
            1e-12 * B.cwiseAbs().maxCoeff() * A.diagonal().maxCoeff() / A.diagonal().minCoeff());
}

TEST(SparseCholesky, EveryColumnIsSolvedAsIfAlone) {
  const Eigen::SparseMatrix<double> A = spd_matrix();
  const SparseCholesky chol(A);
  RowMajorBlock B = RowMajorBlock::Random(A.rows(), 37);
  B.col(5).setZero();
  B.col(6).setZero();
  B(10, 6) = 1.0;  // a sparse column, as a vertex source gives
  const RowMajorBlock all = chol.solve(B);
  for (const int width : {1, 2, 4, 7, 8, 16, 32}) {
    const RowMajorBlock part = chol.solve(B.leftCols(width));
    EXPECT_TRUE((part.array() == all.leftCols(width).array()).all()) << "block of " << width;
  }
  // A block embedded in a wider buffer (row stride > k).
  RowMajorBlock padded = RowMajorBlock::Zero(A.rows(), 9);
  for (int i = 0; i < chol.size(); ++i)
    padded.row(i).head(4) = B.row(chol.permutation()[static_cast<size_t>(i)]).head(4);
  chol.solve_permuted(padded.data(), 4, 9);
  for (int i = 0; i < chol.size(); ++i)
    EXPECT_TRUE((padded.row(i).head(4).array() ==
                 all.row(chol.permutation()[static_cast<size_t>(i)]).head(4).array())
                    .all());
}

TEST(SparseCholesky, KeepsAGivenPermutation) {
  const Eigen::SparseMatrix<double> A = spd_matrix();
  const SparseCholesky first(A);
  const SparseCholesky second(2.0 * A, first.permutation());
  EXPECT_EQ(second.permutation(), first.permutation());
  const RowMajorBlock B = RowMajorBlock::Random(A.rows(), 2);
  EXPECT_LE((2.0 * second.solve(B) - first.solve(B)).cwiseAbs().maxCoeff(),
            1e-12 * first.solve(B).cwiseAbs().maxCoeff());
}

/// The 7-point Laplacian of an m³ grid plus the identity: 3-D fill, so many flops a non-zero
/// of L that CHOLMOD factors it supernodally (the sphere's is simplicial).
Eigen::SparseMatrix<double> grid_matrix(int m) {
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [m](int i, int j, int k) { return (k * m + j) * m + i; };
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        t.emplace_back(id(i, j, k), id(i, j, k), 7.0);
        if (i + 1 < m) t.emplace_back(id(i, j, k), id(i + 1, j, k), -1.0);
        if (j + 1 < m) t.emplace_back(id(i, j, k), id(i, j + 1, k), -1.0);
        if (k + 1 < m) t.emplace_back(id(i, j, k), id(i, j, k + 1), -1.0);
      }
  Eigen::SparseMatrix<double> upper(m * m * m, m * m * m);
  upper.setFromTriplets(t.begin(), t.end());
  return Eigen::SparseMatrix<double>(upper.selfadjointView<Eigen::Upper>());
}

/// `A` with the rows and columns of every third unknown made diagonal (value 1).
Eigen::SparseMatrix<double> with_fixed_rows(Eigen::SparseMatrix<double> A) {
  A.prune([](Eigen::Index r, Eigen::Index c, double) { return r == c || (r % 3 && c % 3); });
  for (Eigen::Index v = 0; v < A.rows(); v += 3) A.coeffRef(v, v) = 1.0;
  return A;
}

TEST(SparseCholesky, FactorAllSharesOneAnalysisAndSolvesEachMatrix) {
  for (const Eigen::SparseMatrix<double>& A : {spd_matrix(), grid_matrix(18)}) {
    const Eigen::SparseMatrix<double> fixed = with_fixed_rows(A), twice = 2.0 * A;
    const Eigen::SparseMatrix<double>* matrices[] = {&A, &fixed, &twice};
    const std::vector<SparseCholesky> factors = SparseCholesky::factor_all(matrices);
    ASSERT_EQ(factors.size(), 3u);
    const RowMajorBlock B = RowMajorBlock::Random(A.rows(), 3);
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(factors[k].permutation(), factors[0].permutation());
      const Eigen::MatrixXd residual =
          *matrices[k] * Eigen::MatrixXd(factors[k].solve(B)) - Eigen::MatrixXd(B);
      EXPECT_LE(residual.cwiseAbs().maxCoeff(), 1e-10 * B.cwiseAbs().maxCoeff()) << "matrix " << k;
    }
    // The same factor as a factorization of its own (same ordering), to round-off.
    const SparseCholesky alone(fixed, factors[0].permutation());
    EXPECT_LE((alone.solve(B) - factors[1].solve(B)).cwiseAbs().maxCoeff(),
              1e-12 * alone.solve(B).cwiseAbs().maxCoeff());
    EXPECT_LT(factors[1].factor_nonzeros(), factors[0].factor_nonzeros());  // zeros dropped
  }
}

TEST(SparseCholesky, FactorAllRejectsOtherPatternsAndNamesTheIndefiniteMatrix) {
  const Eigen::SparseMatrix<double> A = spd_matrix();
  Eigen::SparseMatrix<double> wider = A;
  wider.coeffRef(A.rows() - 1, 0) = 1e-3;  // an entry A does not have
  wider.coeffRef(0, A.rows() - 1) = 1e-3;
  const Eigen::SparseMatrix<double>* other[] = {&A, &wider};
  EXPECT_THROW(SparseCholesky::factor_all(other), InvalidArgument);
  const Eigen::SparseMatrix<double> negative = -1.0 * A;
  const Eigen::SparseMatrix<double>* indefinite[] = {&A, &negative};
  try {
    SparseCholesky::factor_all(indefinite);
    ADD_FAILURE() << "an indefinite matrix was factored";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("matrix 1 is not positive definite"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SparseCholesky::factor_all({}), InvalidArgument);
}

TEST(SparseCholesky, RejectsBadInput) {
  const Eigen::SparseMatrix<double> A = spd_matrix();
  EXPECT_THROW(SparseCholesky(Eigen::SparseMatrix<double>(-1.0 * A)), InvalidArgument);
  EXPECT_THROW(SparseCholesky(Eigen::SparseMatrix<double>(3, 4)), InvalidArgument);
  const std::vector<int> short_perm = {0, 1};
  EXPECT_THROW(SparseCholesky(A, short_perm), InvalidArgument);
  const SparseCholesky chol(A);
  EXPECT_THROW(chol.solve(RowMajorBlock::Zero(A.rows() + 1, 1)), InvalidArgument);
}

}  // namespace
}  // namespace gics
