// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/cholesky.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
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
