// SPDX-License-Identifier: MIT
#include "gics/core/baselines/spectrum.h"

#include "gics/core/geodesic/cholesky.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/support/error.h"
#include "gics/core/support/progress.h"

#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gics {
namespace {

/// The progress of one laplacian_spectrum(): units of Lanczos work (operator applications and
/// columns of the restart's V·Q update, which cost about as much) against an estimate of
/// 2·ncv (the first ncv-step factorization and one restart, the usual case) map to [0, 0.9];
/// the columns of the final eigenvectors Φ = V·Y to [0.9, 1).
class SpectrumProgress {
 public:
  SpectrumProgress(const Progress& progress, Eigen::Index ncv)
      : progress_(progress ? &progress : nullptr), expected_(2.0 * static_cast<double>(ncv)) {}

  /// One unit of Lanczos work is about to be done.
  void lanczos_step() const {
    ++units_;
    report(kLanczosShare * std::min(1.0, units_ / expected_));
  }
  /// A check without work to count.
  void check() const { report(last_); }
  /// `done` of `total` eigenvector columns computed.
  void eigenvectors(Eigen::Index done, Eigen::Index total) const {
    report(kLanczosShare + (1.0 - kLanczosShare) * static_cast<double>(done) /
                               static_cast<double>(std::max<Eigen::Index>(total, 1)) * kBeforeDone);
  }
  /// Calls the progress, if any, with a fraction no lower than the last; throws Cancelled when
  /// it returns false.
  void report(double fraction) const {
    if (progress_ == nullptr) return;
    last_ = std::max(last_, fraction);
    if (!(*progress_)(last_)) throw Cancelled();
  }

 private:
  static constexpr double kLanczosShare = 0.9, kBeforeDone = 0.999;
  const Progress* progress_;
  double expected_;
  mutable double units_ = 0.0, last_ = 0.0;
};

/// The shift-invert operator of the standard problem S ψ = λ ψ with S = A^{-1/2} W A^{-1/2}
/// (A diagonal): y = (S − σI)⁻¹ x = A^{1/2} (W − σA)⁻¹ A^{1/2} x. Its eigenvectors ψ are
/// orthonormal, so φ = A^{-1/2} ψ are A-orthonormal. Spectra's interface for the Lanczos
/// factorization (rows, perform_op); counts each application as a unit of progress.
class ShiftInvertOp {
 public:
  using Scalar = double;

  ShiftInvertOp(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& mass,
                const SpectrumProgress& progress)
      : W_(W),
        mass_(mass),
        sqrt_mass_(mass.cwiseSqrt()),
        buffer_(mass.size(), 1),
        progress_(progress) {}

  Eigen::Index rows() const { return mass_.size(); }
  Eigen::Index cols() const { return mass_.size(); }
  const SpectrumProgress& progress() const { return progress_; }

  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> shifted = W_;
    for (Eigen::Index i = 0; i < mass_.size(); ++i) shifted.coeffRef(i, i) -= sigma * mass_[i];
    factor_.emplace(shifted);
  }

  void perform_op(const double* x, double* y) const {
    progress_.lanczos_step();
    for (Eigen::Index i = 0; i < rows(); ++i) buffer_(i, 0) = sqrt_mass_[i] * x[i];
    const RowMajorBlock solution = factor_->solve(buffer_);
    for (Eigen::Index i = 0; i < rows(); ++i) y[i] = sqrt_mass_[i] * solution(i, 0);
  }

 private:
  const Eigen::SparseMatrix<double>& W_;
  const Eigen::VectorXd& mass_;
  Eigen::VectorXd sqrt_mass_;
  mutable RowMajorBlock buffer_;
  std::optional<SparseCholesky> factor_;
  const SpectrumProgress& progress_;
};

/// The operator as SymEigsShiftSolver sees it: a type of its own, so that the Lanczos
/// factorization Spectra builds for it can be the polling one below.
class PolledShiftInvertOp {
 public:
  using Scalar = double;
  explicit PolledShiftInvertOp(ShiftInvertOp& op) : op_(op) {}
  Eigen::Index rows() const { return op_.rows(); }
  Eigen::Index cols() const { return op_.cols(); }
  void set_shift(double sigma) { op_.set_shift(sigma); }
  void perform_op(const double* x, double* y) const { op_.perform_op(x, y); }
  ShiftInvertOp& op() const { return op_; }

 private:
  ShiftInvertOp& op_;
};

}  // namespace
}  // namespace gics

