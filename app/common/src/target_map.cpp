// SPDX-License-Identifier: MIT
#include "gics/app/target_map.h"

#include "gics/app/work_limits.h"

#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/sampled_map.h"
#include "gics/core/support/error.h"

#include <algorithm>

namespace gics::app {

int map_samples_for(const std::string& value, int n_vertices) {
  if (value == "auto") return default_map_samples(n_vertices);
  if (value == "all") return 0;
  int n = 0;
  try {
    size_t used = 0;
    n = std::stoi(value, &used);
    if (used != value.size()) n = -1;
  } catch (const std::exception&) {
    n = -1;
  }
  if (n < 1)
    throw InvalidArgument("--map-samples: expected auto, all or a count >= 1, got '" + value + "'");
  return n < n_vertices ? n : 0;
}

double target_map_bytes(int n_vertices, int samples, int signature_samples) {
  return descriptor_bytes(samples > 0 ? std::min(samples, n_vertices) : n_vertices,
                          signature_samples);
}

Eigen::VectorXd target_distance_map(const Signature& source, const GeodesicSolver& solver,
                                    DescriptorOptions options, int samples,
                                    const std::filesystem::path& cache_dir) {
  if (samples <= 0) {
    const Descriptors d = cache_dir.empty() ? compute_descriptors(solver, {}, options)
                                            : cached_descriptors(solver, options, cache_dir);
    return distance_map(source, d);
  }
  // Descriptors at farthest-point samples (cached), interpolated, the best match refined: the
  // samples' fields are most of the work, the refinement's ~2000 the rest.
  const SampledMapOptions sampled{.samples = samples};
  const Progress progress = options.progress;
  const double split = static_cast<double>(samples) / (samples + sampled.refine_vertices);
  if (progress) options.progress = [&progress, split](double f) { return progress(split * f); };
  const SampledTarget t = cached_sample_target(solver, sampled, options, cache_dir);
  if (progress)
    options.progress = [&progress, split](double f) { return progress(split + (1 - split) * f); };
  return sampled_distance_map(source, t, solver, sampled, options);
}

}  // namespace gics::app
