// SPDX-License-Identifier: MIT
// Per-vertex point descriptors behind one interface, so that evaluation (CMC, ROC, Princeton),
// the CLI and the viewer treat GICS and its baselines alike (METHOD.md "Baselines"): WKS
// (Aubry, Schlickewei, Cremers 2011), HKS (Sun, Ovsjanikov, Guibas 2009), HOG (histogram of
// geodesic distances), Tevs et al. 2011 (isocontour lengths at 16 small radii) and GICS.
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/mesh/mesh.h"
#include "gics/core/signature/signature.h"
#include "gics/core/support/progress.h"

#include <Eigen/Core>

#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace gics {

/// Feature rows, one per described vertex (row-major so a row is contiguous).
using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Per-call settings of Descriptor::compute().
struct DescriptorComputeOptions {
  /// Geodesic solver for the descriptors built on distance fields (HOG, Tevs, GICS); it must be
  /// bound to the mesh passed to compute(). When null, one of `method` is made.
  const GeodesicSolver* solver = nullptr;
  Method method = Method::heat;  ///< used when `solver` is null
  int threads = 0;               ///< worker threads; 0 = one per core
  Progress progress = {};        ///< fraction done; returning false cancels (throws Cancelled)
};

/// A point descriptor: a feature row per vertex and a distance between two rows.
class Descriptor {
 public:
  virtual ~Descriptor() = default;

  /// The name as the CLI spells it: "wks", "hks", "hog", "tevs", "gics:x4", ...
  virtual std::string name() const = 0;
  /// Values per row.
  virtual int dimensions() const = 0;

  /// Rows for `vertices` in the given order (all vertices, in order, when empty):
  /// #vertices × dimensions(). Deterministic whatever the thread count. Throws InvalidArgument
  /// on a vertex out of range or a solver bound to another mesh, Cancelled on cancel.
  virtual FeatureMatrix compute(const Mesh& mesh, std::span<const int> vertices = {},
                                const DescriptorComputeOptions& options = {}) const = 0;

  /// Distance between two rows of dimensions() values (from the same or different meshes):
  /// non-negative, symmetric, 0 for equal rows. Thread-safe.
  virtual double distance(std::span<const float> a, std::span<const float> b) const = 0;
};

/// WKS, METHOD.md: K eigenpairs on the unit-area mesh, N energies e_j = linspace(log λ₂,
/// log λ_max / 1.02, N), σ = variance·(e₂ − e₁); rows normalized per energy by
/// Σ_k exp(−(e − log λ_k)²/(2σ²)); zero eigenvalues skipped. Distance Σ_j |a−b|/(a+b).
struct WksOptions {
  int eigenpairs = 300;   ///< K (fewer when the mesh has fewer vertices)
  int energies = 100;     ///< N
  double variance = 6.0;  ///< σ in units of the energy step
};
/// Throws InvalidArgument on K < 2, N < 2 or variance ≤ 0; compute() throws Error when the
/// eigensolver does not converge (spectrum.h).
std::unique_ptr<Descriptor> make_wks(WksOptions options = {});

/// Scaled HKS: Σ_{k≥2} exp(−λ_k t) φ_k(x)² / Σ_k exp(−λ_k t) (the heat trace over all K),
/// at N times log-spaced in [4 ln 10/λ_K, 4 ln 10/λ₂], unit-area mesh. L2 distance.
struct HksOptions {
  int eigenpairs = 300;  ///< K
  int times = 100;       ///< N
};
/// Throws InvalidArgument on K < 2 or N < 2; compute() as for WKS.
std::unique_ptr<Descriptor> make_hks(HksOptions options = {});

/// HOG: the histogram of d_x over [0, d_max(x)] in equal bins, each vertex weighted by its
/// lumped area, normalized to sum 1. χ² distance ½ Σ (h−g)²/(h+g), 0/0 terms skipped.
struct HogOptions {
  int bins = 100;
};
/// Throws InvalidArgument on bins < 1.
std::unique_ptr<Descriptor> make_hog(HogOptions options = {});

/// Tevs et al. 2011: isocontour lengths (level_set_measures(), as GICS) at r_j = j·R/radii,
/// j = 1..radii, R = radius_fraction × the longest bounding-box edge of each mesh (METHOD.md),
/// or the fixed `radius` when set. Distance Σ |a−b|/|a+b|, 0/0 terms skipped (GICS's term).
/// The bounding box changes with the pose (TOSCA wolf0 and wolf1: longest edges 172 and 151),
/// so per-mesh radii differ between near-isometric shapes; a fixed radius (for instance the
/// reference's) compares equal radii.
struct TevsOptions {
  int radii = 16;
  double radius_fraction = 0.05;
  double radius = 0.0;  ///< R in mesh units; when > 0 it overrides radius_fraction
};
/// Throws InvalidArgument on radii < 1, radius_fraction ≤ 0 or radius < 0.
std::unique_ptr<Descriptor> make_tevs(TevsOptions options = {});

/// GICS through compute_descriptors() (descriptors.h): a row is the n lengths followed by
/// d_max, and the distance is signature_distance() of the two rebuilt signatures (absolute
/// radius matching, METHOD.md). Throws InvalidArgument on options signature_radii() refuses.
std::unique_ptr<Descriptor> make_gics(SignatureOptions options = {});

/// A descriptor by CLI name with default options: "wks", "hks", "hog", "tevs", "gics" (= x4),
/// "gics:x", "gics:x2", "gics:x4" or "gics:xP" for any positive P (the paper's GICS), and
/// "gics:xPr" / "gics:xPrC": GICS with the cone model below C mean edge lengths
/// (SignatureOptions::cone_radius; C = kDefaultConeRadius when omitted), the variant for
/// independently remeshed shapes (docs/RESULTS.md §8). Throws InvalidArgument listing the
/// valid names.
std::unique_ptr<Descriptor> make_descriptor(std::string_view name);

}  // namespace gics
