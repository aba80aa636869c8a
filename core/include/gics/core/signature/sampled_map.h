// SPDX-License-Identifier: MIT
// D_GICS distance maps on big meshes from the descriptors of a few thousand samples instead of
// every vertex (issue 21; measured in docs/RESULTS.md §6): farthest-point samples on the edge
// graph, Shepard interpolation over each vertex's nearest samples, and the best match refined
// with the descriptors of the vertices around the best samples. On refined_elephant (44k
// vertices) 2000 samples put the best match within one edge of the full map's for 50 of 50
// sources, with Spearman 0.996, from 12x fewer geodesic fields.
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/signature/descriptors.h"

#include <Eigen/Core>

#include <filesystem>
#include <vector>

namespace gics {

struct SampledMapOptions {
  int samples = 2000;     ///< farthest-point samples (all vertices when at least the count)
  int neighbours = 3;     ///< samples each vertex interpolates from, 1 to 8
  int refine_cells = 64;  ///< best samples whose cells get their own descriptors (0: none)
};

/// A target shape prepared once for sampled maps: its samples, every vertex's nearest samples
/// and the samples' descriptors.
struct SampledTarget {
  std::vector<int> samples;  ///< vertex ids in farthest-point order
  /// #V × neighbours: indices into `samples`, nearest first (−1 where fewer are reachable), and
  /// their edge-graph distances (+inf there).
  Eigen::MatrixXi nearest;
  Eigen::MatrixXd distance;
  Descriptors descriptors;         ///< the samples' descriptors (vertices ascending)
  std::vector<int> row_of_sample;  ///< descriptors' row of samples[i]
};

/// Samples the solver's mesh and computes the samples' descriptors (progress: those).
/// Deterministic: the first sample is the vertex farthest from vertex 0, each next one the
/// vertex farthest from all chosen (unreached vertices, on other components, first). Throws
/// InvalidArgument on options out of range, Cancelled.
SampledTarget sample_target(const GeodesicSolver& solver, const SampledMapOptions& options = {},
                            const DescriptorOptions& descriptor_options = {});

/// The same target with the samples' descriptors read from `cache_dir` when a matching entry is
/// there, else computed and saved there (as cached_descriptors(); an empty or unwritable
/// `cache_dir` only disables the cache). The entry is the all-vertex entry's name with
/// "-s<samples>" before ".npy"; its sidecar lists the sample vertices, which must be this
/// sampling's for a hit (the sampling itself is recomputed: it is deterministic and cheap).
SampledTarget cached_sample_target(const GeodesicSolver& solver, const SampledMapOptions& options,
                                   const DescriptorOptions& descriptor_options,
                                   const std::filesystem::path& cache_dir);

/// D_GICS from `source` to every vertex of the target: exact at the samples and in the cells
/// (vertices whose nearest sample it is) of the refine_cells samples of least distance, whose
/// descriptors are computed now with `solver` (the target's, as given to sample_target);
/// elsewhere the weighted mean of the nearest samples' values, weights 1/d². +inf at vertices
/// no sample reaches. Throws as distance_map() and compute_descriptors().
Eigen::VectorXd sampled_distance_map(const Signature& source, const SampledTarget& target,
                                     const GeodesicSolver& solver,
                                     const SampledMapOptions& options = {},
                                     const DescriptorOptions& descriptor_options = {});

}  // namespace gics
