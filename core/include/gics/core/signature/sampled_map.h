// SPDX-License-Identifier: MIT
// D_GICS distance maps on big meshes from the descriptors of a few thousand samples instead of
// every vertex (issue 21; measured in docs/RESULTS.md §6): farthest-point samples on the edge
// graph, Shepard interpolation over each vertex's nearest samples, and the best match refined
// with the descriptors of the vertices around the best samples. On refined_elephant (44k
// vertices) 2000 samples put the best match within one edge of the full map's for 50 of 50
// sources, with Spearman 0.996, from 12x fewer geodesic fields. The refinement is bounded
// (refine_vertices, then descents over the 1-ring), so that it costs the same few thousand
// fields on a 711k-vertex scan as on a 44k one.
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/signature/descriptors.h"

#include <Eigen/Core>

#include <filesystem>
#include <vector>

namespace gics {

/// Targets of at least this many vertices get sampled maps by default (in `gics distance-map`,
/// `gics render` and the viewer): below it the full matrix takes seconds, and coarse meshes'
/// maps are too noisy from vertex to vertex to interpolate well (docs/RESULTS.md §6).
inline constexpr int kSampledMapFrom = 20'000;
/// The samples they get: on refined_elephant both of §6's criteria hold from 1000.
inline constexpr int kSampledMapSamples = 2'000;

/// The default sample count of a target of `n_vertices`: 0 (every vertex, the full map) below
/// kSampledMapFrom, else kSampledMapSamples.
int default_map_samples(int n_vertices);

struct SampledMapOptions {
  int samples = kSampledMapSamples;  ///< farthest-point samples (all vertices when at least it)
  int neighbours = 3;                ///< samples each vertex interpolates from, 1 to 8
  int refine_cells = 64;  ///< best samples whose cells get their own descriptors (0: none)
  /// At most this many vertices of those cells are refined: when the cells hold more (big
  /// meshes, cells of hundreds of vertices) those nearest their samples, i.e. equal discs
  /// about the best samples. On refined_elephant with 2000 samples 64 cells hold ~1400.
  int refine_vertices = 2048;
  /// Then descents: from the best computed vertex of each of the descent_starts best refined
  /// cells, steps to a better 1-ring neighbour while there is one (each step computes the
  /// unknown neighbours), at most descent_steps a descent. With the discs above a cell's own
  /// minimum may lie on its rim: on refined_elephant with 1000 samples (cells of ~44, discs
  /// of 32) one descent found the full map's best match for 42 of 50 sources, 8 for all 50
  /// (docs/RESULTS.md §6).
  int descent_steps = 64;
  int descent_starts = 8;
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
/// `known` (optional) holds descriptors of the same solver and options to reuse, e.g. those
/// of a coarser sampling: farthest-point samples are nested, so a 256-sample target's are the
/// first 256 of a 2000-sample one's, and a viewer shows the coarse map while the rest compute.
SampledTarget cached_sample_target(const GeodesicSolver& solver, const SampledMapOptions& options,
                                   const DescriptorOptions& descriptor_options,
                                   const std::filesystem::path& cache_dir,
                                   const Descriptors* known = nullptr);

/// The cache entry cached_sample_target() reads and writes for `samples` samples (at most the
/// vertex count) of `mesh`.
std::filesystem::path sampled_cache_path(const std::filesystem::path& cache_dir, const Mesh& mesh,
                                         const SignatureOptions& options, Method method,
                                         int samples);

/// D_GICS from `source` to every vertex of the target: exact at the samples and in the cells
/// (vertices whose nearest sample it is) of the refine_cells samples of least distance, whose
/// descriptors are computed now with `solver` (the target's, as given to sample_target), and
/// along the descents from the best of them; elsewhere the weighted mean of the nearest
/// samples' values, weights 1/d². +inf at vertices no sample reaches. Throws as
/// distance_map() and compute_descriptors(). Equals refine_distance_map() of
/// interpolated_distance_map().
Eigen::VectorXd sampled_distance_map(const Signature& source, const SampledTarget& target,
                                     const GeodesicSolver& solver,
                                     const SampledMapOptions& options = {},
                                     const DescriptorOptions& descriptor_options = {});

/// The map from the samples alone (no geodesic fields: milliseconds): exact at the samples,
/// interpolated elsewhere. Throws InvalidArgument when `target` was not sampled on `mesh`.
Eigen::VectorXd interpolated_distance_map(const Signature& source, const SampledTarget& target,
                                          const Mesh& mesh);

/// Refines an interpolated map in place (the refine_cells, refine_vertices, descent_steps and
/// descent_starts of `options`); its progress reports the refinement's fields, and a cancel throws
/// Cancelled with `map` partly refined (every value still a valid estimate).
void refine_distance_map(Eigen::VectorXd& map, const Signature& source, const SampledTarget& target,
                         const GeodesicSolver& solver, const SampledMapOptions& options = {},
                         const DescriptorOptions& descriptor_options = {});

}  // namespace gics
