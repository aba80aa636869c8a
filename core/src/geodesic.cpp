// SPDX-License-Identifier: MIT
#include "gics/core/geodesic.h"

#include "gics/core/error.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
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
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  std::mutex mutex;  // serializes sink and progress
  std::atomic<bool> cancelled{false};
  std::size_t done = 0;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, sources.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (cancelled.load(std::memory_order_relaxed)) return;
            DistanceField field = solve(sources[i]);
            const std::lock_guard lock(mutex);
            sink(i, std::move(field));
            ++done;
            if (options.progress &&
                !options.progress(static_cast<double>(done) / static_cast<double>(sources.size())))
              cancelled = true;
          }
        },
        tbb::simple_partitioner());
  });
  if (cancelled) throw Cancelled();
}

std::vector<DistanceField> GeodesicSolver::solve_many(std::span<const Source> sources,
                                                      const SolveManyOptions& options) const {
  std::vector<DistanceField> fields(sources.size());
  solve_many(
      sources, [&](std::size_t i, DistanceField&& f) { fields[i] = std::move(f); }, options);
  return fields;
}

}  // namespace gics
