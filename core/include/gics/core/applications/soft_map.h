// SPDX-License-Identifier: MIT
// Soft maps by entropic optimal transport with heat-kernel convolutions (Solomon, de Goes,
// Peyré, Cuturi, Butscher, Nguyen, Du, Guibas 2015, "Convolutional Wasserstein distances"),
// with D_GICS as the compatibility term (Gehre, Bommes, Kobbelt 2016, §6.2): every vertex of a
// source shape maps to a probability distribution over the vertices of a target shape.
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/mesh/mesh.h"
#include "gics/core/signature/signature.h"
#include "gics/core/support/progress.h"

#include <Eigen/Core>

#include <memory>
#include <string_view>
#include <vector>

namespace gics {

/// The implicit-Euler heat operator H = (M + tL)⁻¹ M of one shape (intrinsic Delaunay cotan L,
/// lumped M), (M + tL) factored once. H·1 = 1 and H ≥ 0, so H diffuses a function for time t
/// while keeping constants; Hᵀ = M (M + tL)⁻¹ spreads a mass. Thread-safe once built.
class HeatKernel {
 public:
  /// t = t_factor · h², h the mean edge length. Throws InvalidArgument on t_factor ≤ 0.
  explicit HeatKernel(const Mesh& mesh, double t_factor = 1.0);
  ~HeatKernel();
  HeatKernel(HeatKernel&&) noexcept;

  int size() const;
  double time() const;
  /// #V lumped vertex areas of the operator's mass matrix.
  const Eigen::VectorXd& mass() const;
  /// H X for #V×k X (any k).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& X) const;
  /// Hᵀ X for #V×k X.
  Eigen::MatrixXd apply_transpose(const Eigen::MatrixXd& X) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Which point descriptor compares a source vertex with a target vertex.
enum class Compatibility {
  gics,  ///< D_GICS between all-vertex signatures (descriptors.h)
  wks,   ///< the WKS distance (point_descriptor.h)
};
std::string_view to_string(Compatibility c);
/// "gics" or "wks"; throws InvalidArgument otherwise.
Compatibility parse_compatibility(std::string_view name);

struct CompatibilityOptions {
  Compatibility kind = Compatibility::gics;
  SignatureOptions signature = {};  ///< GICS: n, f, l_s
  Method method = Method::heat;     ///< GICS: geodesic method of the descriptors
  int threads = 0;                  ///< 0 = one per core
  Progress progress = {};           ///< fraction done; returning false cancels
};

/// #Va×#Vb descriptor distances c(x, y) between every vertex of `a` and every vertex of `b`
/// (non-negative; small means similar). Throws Cancelled on cancel.
Eigen::MatrixXd compatibility_matrix(const Mesh& a, const Mesh& b,
                                     const CompatibilityOptions& options = {});

/// A pair of corresponding vertices given by the user.
struct Landmark {
  int source = -1;
  int target = -1;
};

struct SoftMapOptions {
  /// Entropic weight: the Gibbs kernel is exp(−c̄ / gamma) with c̄ the compatibility divided by
  /// its mean (so gamma is relative, whatever the descriptor's units). Smaller: sharper maps,
  /// slower convergence.
  double gamma = 0.05;
  double t_factor = 1.0;  ///< heat time on each shape, t = t_factor · h² (its mean edge h)
  int max_iterations = 2000;
  double tolerance = 1e-6;  ///< stop when Σ_y |π column sum − μ_b(y)| ≤ tolerance (mass 1)
  /// Optional landmarks: c̄ gets + landmark_weight · mean_k |d_a(x, a_k) − d_b(y, b_k)| / mean,
  /// the disagreement of heat-method geodesic distances to the landmarks.
  std::vector<Landmark> landmarks = {};
  double landmark_weight = 1.0;
  int max_vertices = 3000;  ///< larger shapes are refused (the map is a dense #Va×#Vb matrix)
  Progress progress = {};   ///< fraction of max_iterations done; returning false cancels
};

/// The soft map: the transport plan π between the area measures μ_a, μ_b (normalized vertex
/// areas), divided by μ_a per row.
struct SoftMap {
  Eigen::MatrixXd probabilities;  ///< #Va×#Vb, rows non-negative and summing to 1
  Eigen::VectorXd source_mass;    ///< μ_a, #Va, sums to 1
  Eigen::VectorXd target_mass;    ///< μ_b, #Vb, sums to 1
  int iterations = 0;             ///< Sinkhorn iterations made
  double marginal_error = 0.0;    ///< Σ_y |Σ_x π(x, y) − μ_b(y)| at the end
};

/// Throws the InvalidArgument of soft_map() when a shape has more than max_vertices vertices,
/// so callers can refuse before computing a compatibility matrix.
void check_soft_map_size(const Mesh& a, const Mesh& b, int max_vertices);

/// min gamma·KL(π | K) over π ≥ 0 with π·1 = μ_a and πᵀ·1 = μ_b, K = Ha G Hbᵀ: the entropic
/// transport of cost c̄ (Gibbs kernel G = exp(−c̄/gamma)) with the kernel convolved by the heat
/// operators Ha, Hb of both shapes, so maps are smooth on both sides. The plan is
/// π = diag(u) K diag(v). u and v come from Sinkhorn's alternating (Bregman) projections
/// in convolutional form: each iteration applies G twice and the prefactored heat solves four
/// times; the last projection is onto the rows, which therefore hold exactly. Throws
/// InvalidArgument when a shape has more than max_vertices vertices (suggesting
/// `gics decimate`), the matrix is not #Va×#Vb, non-finite or negative, gamma ≤ 0, or a
/// landmark is out of range; Cancelled on cancel.
SoftMap soft_map(const Mesh& a, const Mesh& b, const Eigen::MatrixXd& compatibility,
                 const SoftMapOptions& options = {});

}  // namespace gics
