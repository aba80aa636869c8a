// SPDX-License-Identifier: MIT
#include "gics/core/cholesky.h"

#include "gics/core/error.h"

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
///   backward (Lᵀ z = y): for j descending: z_j = (… (y_j − L_{i1 j} z_{i1}) − … − L_{im j} z_{im}) / L_jj
///                        with i1 > … > im the rows below the diagonal, largest first.
/// The backward pass gathers (column j of L) for blocks, and scatters (row i of L) for a single
/// column, which gives the same subtraction sequence without a serial dependency chain.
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
void backward_gather(const SparseCholesky::Csc& L, double* X, int k_runtime, int stride) {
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

/// Single column: Lᵀ by rows (`Lt` holds the rows of L, diagonal last, columns ascending), so
/// z_j is final once every row below it has been scattered, in descending row order.
void backward_scatter(const SparseCholesky::Csc& Lt, double* x) {
  for (int i = Lt.n - 1; i >= 0; --i) {
    const double zi = x[i] *= Lt.inv_diag[static_cast<size_t>(i)];
    const int last = Lt.start[static_cast<size_t>(i) + 1] - 1;  // the diagonal
    for (int p = Lt.start[static_cast<size_t>(i)]; p < last; ++p)
      x[Lt.index[static_cast<size_t>(p)]] -= Lt.value[static_cast<size_t>(p)] * zi;
  }
}

template <int K>
void solve_block(const SparseCholesky::Csc& L, const SparseCholesky::Csc& Lt, double* X, int k, int stride) {
  forward<K>(L, X, k, stride);
  if (K == 1 && stride == 1)
    backward_scatter(Lt, X);
  else
    backward_gather<K>(L, X, k, stride);
}

}  // namespace

SparseCholesky::SparseCholesky(const Eigen::SparseMatrix<double>& A, std::span<const int> permutation) {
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
    // AMD and METIS nested dissection; CHOLMOD keeps the one with the least fill.
    c.nmethods = 2;
    c.method[0].ordering = CHOLMOD_AMD;
    c.method[1].ordering = CHOLMOD_METIS;
  } else {
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
  }
  // A given ordering is kept exactly (no postordering), so that systems sharing it share the
  // permuted numbering their callers work in.
  c.postorder = given.empty() ? 1 : 0;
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
  GICS_CHECK(c.status >= CHOLMOD_OK && factor->is_ll && !factor->is_super,
             "CHOLMOD could not convert the factor to simplicial LL'");

  const auto* fp = static_cast<const int*>(factor->p);
  const auto* fi = static_cast<const int*>(factor->i);
  const auto* fx = static_cast<const double*>(factor->x);
  const auto* fperm = static_cast<const int*>(factor->Perm);
  perm_.assign(fperm, fperm + n);
  L_.n = Lt_.n = n;
  L_.start.assign(fp, fp + n + 1);
  L_.index.assign(fi, fi + fp[n]);
  L_.value.assign(fx, fx + fp[n]);
  L_.inv_diag.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    GICS_CHECK(L_.index[static_cast<size_t>(fp[j])] == j, "Cholesky factor column does not start at its diagonal");
    L_.inv_diag[static_cast<size_t>(j)] = 1.0 / L_.value[static_cast<size_t>(fp[j])];
  }
  // Rows of L (columns ascending, so the diagonal comes last in each row).
  Lt_.start.assign(static_cast<size_t>(n) + 1, 0);
  for (int p = 0; p < fp[n]; ++p) ++Lt_.start[static_cast<size_t>(fi[p]) + 1];
  for (int i = 0; i < n; ++i) Lt_.start[static_cast<size_t>(i) + 1] += Lt_.start[static_cast<size_t>(i)];
  Lt_.index.resize(static_cast<size_t>(fp[n]));
  Lt_.value.resize(static_cast<size_t>(fp[n]));
  std::vector<int> fill(Lt_.start.begin(), Lt_.start.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int p = fp[j]; p < fp[j + 1]; ++p) {
      const auto q = static_cast<size_t>(fill[static_cast<size_t>(fi[p])]++);
      Lt_.index[q] = j;
      Lt_.value[q] = fx[p];
    }
  Lt_.inv_diag = L_.inv_diag;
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
    case 1: solve_block<1>(L_, Lt_, X, k, stride); break;
    case 2: solve_block<2>(L_, Lt_, X, k, stride); break;
    case 4: solve_block<4>(L_, Lt_, X, k, stride); break;
    case 8: solve_block<8>(L_, Lt_, X, k, stride); break;
    case 16: solve_block<16>(L_, Lt_, X, k, stride); break;
    case 32: solve_block<32>(L_, Lt_, X, k, stride); break;
    default: solve_block<0>(L_, Lt_, X, k, stride); break;
  }
}

}  // namespace gics
