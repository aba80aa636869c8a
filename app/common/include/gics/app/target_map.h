// SPDX-License-Identifier: MIT
// D_GICS maps onto a target shape as `gics distance-map`, `gics render` and gics.render()
// compute them: from all-vertex descriptors (cached), or on big targets from farthest-point
// samples (core/signature/sampled_map.h), chosen by the CLI's --map-samples.
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/signature/descriptors.h"

#include <Eigen/Core>

#include <filesystem>
#include <string>

namespace gics::app {

/// The samples --map-samples `value` gives a target of `n_vertices`: 0 for every vertex (the
/// full map). Throws InvalidArgument on a bad value.
int map_samples_for(const std::string& value, int n_vertices);

/// D_GICS from `source` to every vertex of the solver's mesh: the full map when `samples` is 0,
/// else the sampled one (core sampled_distance_map). Descriptors are read from and written to
/// `cache_dir` unless it is empty. `options.progress` covers the whole map.
Eigen::VectorXd target_distance_map(const Signature& source, const GeodesicSolver& solver,
                                    DescriptorOptions options, int samples,
                                    const std::filesystem::path& cache_dir);

/// Bytes the descriptors of a target map hold: all vertices' rows, or the samples'.
double target_map_bytes(int n_vertices, int samples, int signature_samples);

}  // namespace gics::app
