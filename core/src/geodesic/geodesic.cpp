// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/geodesic.h"

#include "gics/core/support/error.h"
#include "support/parallel_batches.h"

#include <mutex>
#include <string>

namespace gics {

std::string_view to_string(Method method) {
  switch (method) {
    case Method::exact:
      return "exact";
    case Method::heat:
      return "heat";
    case Method::fmm:
      return "fmm";
    case Method::dijkstra:
      return "dijkstra";
  }
  return "unknown";
}

Method parse_method(std::string_view name) {
  for (const Method m : {Method::exact, Method::heat, Method::fmm, Method::dijkstra})
    if (name == to_string(m)) return m;
  throw InvalidArgument("unknown geodesic method '" + std::string(name) +
                        "' (expected exact, heat, fmm or dijkstra)");
}

void GeodesicSolver::solve_many(std::span<const Source> sources, const FieldSink& sink,
                                const SolveManyOptions& options) const {
  std::mutex sink_mutex;
  detail::parallel_batches(sources.size(), 1, options.threads, options.progress,
                           [&](std::size_t first, std::size_t) {
                             DistanceField field = solve(sources[first]);
                             const std::lock_guard lock(sink_mutex);
                             sink(first, std::move(field));
                           });
}

std::vector<DistanceField> GeodesicSolver::solve_many(std::span<const Source> sources,
                                                      const SolveManyOptions& options) const {
  std::vector<DistanceField> fields(sources.size());
  solve_many(
      sources, [&](std::size_t i, DistanceField&& f) { fields[i] = std::move(f); }, options);
  return fields;
}

}  // namespace gics