// Spectra's implicitly restarted Lanczos calls the operator once a step, but a restart then
// spends seconds in V·Q (8 s of 29 on a 44k-vertex mesh for 300 eigenpairs), and so does
// eigenvectors() in V·Y at the end (1.6 s): no poll there would keep a cancel from waiting for
// them. Spectra has no hook inside either, so the Lanczos factorization of our operator is
// specialized: Spectra's own for ShiftInvertOp, with compress_V doing the same products
// column by column (so the arithmetic is the same, bit for bit) with a poll between columns,
// compress_H polling (the restart's QR sweeps), and matrix_V able to stand in the identity
// so that eigenvectors() gives the Ritz vectors Y, multiplied by V in polled column blocks.
namespace Spectra {

template <>
class ArnoldiOp<double, gics::PolledShiftInvertOp, IdentityBOp>
    : public ArnoldiOp<double, gics::ShiftInvertOp, IdentityBOp> {
 public:
  ArnoldiOp(const gics::PolledShiftInvertOp& op, const IdentityBOp& identity)
      : ArnoldiOp<double, gics::ShiftInvertOp, IdentityBOp>(op.op(), identity), op_(op.op()) {}
  const gics::ShiftInvertOp& op() const { return op_; }

 private:
  const gics::ShiftInvertOp& op_;
};

template <>
class Lanczos<double, ArnoldiOp<double, gics::PolledShiftInvertOp, IdentityBOp>>
    : public Lanczos<double, ArnoldiOp<double, gics::ShiftInvertOp, IdentityBOp>> {
  using Op = ArnoldiOp<double, gics::ShiftInvertOp, IdentityBOp>;
  using Base = Lanczos<double, Op>;
  using Fac = Arnoldi<double, Op>;  // the members, named through the class that declares them
  using Matrix = Eigen::MatrixXd;
  using Vector = Eigen::VectorXd;

 public:
  Lanczos(ArnoldiOp<double, gics::PolledShiftInvertOp, IdentityBOp>&& op, Eigen::Index m)
      : Base(Op(op), m), progress_(op.op().progress()) {}

  /// H → QᵀHQ for one shift of the restart, with a check every few shifts.
  void compress_H(const TridiagQR<double>& decomp) {
    if (++shifts_ % kShiftsPerCheck == 0) progress_.check();
    Base::compress_H(decomp);
  }

  /// V → VQ and the new residual f, as Arnoldi::compress_V computes them, with a poll before
  /// each column.
  void compress_V(const Matrix& Q) {
    const Eigen::Index n = this->Fac::m_n, m = this->Fac::m_m, k = this->Fac::m_k;
    Matrix& V = this->Fac::m_fac_V;
    Vector& f = this->Fac::m_fac_f;
    Matrix Vs(n, k + 1);
    for (Eigen::Index i = 0; i < k; i++) {
      progress_.lanczos_step();
      const Eigen::Index nnz = m - k + i + 1;
      Eigen::Map<const Vector> q(&Q(0, i), nnz);
      Vs.col(i).noalias() = V.leftCols(nnz) * q;
    }
    Vs.col(k).noalias() = V * Q.col(k);
    V.leftCols(k + 1).noalias() = Vs;
    Vector fk = f * Q(m - 1, k - 1) + V.col(k) * this->Fac::m_fac_H(k, k - 1);
    f.swap(fk);
    this->Fac::m_beta = this->Fac::m_op.norm(f);
  }

  /// V, or while ritz_only(true) the identity, so that V·Y gives Y.
  const Matrix& matrix_V() const { return identity_.size() > 0 ? identity_ : Base::matrix_V(); }
  void ritz_only(bool on) {
    const Eigen::Index m = this->Fac::m_m;
    if (on)
      identity_ = Matrix::Identity(m, m);
    else
      identity_.resize(0, 0);
  }

 private:
  static constexpr int kShiftsPerCheck = 8;
  const gics::SpectrumProgress& progress_;
  int shifts_ = 0;
  Matrix identity_;
};

}  // namespace Spectra

namespace gics {
namespace {

/// Spectra's shift-invert solver, with the final eigenvectors computed in polled column blocks.
class ShiftInvertLanczos : public Spectra::SymEigsShiftSolver<PolledShiftInvertOp> {
 public:
  using Spectra::SymEigsShiftSolver<PolledShiftInvertOp>::SymEigsShiftSolver;

