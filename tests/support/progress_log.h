// SPDX-License-Identifier: MIT
// A Progress that records what it is called with, for the tests of cancellable work.
#pragma once

#include "gics/core/support/progress.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace gics::test {

/// Every fraction a Progress was called with; `stop_at(n)` returns false from call n on.
struct ProgressLog {
  std::vector<double> fractions;
  Progress accept() {
    return [this](double f) {
      fractions.push_back(f);
      return true;
    };
  }
  Progress stop_at(std::size_t n) {
    return [this, n](double f) {
      fractions.push_back(f);
      return fractions.size() < n;
    };
  }
};

/// 0 first, 1 last, non-decreasing and at most 1 in between; at least `min_calls` calls.
inline void expect_rising_to_one(const std::vector<double>& f, std::size_t min_calls = 2) {
  ASSERT_GE(f.size(), min_calls);
  EXPECT_EQ(f.front(), 0.0);
  EXPECT_EQ(f.back(), 1.0);
  for (std::size_t i = 1; i < f.size(); ++i) {
    EXPECT_GE(f[i], f[i - 1]) << "call " << i;
    EXPECT_LE(f[i], 1.0) << "call " << i;
  }
}

}  // namespace gics::test
