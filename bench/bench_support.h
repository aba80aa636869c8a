// SPDX-License-Identifier: MIT
// Helpers shared by the benchmark programs: wall-clock milliseconds, a per-process table of
// timings for ratio rows, and peak resident memory.
#pragma once

#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <string>

namespace gics::bench {

/// Milliseconds since `start`.
inline double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Runs `work` (which handles `items` sources or right-hand sides) once per benchmark
/// iteration, reports its wall time as the iteration time (use with UseManualTime) and returns
/// the mean milliseconds per item.
template <class Work>
double ms_per_item(benchmark::State& state, std::size_t items, const Work& work) {
  double ms = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    work();
    const double elapsed = ms_since(start);
    state.SetIterationTime(elapsed * 1e-3);
    ms += elapsed / static_cast<double>(items);
  }
  return ms / static_cast<double>(state.iterations());
}

/// ms per source of each method per case, filled by timing rows and read by ratio rows.
inline std::map<std::string, double>& timings() {
  static std::map<std::string, double> t;
  return t;
}

/// Peak resident set size in MiB; the process-wide maximum so far, so run one benchmark per
/// process (--benchmark_filter) to read the peak of that benchmark alone (getrusage's ru_maxrss,
/// KiB on Linux).
inline double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace gics::bench
