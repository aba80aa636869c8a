// SPDX-License-Identifier: MIT
// An on-disk cache of all-vertex point-descriptor rows (any Descriptor: GICS, WKS, HKS, HOG,
// Tevs), so that repeated evaluations and stability studies compute each shape's descriptors
// once. Files live beside the GICS descriptor cache (descriptor_io.h, default_cache_dir()):
// CACHE/<mesh checksum>-<digest of descriptor name, dimensions, method>.npy holds the
// #V × dimensions float32 rows, and a .json sidecar the key and a checksum of the rows, so a
// stale or half-written entry is detected and recomputed.
#pragma once

#include "gics/core/baselines/point_descriptor.h"

#include <filesystem>

namespace gics {

/// Where the rows of `descriptor` on `mesh` computed with geodesic `method` are cached.
std::filesystem::path feature_cache_path(const std::filesystem::path& cache_dir, const Mesh& mesh,
                                         const Descriptor& descriptor, Method method);

/// All-vertex rows of `descriptor` on the solver's mesh (#V × dimensions()), read from
/// `cache_dir` when a matching entry is there, else computed with `solver` and saved there.
/// An empty `cache_dir` disables the cache; an unwritable one is not an error. An entry that
/// fails validation in any way is recomputed and replaced, as in cached_descriptors(), and
/// the temporaries of killed writers are removed from `cache_dir` first. `cached`, when
/// given, tells whether the rows came from the cache. Throws as Descriptor::compute().
FeatureMatrix cached_features(const Descriptor& descriptor, const GeodesicSolver& solver,
                              const std::filesystem::path& cache_dir, int threads = 0,
                              const Progress& progress = {}, bool* cached = nullptr);

}  // namespace gics
