// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/cholesky.h"

#include "gics/core/support/error.h"

#include <cholmod.h>

#include <memory>
#include <string>

namespace gics {
namespace {

/// Owns a cholmod_common for the duration of one factorization.
struct CholmodSession {
  cholmod_common common{};
  CholmodSession() { cholmod_start(&common); }
  ~CholmodSession() { cholmod_finish(&common); }
  CholmodSession(const CholmodSession&) = delete;
  CholmodSession& operator=(const CholmodSession&) = delete;
};

/// Kernels on blocks of K columns (k at run time when K == 0; at most max_block). Each column
/// sees the same operations in the same order whatever K is:
///   forward  (L y = x):  for j ascending: y_j *= 1/L_jj; then y_i -= L_ij·y_j for i > j ascending;
///   backward (Lᵀ z = y): for j descending: z_j = (… (y_j − L_{i1 j} z_{i1}) − … − L_{im j} z_{im})
///   / L_jj
///                        with i1 > … > im the rows below the diagonal, largest first.
/// (A scattering backward pass over the rows of L was tried for single columns: it gives the
/// same sequence, but its scattered writes made it 2.4× slower on refined_elephant.)
constexpr int max_block = 64;

template <int K>
void forward(const SparseCholesky::Csc& L, double* X, int k_runtime, int stride) {
  const int k = K > 0 ? K : k_runtime;
  double y[K > 0 ? K : max_block];
  for (int j = 0; j < L.n; ++j) {
    double* xj = X + static_cast<std::ptrdiff_t>(j) * stride;
    bool zero = true;
    for (int r = 0; r < k; ++r) zero = zero && xj[r] == 0.0;
    if (zero) continue;
    const double d = L.inv_diag[static_cast<size_t>(j)];
    for (int r = 0; r < k; ++r) y[r] = xj[r] = xj[r] * d;
    const int end = L.start[static_cast<size_t>(j) + 1];
    for (int p = L.start[static_cast<size_t>(j)] + 1; p < end; ++p) {
      double* xi = X + static_cast<std::ptrdiff_t>(L.index[static_cast<size_t>(p)]) * stride;
      const double l = L.value[static_cast<size_t>(p)];
      for (int r = 0; r < k; ++r) xi[r] -= l * y[r];
    }
  }
}

template <int K>
void backward(const SparseCholesky::Csc& L, double* X, int k_runtime, int stride) {
  const int k = K > 0 ? K : k_runtime;
  double acc[K > 0 ? K : max_block];
  for (int j = L.n - 1; j >= 0; --j) {
    double* xj = X + static_cast<std::ptrdiff_t>(j) * stride;
    for (int r = 0; r < k; ++r) acc[r] = xj[r];
    const int first = L.start[static_cast<size_t>(j)];
    for (int p = L.start[static_cast<size_t>(j) + 1] - 1; p > first; --p) {
      const double* xi = X + static_cast<std::ptrdiff_t>(L.index[static_cast<size_t>(p)]) * stride;
      const double l = L.value[static_cast<size_t>(p)];
      for (int r = 0; r < k; ++r) acc[r] -= l * xi[r];
    }
    const double d = L.inv_diag[static_cast<size_t>(j)];
    for (int r = 0; r < k; ++r) xj[r] = acc[r] * d;
  }
}

template <int K>
void solve_block(const SparseCholesky::Csc& L, double* X, int k, int stride) {
  forward<K>(L, X, k, stride);
  backward<K>(L, X, k, stride);
}

}  // namespace

SparseCholesky::SparseCholesky(const Eigen::SparseMatrix<double>& A,
                               std::span<const int> permutation) {
  if (A.rows() != A.cols())
    throw InvalidArgument("Cholesky: matrix is " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.cols()) + ", not square");
  const int n = static_cast<int>(A.rows());
  if (!permutation.empty() && static_cast<int>(permutation.size()) != n)
    throw InvalidArgument("Cholesky: permutation has " + std::to_string(permutation.size()) +
                          " entries for a matrix of size " + std::to_string(n));
  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();

  CholmodSession session;
  cholmod_common& c = session.common;
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<size_t>(n);
  a.nzmax = static_cast<size_t>(lower.nonZeros());
  a.p = lower.outerIndexPtr();
  a.i = lower.innerIndexPtr();
  a.x = lower.valuePtr();
  a.stype = -1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;

