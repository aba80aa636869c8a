// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/cholesky.h"

#include "gics/core/support/error.h"

#include <cholmod.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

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

namespace {

/// A CHOLMOD view of a compressed lower triangle (no copy).
cholmod_sparse cholmod_view(Eigen::SparseMatrix<double>& lower) {
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<size_t>(lower.rows());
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
  return a;
}

/// Whether every entry of `b` is at a position `a` has (both compressed, sorted columns).
bool pattern_within(const Eigen::SparseMatrix<double>& b, const Eigen::SparseMatrix<double>& a) {
  for (Eigen::Index j = 0; j < b.outerSize(); ++j) {
    const int* ai = a.innerIndexPtr() + a.outerIndexPtr()[j];
    const int* a_end = a.innerIndexPtr() + a.outerIndexPtr()[j + 1];
    for (int p = b.outerIndexPtr()[j]; p < b.outerIndexPtr()[j + 1]; ++p) {
      while (ai < a_end && *ai < b.innerIndexPtr()[p]) ++ai;
      if (ai == a_end || *ai != b.innerIndexPtr()[p]) return false;
    }
  }
  return true;
}

/// "matrix [k ]is not positive definite[ (column c)]": k only when several are factored.
InvalidArgument not_positive_definite(size_t k, size_t count, const std::string& column) {
  std::string message = "Cholesky: matrix ";
  if (count > 1) message += std::to_string(k) + " ";
  message += "is not positive definite";
  if (!column.empty()) message += " (column " + column + ")";
  return InvalidArgument(message);
}

}  // namespace

SparseCholesky::SparseCholesky(const Eigen::SparseMatrix<double>& A,
                               std::span<const int> permutation) {
  const Eigen::SparseMatrix<double>* one[] = {&A};
  *this = std::move(factor_all(one, permutation).front());
}

std::vector<SparseCholesky> SparseCholesky::factor_all(
    std::span<const Eigen::SparseMatrix<double>* const> matrices,
    std::span<const int> permutation) {
  if (matrices.empty()) throw InvalidArgument("Cholesky: no matrix to factor");
  const Eigen::SparseMatrix<double>& A = *matrices.front();
  if (A.rows() != A.cols())
    throw InvalidArgument("Cholesky: matrix is " + std::to_string(A.rows()) + "x" +
                          std::to_string(A.cols()) + ", not square");
  const int n = static_cast<int>(A.rows());
  if (!permutation.empty() && static_cast<int>(permutation.size()) != n)
    throw InvalidArgument("Cholesky: permutation has " + std::to_string(permutation.size()) +
                          " entries for a matrix of size " + std::to_string(n));
  std::vector<Eigen::SparseMatrix<double>> lower;
  for (size_t k = 0; k < matrices.size(); ++k) {
    const Eigen::SparseMatrix<double>& M = *matrices[k];
    if (M.rows() != n || M.cols() != n)
      throw InvalidArgument("Cholesky: matrix " + std::to_string(k) + " is " +
                            std::to_string(M.rows()) + "x" + std::to_string(M.cols()) +
                            ", the first " + std::to_string(n) + "x" + std::to_string(n));
    lower.emplace_back(M.triangularView<Eigen::Lower>());
    lower.back().makeCompressed();
    if (k > 0 && !pattern_within(lower.back(), lower.front()))
      throw InvalidArgument("Cholesky: matrix " + std::to_string(k) +
                            " has entries outside the first matrix's pattern");
  }

  CholmodSession session;
  cholmod_common& c = session.common;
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
  c.final_ll = 1;  // LL' (unlike LDL') detects indefiniteness
  // Simplicial (up-looking, no BLAS) unless the factorization has more than this many flops a
  // non-zero of L. Measured with bench/heat_bench HeatPrecompute (2 cores, Debian's reference
  // BLAS): refined_elephant (87 flops a non-zero) precomputes in 265 ms simplicial against
  // 553 ms supernodal (whose small supernodes gain little from BLAS and pay for OpenMP); the
  // 164k-vertex icosphere7 (489) in 11.4 s against 7.0 s. CHOLMOD's default switch is 40.
  c.supernodal_switch = kSupernodalSwitch;
  const auto free_factor = [&c](cholmod_factor* f) { cholmod_free_factor(&f, &c); };
  cholmod_sparse first = cholmod_view(lower.front());
  std::unique_ptr<cholmod_factor, decltype(free_factor)> factor(
      cholmod_analyze_p(&first, given.empty() ? nullptr : given.data(), nullptr, 0, &c),
      free_factor);
  GICS_CHECK(factor != nullptr && c.status >= CHOLMOD_OK, "CHOLMOD analysis failed");

  // Every matrix refactors the one symbolic factor: the ordering, elimination tree and
  // column counts are computed once.
  std::vector<SparseCholesky> out;
  for (size_t k = 0; k < lower.size(); ++k) {
    cholmod_sparse a = cholmod_view(lower[k]);
    cholmod_factorize(&a, factor.get(), &c);
    if (c.status == CHOLMOD_NOT_POSDEF || factor->minor < factor->n)
      throw not_positive_definite(k, lower.size(), std::to_string(factor->minor));
    GICS_CHECK(c.status >= CHOLMOD_OK, "CHOLMOD factorization failed");
    // A supernodal factor is kept for the next matrix; its simplicial LL' copy is read.
    std::unique_ptr<cholmod_factor, decltype(free_factor)> copy(
        factor->is_super ? cholmod_copy_factor(factor.get(), &c) : nullptr, free_factor);
    cholmod_factor* simplicial = copy ? copy.get() : factor.get();
    if (copy) {
      cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, simplicial, &c);
      if (c.status == CHOLMOD_NOT_POSDEF) throw not_positive_definite(k, lower.size(), "");
    }
    GICS_CHECK(c.status >= CHOLMOD_OK && simplicial->is_ll && !simplicial->is_super,
               "CHOLMOD could not give the factor as simplicial LL'");
    SparseCholesky one;
    one.read_factor(simplicial, n);
    out.push_back(std::move(one));
  }
  return out;
}

