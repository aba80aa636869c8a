// SPDX-License-Identifier: MIT
// Sparse Cholesky factorization for many right-hand sides at once, with results that do not
// depend on how many are solved together. CHOLMOD orders and factors (Chen, Davis, Hager,
// Rajamanickam 2008); the factor is then kept as a simplicial lower-triangular CSC matrix and
// solved by our own kernels, which apply, to every column of a block, exactly the operations
// a single column gets: that is what makes batched heat-method solves bit-identical to single
// ones (BLAS-3 supernodal solves round differently for different block widths).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <span>
#include <vector>

namespace gics {

/// Row-major dense block: row i holds unknown i of every right-hand side.
using RowMajorBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// P A Pᵀ = L Lᵀ for a symmetric positive definite A.
class SparseCholesky {
 public:
  /// Factors the n×n matrix A (only its lower triangle is read). With `permutation` empty,
  /// CHOLMOD picks the fill-reducing ordering (AMD, or METIS nested dissection when that fills
  /// less); otherwise new index i is old index permutation[i] (reuse one ordering for matrices of
  /// equal pattern). Throws InvalidArgument when A is not square, or not positive definite (naming
  /// the column).
  explicit SparseCholesky(const Eigen::SparseMatrix<double>& A,
                          std::span<const int> permutation = {});

  /// Factors of several n×n matrices sharing one symbolic analysis (ordering, elimination
  /// tree, column counts), computed for the first: every other matrix's lower-triangle pattern
  /// must lie within the first's (e.g. the first with some rows and columns made diagonal).
  /// All factors have the first's permutation. Throws as the constructor, and InvalidArgument
  /// when a pattern is not within the first's.
  static std::vector<SparseCholesky> factor_all(
      std::span<const Eigen::SparseMatrix<double>* const> matrices,
      std::span<const int> permutation = {});

  /// Simplicial factorization below this many flops a non-zero of L, supernodal above.
  static constexpr double kSupernodalSwitch = 200.0;

  int size() const { return static_cast<int>(perm_.size()); }
  /// #n fill-reducing permutation: permuted index i is original index permutation()[i].
  const std::vector<int>& permutation() const { return perm_; }
  /// Non-zeros of L, diagonal included (explicit zeros dropped).
  long long factor_nonzeros() const { return static_cast<long long>(L_.value.size()); }

  /// Solves A X = B for B of n×k, in original ordering; returns X.
  RowMajorBlock solve(const RowMajorBlock& B) const;

  /// Solves (P A Pᵀ) Y = X in place for the first `k` columns of a row-major block whose rows
  /// are in permuted order (row i is unknown permutation()[i]) and whose row stride is `stride`
  /// (≥ k), 1 ≤ k ≤ 64. Rows whose k entries are all zero are skipped in the forward pass,
  /// which changes nothing but the sign of zeros. Allocates nothing.
  void solve_permuted(double* X, int k, int stride) const;

  /// A compressed sparse triangle: `start` has n+1 offsets into `index` and `value`.
  struct Csc {
    int n = 0;
    std::vector<int> start, index;
    std::vector<double> value, inv_diag;
  };

 private:
  SparseCholesky() = default;
  void read_factor(const void* cholmod_factor, int n);  // a simplicial LL' cholmod_factor

  std::vector<int> perm_;
  Csc L_;  // columns of L, diagonal first
};

}  // namespace gics