  std::vector<int> given(permutation.begin(), permutation.end());
  if (given.empty()) {
    // CHOLMOD's default strategy: AMD, and METIS nested dissection as well when AMD's fill is
    // poor, keeping the one with the least fill. On man_6890 AMD stands (116k non-zeros); on a
    // 164k-vertex sphere nested dissection wins (8.4M vs 11.8M).
    c.nmethods = 0;
  } else {
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
  }
  // A given ordering is kept exactly (no postordering), so that systems sharing it share the
  // permuted numbering their callers work in.
  c.postorder = given.empty() ? 1 : 0;
  c.print = 0;     // failures are reported by the exceptions below
  c.final_ll = 1;  // simplicial LL' as well, which (unlike LDL') detects indefiniteness
  const auto free_factor = [&c](cholmod_factor* f) { cholmod_free_factor(&f, &c); };
  std::unique_ptr<cholmod_factor, decltype(free_factor)> factor(
      cholmod_analyze_p(&a, given.empty() ? nullptr : given.data(), nullptr, 0, &c), free_factor);
  GICS_CHECK(factor != nullptr && c.status >= CHOLMOD_OK, "CHOLMOD analysis failed");
  cholmod_factorize(&a, factor.get(), &c);
  if (c.status == CHOLMOD_NOT_POSDEF || factor->minor < factor->n)
    throw InvalidArgument("Cholesky: matrix is not positive definite (column " +
                          std::to_string(factor->minor) + ")");
  GICS_CHECK(c.status >= CHOLMOD_OK, "CHOLMOD factorization failed");
  cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, factor.get(), &c);
  if (c.status == CHOLMOD_NOT_POSDEF)
    throw InvalidArgument("Cholesky: matrix is not positive definite");
  GICS_CHECK(c.status >= CHOLMOD_OK && factor->is_ll && !factor->is_super,
             "CHOLMOD could not convert the factor to simplicial LL'");

  const auto* fp = static_cast<const int*>(factor->p);
  const auto* fi = static_cast<const int*>(factor->i);
  const auto* fx = static_cast<const double*>(factor->x);
  const auto* fperm = static_cast<const int*>(factor->Perm);
  perm_.assign(fperm, fperm + n);
  // Relaxed supernodes carry explicit zeros into the simplicial copy; they are dropped (each
  // would only subtract 0·y).
  L_.n = n;
  L_.start.assign(1, 0);
  L_.index.reserve(static_cast<size_t>(fp[n]));
  L_.value.reserve(static_cast<size_t>(fp[n]));
  L_.inv_diag.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    GICS_CHECK(fi[fp[j]] == j, "Cholesky factor column does not start at its diagonal");
    L_.inv_diag[static_cast<size_t>(j)] = 1.0 / fx[fp[j]];
    for (int p = fp[j]; p < fp[j + 1]; ++p)
      if (p == fp[j] || fx[p] != 0.0) {
        L_.index.push_back(fi[p]);
        L_.value.push_back(fx[p]);
      }
    L_.start.push_back(static_cast<int>(L_.index.size()));
  }
}

RowMajorBlock SparseCholesky::solve(const RowMajorBlock& B) const {
  if (B.rows() != size())
    throw InvalidArgument("Cholesky solve: right-hand side has " + std::to_string(B.rows()) +
                          " rows, expected " + std::to_string(size()));
  RowMajorBlock Y(B.rows(), B.cols());
  for (int i = 0; i < size(); ++i) Y.row(i) = B.row(perm_[static_cast<size_t>(i)]);
  solve_permuted(Y.data(), static_cast<int>(Y.cols()), static_cast<int>(Y.cols()));
  RowMajorBlock X(B.rows(), B.cols());
  for (int i = 0; i < size(); ++i) X.row(perm_[static_cast<size_t>(i)]) = Y.row(i);
  return X;
}

void SparseCholesky::solve_permuted(double* X, int k, int stride) const {
  if (k <= 0) return;
  GICS_CHECK(stride >= k, "Cholesky solve: row stride smaller than the block width");
  GICS_CHECK(k <= max_block, "Cholesky solve: block wider than 64 columns");
  switch (k) {
    case 1:
      solve_block<1>(L_, X, k, stride);
      break;
    case 2:
      solve_block<2>(L_, X, k, stride);
      break;
    case 4:
      solve_block<4>(L_, X, k, stride);
      break;
    case 8:
      solve_block<8>(L_, X, k, stride);
      break;
    case 16:
      solve_block<16>(L_, X, k, stride);
      break;
    case 32:
      solve_block<32>(L_, X, k, stride);
      break;
    default:
      solve_block<0>(L_, X, k, stride);
      break;
  }
}

}  // namespace gics