void SparseCholesky::read_factor(const void* cholmod_factor_ptr, int n) {
  const auto* factor = static_cast<const cholmod_factor*>(cholmod_factor_ptr);
  const auto* fp = static_cast<const int*>(factor->p);
  const auto* fi = static_cast<const int*>(factor->i);
  const auto* fx = static_cast<const double*>(factor->x);
  const auto* fperm = static_cast<const int*>(factor->Perm);
  perm_.assign(fperm, fperm + n);
  // Relaxed supernodes carry explicit zeros into the simplicial copy, and a matrix whose
  // pattern is smaller than the analysed one leaves zeros too; they are dropped (each would
  // only subtract 0·y). A simplicial factor may have slack: column j holds nz[j] entries.
  const auto* nz = static_cast<const int*>(factor->nz);
  L_.n = n;
  size_t entries = 0;
  for (int j = 0; j < n; ++j) entries += static_cast<size_t>(nz ? nz[j] : fp[j + 1] - fp[j]);
  L_.start.resize(static_cast<size_t>(n) + 1);
  L_.index.resize(entries);
  L_.value.resize(entries);
  L_.inv_diag.resize(static_cast<size_t>(n));
  size_t kept = 0;
  L_.start[0] = 0;
  for (int j = 0; j < n; ++j) {
    const int end = nz ? fp[j] + nz[j] : fp[j + 1];
    GICS_CHECK(fi[fp[j]] == j, "Cholesky factor column does not start at its diagonal");
    L_.inv_diag[static_cast<size_t>(j)] = 1.0 / fx[fp[j]];
    for (int p = fp[j]; p < end; ++p)
      if (p == fp[j] || fx[p] != 0.0) {
        L_.index[kept] = fi[p];
        L_.value[kept] = fx[p];
        ++kept;
      }
    L_.start[static_cast<size_t>(j) + 1] = static_cast<int>(kept);
  }
  L_.index.resize(kept);
  L_.value.resize(kept);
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
