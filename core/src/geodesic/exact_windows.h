// SPDX-License-Identifier: MIT
// Window geometry of the exact solver (exact_solver.cpp): where one window of an edge is at least
// as short as another, so that the longer one can be trimmed there (Surazhsky et al. 2005, §3.2).
#pragma once

#include <array>
#include <vector>

namespace gics::detail {

/// A window in the frame of its edge (from-vertex at 0), 40 bytes. A point window (sy > 0): the
/// distance at p ∈ [b0, b1] is sigma + √((p − sx)² + sy²), sy the distance of the pseudo-source
/// from the edge line. A line window (sy < 0; the band of parallel rays that leave a segment
/// source perpendicularly, Bommes & Kobbelt 2007): the distance is sigma + sx·p, sx the cosine
/// of the rays' angle with the edge (|sx| ≤ 1) and −sy its sine (the sign is the kind, so that
/// no flag pads the struct).
struct EdgeWindow {
  double b0 = 0.0, b1 = 0.0, sx = 0.0, sy = 0.0, sigma = 0.0;

  bool line() const { return sy < 0.0; }

  double at(double p) const;
  /// d/dp of at(p).
  double slope(double p) const;
  /// The smallest value on [lo, hi] (both functions are convex).
  double lowest(double lo, double hi) const;
};

/// A closed interval of an edge.
struct Interval {
  double lo = 0.0, hi = 0.0;
};

/// The parts of [lo, hi] (within both windows' intervals) where `s` is at most `w`, written to
/// `out`; returns how many (≤ 2). The two distance functions cross at most twice (the roots of a
/// quadratic, polished by Newton steps on the unsquared difference), and between crossings the
/// sign is read at the midpoint.
int covered_parts(const EdgeWindow& w, const EdgeWindow& s, double lo, double hi,
                  std::array<Interval, 2>& out);

/// Where on the common part of [lo, hi] and both intervals `s` is at most `w` (covered) and
/// where `w` is shorter (the rest), each as ≤ 2 intervals in increasing order.
struct Order {
  std::array<Interval, 2> covered, shorter;
  int n_covered = 0, n_shorter = 0;
};

/// covered_parts and its complement in one root finding.
void compare(const EdgeWindow& w, const EdgeWindow& s, double lo, double hi, Order& order);

/// Removes `cut` from the disjoint intervals `pieces`, splitting one where needed.
void subtract(std::vector<Interval>& pieces, const Interval& cut);

}  // namespace gics::detail
