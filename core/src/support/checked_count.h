// SPDX-License-Identifier: MIT
// Overflow-safe arithmetic on counts read from files: a product or sum that would not fit
// saturates at kCountOverflow, which no file size can reach, so a size check refuses it.
#pragma once

#include <limits>

namespace gics::detail {

inline constexpr long long kCountOverflow = std::numeric_limits<long long>::max();

/// a × b for non-negative a and b, or kCountOverflow.
inline long long checked_multiply(long long a, long long b) {
  long long product = 0;
  return __builtin_mul_overflow(a, b, &product) ? kCountOverflow : product;
}

/// a + b for non-negative a and b, or kCountOverflow.
inline long long checked_add(long long a, long long b) {
  long long sum = 0;
  return __builtin_add_overflow(a, b, &sum) ? kCountOverflow : sum;
}

}  // namespace gics::detail
