// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/geodesic.h"

#include "gics/core/support/error.h"
#include "support/parallel_batches.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace gics {
namespace {

/// The progress of solve_many() shared by its workers: the batches' reports and the solves' own
/// polls go to the caller's callback one at a time, with a fraction that never falls; once the
/// callback has returned false, every solve's poll returns false at once.
class SharedProgress {
 public:
  /// How often a running solve passes its fraction on to the callback, at most.
  static constexpr std::chrono::milliseconds kInterval{20};

  SharedProgress(const Progress& progress, std::size_t count)
      : progress_(progress), count_(count) {}

  /// A batch is done: `fraction` of the sources.
  bool report(double fraction) {
    const std::lock_guard lock(mutex_);
    return call(fraction);
  }

  /// A running solve is `fraction` of its way: false once cancelled; the callback is called
  /// (with the sources finished plus this share) when no other thread is in it and kInterval
  /// has passed.
  bool poll(double fraction) {
    if (stopped_.load(std::memory_order_relaxed)) return false;
    const std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || Clock::now() < next_) return true;
    const auto finished = static_cast<double>(finished_.load(std::memory_order_relaxed));
    return call((finished + std::clamp(fraction, 0.0, 1.0)) / static_cast<double>(count_));
  }

  /// A solve has returned its field.
  void finished() { finished_.fetch_add(1, std::memory_order_relaxed); }

 private:
  using Clock = std::chrono::steady_clock;

  bool call(double fraction) {  // mutex_ held
    last_ = std::min(1.0, std::max(last_, fraction));
    next_ = Clock::now() + kInterval;
    if (progress_(last_)) return true;
    stopped_ = true;
    return false;
  }

  const Progress& progress_;
  const std::size_t count_;
  std::mutex mutex_;
  double last_ = 0.0;
  Clock::time_point next_{};
  std::atomic<std::size_t> finished_{0};
  std::atomic<bool> stopped_{false};
};

}  // namespace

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

DistanceField GeodesicSolver::solve(const Source& source, const Progress& progress) const {
  if (!progress) return solve(source);
  if (!progress(0.0)) throw Cancelled();
  DistanceField field = solve(source);
  if (!progress(1.0)) throw Cancelled();
  return field;
}

void GeodesicSolver::solve_many(std::span<const Source> sources, const FieldSink& sink,
                                const SolveManyOptions& options) const {
  std::mutex sink_mutex;
  if (!options.progress) {
    detail::parallel_batches(sources.size(), 1, options.threads, options.progress,
                             [&](std::size_t first, std::size_t) {
                               DistanceField field = solve(sources[first]);
                               const std::lock_guard lock(sink_mutex);
                               sink(first, std::move(field));
                             });
    return;
  }
  SharedProgress shared(options.progress, sources.size());
  const Progress per_solve = [&](double fraction) { return shared.poll(fraction); };
  detail::parallel_batches(
      sources.size(), 1, options.threads, [&](double fraction) { return shared.report(fraction); },
      [&](std::size_t first, std::size_t) {
        DistanceField field = solve(sources[first], per_solve);
        shared.finished();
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
