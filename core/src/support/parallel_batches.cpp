// SPDX-License-Identifier: MIT
#include "parallel_batches.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <mutex>

namespace gics::detail {

int worker_count(int threads) {
  const int cores = std::max(1, tbb::info::default_concurrency());
  return threads > 0 ? std::min(threads, cores) : cores;
}

void parallel_batches(std::size_t count, std::size_t batch, int threads, const Progress& progress,
                      const std::function<void(std::size_t first, std::size_t last)>& work) {
  batch = std::max<std::size_t>(1, batch);
  const std::size_t n_batches = (count + batch - 1) / batch;
  std::mutex progress_mutex;
  std::atomic<bool> cancelled{false};
  std::size_t done = 0;
  tbb::task_arena arena(worker_count(threads));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n_batches, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t b = range.begin(); b != range.end(); ++b) {
            if (cancelled.load(std::memory_order_relaxed)) return;
            const std::size_t first = b * batch, last = std::min(count, first + batch);
            work(first, last);
            const std::lock_guard lock(progress_mutex);
            done += last - first;
            if (progress && !progress(static_cast<double>(done) / static_cast<double>(count)))
              cancelled = true;
          }
        },
        tbb::simple_partitioner());
  });
  if (cancelled) throw Cancelled();
}

}  // namespace gics::detail
