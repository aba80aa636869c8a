// SPDX-License-Identifier: MIT
// Per-vertex principal curvatures and directions from a per-face estimate of the second
// fundamental form (Rusinkiewicz 2004, "Estimating curvatures and their derivatives on triangle
// meshes"), and the extremality coefficients e = ∇k·t of crest-line detection (Yoshizawa,
// Belyaev, Seidel 2005).
#pragma once

#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>

namespace gics {

struct CurvatureOptions {
  /// The most rounds accepted: each costs O(V + F), and past a few hundred the tensor is flat
  /// over the whole shape anyway (a million rounds ran for hours).
  static constexpr int kMaxSmoothing = 1000;
  /// Rounds of smoothing of the curvature tensor: each round replaces a vertex's tensor by the
  /// area-weighted mean over its closed one-ring (transported to its tangent plane). Noisy scans
  /// need one or two; 0 keeps the raw estimate. 0 to kMaxSmoothing.
  int smoothing = 0;
};

/// Principal curvatures with the sign convention of outward normals (a sphere of radius R has
/// k_max = k_min = 1/R when its faces are oriented counter-clockwise seen from outside).
struct Curvature {
  Eigen::MatrixX3d normals;  ///< #V×3 unit vertex normals (Max 1999 weights)
  Eigen::VectorXd k_max;     ///< #V larger principal curvature
  Eigen::VectorXd k_min;     ///< #V smaller principal curvature (k_min ≤ k_max)
  Eigen::MatrixX3d d_max;    ///< #V×3 unit tangent direction of k_max (sign arbitrary)
  Eigen::MatrixX3d d_min;    ///< #V×3 unit tangent direction of k_min, normal × d_max

  Eigen::VectorXd mean() const { return 0.5 * (k_max + k_min); }
  Eigen::VectorXd gaussian() const { return k_max.cwiseProduct(k_min); }
};

/// Throws InvalidArgument unless 0 <= smoothing <= kMaxSmoothing, naming the bound. Called by
/// principal_curvatures(); callers may check options with it before loading a mesh.
void check_curvature_options(const CurvatureOptions& options);

/// Rusinkiewicz's estimate: per face, the second fundamental form that best explains the
/// change of the vertex normals along the three edges (least squares); per vertex, the
/// area-weighted mean of its faces' forms rotated into the vertex's tangent plane; principal
/// values and directions by eigen-decomposition. Unreferenced vertices get zeros. O(V + F).
Curvature principal_curvatures(const Mesh& mesh, const CurvatureOptions& options = {});

/// #V gradient of a per-vertex scalar: the area-weighted mean of the gradients of its linear
/// interpolant over the incident faces, projected onto the vertex's tangent plane
/// (`normals`, #V×3). Throws InvalidArgument when `values` does not have #V entries.
Eigen::MatrixX3d vertex_gradient(const Mesh& mesh, const Eigen::VectorXd& values,
                                 const Eigen::MatrixX3d& normals);

/// Extremality coefficients of Yoshizawa et al.: e_max = ∇k_max·d_max and e_min = ∇k_min·d_min
/// per vertex (their sign follows the arbitrary sign of the direction). Crest lines are the
/// zero sets of e_max (ridges) and e_min (valleys).
struct Extremality {
  Eigen::VectorXd e_max;  ///< #V
  Eigen::VectorXd e_min;  ///< #V
};
Extremality extremality(const Mesh& mesh, const Curvature& curvature);

}  // namespace gics
