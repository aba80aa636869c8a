// SPDX-License-Identifier: MIT
// Descriptor stability under decimation (METHOD.md "Decimation stability", paper §5.3): for
// every vertex of a low-resolution mesh, the descriptor distance to its high-resolution
// counterpart (the same vertex after half-edge collapses, or the nearest one), normalized so
// that descriptors with different distances can be put side by side.
#pragma once

#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/support/progress.h"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace gics {

/// The bound that normalized distances are divided by: the largest value the descriptor's
/// distance can take, since each of its terms lies in [0, 1]: n for GICS (rows of n lengths and
/// d_max; D_GICS averages two sums of at most n terms), the number of energies for WKS, of
/// radii for Tevs, 1 for HOG (χ² of two histograms summing to 1). HKS's L2 distance has no such
/// bound: 1 (its raw distance). The paper says "normalized signature distances" without
/// stating how; this is our reading.
double distance_bound(const Descriptor& descriptor);

struct StabilityOptions {
  int threads = 0;         ///< worker threads; 0 = one per core
  Progress progress = {};  ///< fraction done (descriptors, then distances); false cancels
};

struct StabilityResult {
  Eigen::VectorXd distance;    ///< #V(low): D(low row k, high row of counterpart[k])
  Eigen::VectorXd normalized;  ///< distance / distance_bound()
  std::vector<int> counterpart;
  double bound = 1.0;
  double mean = 0.0, max = 0.0;  ///< of `normalized`
};

/// Distances between rows already computed: `low_rows` #V(low) rows, `high_rows` one row per
/// high-res vertex id in counterpart (so high_rows.row(k) describes counterpart[k]). Throws
/// InvalidArgument on mismatched shapes.
StabilityResult stability(const Descriptor& descriptor, const FeatureMatrix& low_rows,
                          const FeatureMatrix& high_rows, std::span<const int> counterpart);

/// Computes the rows (all low-res vertices; the counterparts on the high-res mesh) with the
/// solvers' meshes and geodesics, then stability(). `counterpart` has one high-res id per
/// low-res vertex (decimate()'s vertex_map or nearest_vertex_map()). Throws InvalidArgument on a
/// wrong-sized map or an id out of range, Cancelled.
StabilityResult stability(const Descriptor& descriptor, const GeodesicSolver& high,
                          const GeodesicSolver& low, std::span<const int> counterpart,
                          const StabilityOptions& options = {});

}  // namespace gics
