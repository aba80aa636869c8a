// SPDX-License-Identifier: MIT
// Distances between point sets, for tests that find a curve's counterpart in space.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace gics::test {

/// Mean distance from the points of a to their closest points of b (brute force).
inline double mean_closest(const std::vector<Eigen::Vector3d>& a,
                           const std::vector<Eigen::Vector3d>& b) {
  double sum = 0.0;
  for (const auto& p : a) {
    double best = 1e300;
    for (const auto& q : b) best = std::min(best, (p - q).norm());
    sum += best;
  }
  return sum / static_cast<double>(a.size());
}

}  // namespace gics::test
