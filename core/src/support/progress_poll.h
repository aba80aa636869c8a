// SPDX-License-Identifier: MIT
// Polling a Progress from a hot loop: a countdown a step, the callback every 65536 steps.
#pragma once

#include "gics/core/support/progress.h"

namespace gics::detail {

/// Calls a Progress every kPeriod steps of a loop (lines, tokens, binary numbers), which pays
/// one test and decrement a step; the fraction is computed only when the callback is due.
class ProgressPoll {
 public:
  static constexpr unsigned kPeriod = 1u << 16;

  ProgressPoll() = default;
  /// `progress` may be null or empty: then nothing is ever called.
  explicit ProgressPoll(const Progress* progress)
      : progress_(progress != nullptr && *progress ? progress : nullptr) {}

  /// Counts one step; on every kPeriod-th, reports `fraction()` (a callable returning double).
  template <class Fraction>
  void step(Fraction&& fraction) {
    if (progress_ != nullptr && --countdown_ == 0) report(fraction());
  }

  /// Calls the progress with `fraction` now; throws Cancelled when it returns false.
  void report(double fraction) {
    countdown_ = kPeriod;
    if (progress_ != nullptr && !(*progress_)(fraction)) throw Cancelled();
  }

 private:
  const Progress* progress_ = nullptr;
  unsigned countdown_ = kPeriod;
};

}  // namespace gics::detail
