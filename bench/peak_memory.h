// SPDX-License-Identifier: MIT
// Peak resident memory of the benchmark process, for the "peak memory" counters. It is the
// process-wide maximum so far: run one benchmark per process (--benchmark_filter) to read
// the peak of that benchmark alone.
#pragma once

#include <sys/resource.h>

namespace gics::bench {

/// Peak resident set size in MiB (getrusage's ru_maxrss, KiB on Linux).
inline double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace gics::bench