  /// eigenvectors(): V·Y for the converged Ritz vectors Y, in blocks of columns of ~10⁸
  /// multiply-adds (tens of ms), each a multiple of the product kernel's 4-column panels so
  /// that every sum is that of one product.
  Eigen::MatrixXd polled_eigenvectors(const SpectrumProgress& progress) {
    constexpr double kBlockWork = 1e8;
    m_fac.ritz_only(true);
    const Eigen::MatrixXd Y = eigenvectors();
    m_fac.ritz_only(false);
    const Eigen::MatrixXd& V = m_fac.matrix_V();
    const auto fit = static_cast<Eigen::Index>(kBlockWork / static_cast<double>(V.size()));
    const Eigen::Index block = std::max<Eigen::Index>(4, fit / 4 * 4);
    Eigen::MatrixXd out(V.rows(), Y.cols());
    for (Eigen::Index j = 0; j < Y.cols(); j += block) {
      progress.eigenvectors(j, Y.cols());
      const Eigen::Index w = std::min(block, Y.cols() - j);
      out.middleCols(j, w).noalias() = V * Y.middleCols(j, w);
    }
    return out;
  }
};

/// Restriction of the operators to the vertices some face uses (the others have no mass).
struct Compacted {
  std::vector<int> used;  // compact index -> mesh vertex
  Eigen::SparseMatrix<double> W;
  Eigen::VectorXd mass;
};

Compacted compact(const Mesh& mesh, double area_scale) {
  const EdgeLengthMesh elm = edge_length_mesh(mesh);
  const Eigen::SparseMatrix<double> W = cotan_laplacian(elm);  // scale invariant
  const Eigen::VectorXd mass = lumped_mass(elm) * area_scale;
  Compacted out;
  std::vector<int> index(static_cast<size_t>(mesh.n_vertices()), -1);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (mass[v] > 0) {
      index[static_cast<size_t>(v)] = static_cast<int>(out.used.size());
      out.used.push_back(v);
    }
  const auto n = static_cast<Eigen::Index>(out.used.size());
  if (n == mesh.n_vertices()) {
    out.W = W;
    out.mass = mass;
    return out;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index c = 0; c < W.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(W, c); it; ++it) {
      const int i = index[static_cast<size_t>(it.row())], j = index[static_cast<size_t>(it.col())];
      if (i >= 0 && j >= 0) triplets.emplace_back(i, j, it.value());
    }
  out.W.resize(n, n);
  out.W.setFromTriplets(triplets.begin(), triplets.end());
  out.mass.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) out.mass[i] = mass[out.used[static_cast<size_t>(i)]];
  return out;
}

}  // namespace

Spectrum laplacian_spectrum(const Mesh& mesh, const SpectrumOptions& options) {
  if (options.count < 1)
    throw InvalidArgument("spectrum: need at least 1 eigenpair, got " +
                          std::to_string(options.count));
  if (!(options.shift < 0) || !std::isfinite(options.shift))
    throw InvalidArgument("spectrum: the shift must be negative and finite");
  Spectrum out;
  out.area_scale = options.unit_area ? 1.0 / mesh.total_area() : 1.0;
  const Compacted op_data = compact(mesh, out.area_scale);
  const auto n = static_cast<Eigen::Index>(op_data.used.size());
  if (n < 3) throw MeshError("spectrum: fewer than 3 vertices are used by faces");
  const Eigen::Index k = std::min<Eigen::Index>(options.count, n - 1);
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * k + 1, 20));
  // σ is given for the unit-area mesh: eigenvalues scale as 1/area.
  const double sigma = options.shift * mesh.total_area() * out.area_scale;

  const SpectrumProgress progress(options.progress, ncv);
  progress.report(0.0);
  ShiftInvertOp op(op_data.W, op_data.mass, progress);
  PolledShiftInvertOp polled(op);
  ShiftInvertLanczos solver(polled, k, ncv, sigma);  // factors W − σA
  progress.check();
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                 Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful) {
    std::string message = "spectrum: shift-invert Lanczos did not converge to ";
    message += std::to_string(k);
    message += " eigenpairs in ";
    message += std::to_string(options.max_iterations);
    message += " restarts (";
    message += std::to_string(mesh.n_vertices());
    message += " vertices)";
    throw Error(message);
  }
  out.eigenvalues = solver.eigenvalues();
  Eigen::MatrixXd psi = solver.polled_eigenvectors(progress);
  // φ = A^{-1/2} ψ in ψ's own storage when every vertex is used (compact index = vertex):
  // zeroing a fresh #V×K matrix took a third of a second at 44k vertices and K = 300.
  const bool all_used = n == mesh.n_vertices();
  if (all_used)
    out.eigenvectors = std::move(psi);
  else
    out.eigenvectors = Eigen::MatrixXd::Zero(mesh.n_vertices(), k);
  const Eigen::MatrixXd& from = all_used ? out.eigenvectors : psi;
  out.mass = Eigen::VectorXd::Zero(mesh.n_vertices());
  const Eigen::VectorXd root = op_data.mass.cwiseSqrt();
  for (Eigen::Index i = 0; i < n; ++i)
    out.mass[op_data.used[static_cast<size_t>(i)]] = op_data.mass[i];
  for (Eigen::Index j = 0; j < k; ++j) {  // by columns, as they are stored
    if (j % 32 == 0) progress.check();
    for (Eigen::Index i = 0; i < n; ++i)
      out.eigenvectors(op_data.used[static_cast<size_t>(i)], j) = from(i, j) / root[i];
    // A sign convention, so that runs agree: the largest-magnitude entry of each φ is positive.
    Eigen::Index arg = 0;
    out.eigenvectors.col(j).cwiseAbs().maxCoeff(&arg);
    if (out.eigenvectors(arg, j) < 0) out.eigenvectors.col(j) *= -1.0;
  }
  progress.report(1.0);
  return out;
}

Eigen::Index first_nonzero_eigenvalue(const Spectrum& spectrum) {
  const Eigen::VectorXd& lambda = spectrum.eigenvalues;
  if (lambda.size() == 0) throw InvalidArgument("spectrum has no eigenvalues");
  const double zero = kZeroEigenvalueFraction * lambda.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (lambda[i] > zero) return i;
  throw InvalidArgument("spectrum: every eigenvalue is zero");
}

}  // namespace gics
