// SPDX-License-Identifier: MIT
#include "gics/core/baselines/spectrum.h"

#include "gics/core/geodesic/cholesky.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/support/error.h"

#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace gics {
namespace {

/// The shift-invert operator of the standard problem S ψ = λ ψ with S = A^{-1/2} W A^{-1/2}
/// (A diagonal): y = (S − σI)⁻¹ x = A^{1/2} (W − σA)⁻¹ A^{1/2} x. Its eigenvectors ψ are
/// orthonormal, so φ = A^{-1/2} ψ are A-orthonormal. Spectra's interface for SymEigsShiftSolver.
class ShiftInvertOp {
 public:
  using Scalar = double;

  ShiftInvertOp(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& mass)
      : W_(W), mass_(mass), sqrt_mass_(mass.cwiseSqrt()), buffer_(mass.size(), 1) {}

  Eigen::Index rows() const { return mass_.size(); }
  Eigen::Index cols() const { return mass_.size(); }

  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> shifted = W_;
    for (Eigen::Index i = 0; i < mass_.size(); ++i) shifted.coeffRef(i, i) -= sigma * mass_[i];
    factor_.emplace(shifted);
  }

  void perform_op(const double* x, double* y) const {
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

  ShiftInvertOp op(op_data.W, op_data.mass);
  Spectra::SymEigsShiftSolver<ShiftInvertOp> solver(op, k, ncv, sigma);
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
  const Eigen::MatrixXd psi = solver.eigenvectors();
  out.eigenvectors = Eigen::MatrixXd::Zero(mesh.n_vertices(), k);
  out.mass = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (Eigen::Index i = 0; i < n; ++i) {
    const int v = op_data.used[static_cast<size_t>(i)];
    out.mass[v] = op_data.mass[i];
    out.eigenvectors.row(v) = psi.row(i) / std::sqrt(op_data.mass[i]);
  }
  // A sign convention, so that runs agree: the largest-magnitude entry of each φ is positive.
  for (Eigen::Index j = 0; j < k; ++j) {
    Eigen::Index arg = 0;
    out.eigenvectors.col(j).cwiseAbs().maxCoeff(&arg);
    if (out.eigenvectors(arg, j) < 0) out.eigenvectors.col(j) *= -1.0;
  }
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
