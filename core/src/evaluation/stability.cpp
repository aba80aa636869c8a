// SPDX-License-Identifier: MIT
#include "gics/core/evaluation/stability.h"

#include "gics/core/support/error.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <string>

namespace gics {

double distance_bound(const Descriptor& descriptor) {
  const std::string name = descriptor.name();
  if (name.starts_with("gics")) return std::max(1, descriptor.dimensions() - 1);
  if (name == "wks" || name == "tevs") return std::max(1, descriptor.dimensions());
  return 1.0;  // hog (χ² ≤ 1), hks (unbounded L2), anything else
}

StabilityResult stability(const Descriptor& descriptor, const FeatureMatrix& low_rows,
                          const FeatureMatrix& high_rows, std::span<const int> counterpart) {
  const auto n = static_cast<Eigen::Index>(counterpart.size());
  if (low_rows.rows() != n || high_rows.rows() != n)
    throw InvalidArgument("stability: need one low-res and one high-res row per low-res vertex");
  if (low_rows.cols() != descriptor.dimensions() || high_rows.cols() != descriptor.dimensions())
    throw InvalidArgument("stability: rows do not have the descriptor's dimensions");
  StabilityResult r;
  r.counterpart.assign(counterpart.begin(), counterpart.end());
  r.bound = distance_bound(descriptor);
  r.distance.resize(n);
  const auto dims = static_cast<size_t>(descriptor.dimensions());
  tbb::parallel_for(Eigen::Index{0}, n, [&](Eigen::Index k) {
    r.distance[k] = descriptor.distance(std::span<const float>(low_rows.row(k).data(), dims),
                                        std::span<const float>(high_rows.row(k).data(), dims));
  });
  r.normalized = r.distance / r.bound;
  if (n > 0) {
    r.mean = r.normalized.mean();
    r.max = r.normalized.maxCoeff();
  }
  return r;
}

StabilityResult stability(const Descriptor& descriptor, const GeodesicSolver& high,
                          const GeodesicSolver& low, std::span<const int> counterpart,
                          const StabilityOptions& options) {
  if (static_cast<int>(counterpart.size()) != low.mesh().n_vertices())
    throw InvalidArgument("stability: the vertex map has " + std::to_string(counterpart.size()) +
                          " entries for a low-res mesh of " +
                          std::to_string(low.mesh().n_vertices()) + " vertices");
  for (const int id : counterpart)
    if (id < 0 || id >= high.mesh().n_vertices())
      throw InvalidArgument("stability: high-res vertex " + std::to_string(id) +
                            " out of range (mesh has " + std::to_string(high.mesh().n_vertices()) +
                            " vertices)");
  const auto part = [&](double from, double to) -> Progress {
    if (!options.progress) return {};
    return [=, &options](double f) { return options.progress(from + (to - from) * f); };
  };
  const FeatureMatrix low_rows = descriptor.compute(
      low.mesh(), {}, {.solver = &low, .threads = options.threads, .progress = part(0.0, 0.5)});
  const FeatureMatrix high_rows =
      descriptor.compute(high.mesh(), counterpart,
                         {.solver = &high, .threads = options.threads, .progress = part(0.5, 1.0)});
  return stability(descriptor, low_rows, high_rows, counterpart);
}

}  // namespace gics
