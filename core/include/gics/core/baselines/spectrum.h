// SPDX-License-Identifier: MIT
// Laplace–Beltrami eigenpairs of a mesh: the K smallest solutions of W φ = λ A φ with the
// cotangent stiffness W and the lumped mass A (laplacian.h), on the mesh scaled to unit total
// area, by shift-invert Lanczos (Spectra) on a prefactored sparse Cholesky. The spectral
// descriptors WKS (Aubry et al. 2011) and HKS (Sun et al. 2009) are built on it (METHOD.md).
#pragma once

#include "gics/core/mesh/mesh.h"
#include "gics/core/support/progress.h"

#include <Eigen/Core>

namespace gics {

struct SpectrumOptions {
  int count = 300;            ///< K, eigenpairs wanted; clamped to #referenced vertices − 1
  bool unit_area = true;      ///< scale the mesh to total area 1 first (eigenvalues ×area)
  double shift = -1e-2;       ///< σ of the shift-invert, in units of 1/area (σ·area on the
                              ///< unscaled mesh); must be negative so that W − σA is definite
  int max_iterations = 1000;  ///< Lanczos restarts before giving up
  double tolerance = 1e-10;   ///< relative accuracy of the Ritz values
  /// Polled before and after factoring W − σA, at every Lanczos step, at every column of a
  /// restart's basis update and between blocks of the final eigenvector product (~10⁸
  /// multiply-adds): 10–50 ms apart on 44k vertices. The units of Lanczos work done against an
  /// estimate of twice the Krylov dimension (the first factorization and one restart, the usual
  /// case) map to [0, 0.9], the eigenvector product to [0.9, 1); 1 at the end. Returning false
  /// cancels.
  Progress progress = {};
};

/// Eigenpairs sorted by ascending eigenvalue.
struct Spectrum {
  Eigen::VectorXd eigenvalues;   ///< K, ascending; the first is 0 up to rounding
  Eigen::MatrixXd eigenvectors;  ///< #V×K, A-orthonormal: Φᵀ A Φ = I (rows of vertices no
                                 ///< face uses are 0)
  Eigen::VectorXd mass;          ///< #V lumped mass A of the (scaled) mesh
  double area_scale = 1.0;       ///< factor applied to areas (1/total area with unit_area)
};

/// The K smallest eigenpairs of W φ = λ A φ. Throws InvalidArgument on count < 1 or a
/// non-negative shift, MeshError when fewer than 3 vertices are used by faces, Error when
/// the Lanczos iteration does not converge (the message names K and the iteration count), and
/// Cancelled when options.progress returns false (the progress changes nothing in the result).
Spectrum laplacian_spectrum(const Mesh& mesh, const SpectrumOptions& options = {});

/// Eigenvalues at most this fraction of the largest are treated as zero (constant functions
/// on the components) and skipped by WKS and HKS.
inline constexpr double kZeroEigenvalueFraction = 1e-8;

/// Index of the first eigenvalue that is not numerically zero (see kZeroEigenvalueFraction).
/// Throws InvalidArgument when all are zero.
Eigen::Index first_nonzero_eigenvalue(const Spectrum& spectrum);

}  // namespace gics
