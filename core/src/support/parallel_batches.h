// SPDX-License-Identifier: MIT
// The one loop behind every batched computation: consecutive batches of work on a pool of
// workers, with progress reported after each batch and cancellation between batches.
#pragma once

#include "gics/core/support/progress.h"

#include <cstddef>
#include <functional>

namespace gics::detail {

/// The workers to use for `threads` (0 = one per core): at most one per core. TBB's market never
/// runs more workers than that anyway (an arena asking for more prints "TBB Warning: The number
/// of workers is currently limited"), and a huge task arena crashes TBB (`-j 70000` segfaulted).
int worker_count(int threads);

/// Calls work(first, last) for the batches [0, batch), [batch, 2 batch), ... of [0, count) on
/// `threads` workers (0 = one per core); each batch runs on one thread. After each batch the
/// fraction done goes to `progress` (calls serialized); once it returns false no further batch
/// starts and Cancelled is thrown when the running ones are done; `threads` goes through
/// worker_count(). Exceptions from `work` propagate.
void parallel_batches(std::size_t count, std::size_t batch, int threads, const Progress& progress,
                      const std::function<void(std::size_t first, std::size_t last)>& work);

}  // namespace gics::detail
