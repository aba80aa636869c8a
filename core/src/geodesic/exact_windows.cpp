// SPDX-License-Identifier: MIT
#include "exact_windows.h"

#include <algorithm>
#include <cmath>

namespace gics::detail {
namespace {

/// w(p) − s(p) and its derivative.
struct Difference {
  const EdgeWindow& w;
  const EdgeWindow& s;

  double value(double p) const { return w.at(p) - s.at(p); }
  double slope(double p) const { return w.slope(p) - s.slope(p); }
  /// Two Newton steps from x, kept only while they improve |value| and stay in [lo, hi].
  double polish(double x, double lo, double hi) const {
    for (int i = 0; i < 2; ++i) {
      const double f = value(x), g = slope(x);
      if (f == 0.0 || g == 0.0) break;
      const double next = x - f / g;
      if (!(next > lo && next < hi) || !(std::abs(value(next)) < std::abs(f))) break;
      x = next;
    }
    return x;
  }
};

/// Roots of a·x² + b·x + c (a may vanish), written to `roots`; returns how many (≤ 2).
int quadratic_roots(double a, double b, double c, std::array<double, 2>& roots) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0.0) return 0;
  if (std::abs(a) <= 1e-14 * scale) {
    if (b == 0.0) return 0;
    roots[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) {
    roots[0] = -b / (2.0 * a);  // a near-tangency: a breakpoint costs nothing
    return 1;
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  roots[0] = q / a;
  if (q == 0.0) return 1;
  roots[1] = c / q;
  return 2;
}

}  // namespace

double EdgeWindow::at(double p) const {
  return line() ? sigma + sx * p : sigma + std::sqrt((p - sx) * (p - sx) + sy * sy);
}

double EdgeWindow::slope(double p) const {
  if (line()) return sx;
  const double r = std::sqrt((p - sx) * (p - sx) + sy * sy);
  return r > 0.0 ? (p - sx) / r : 0.0;
}

double EdgeWindow::lowest(double lo, double hi) const {
  if (line()) return std::min(at(lo), at(hi));
  return at(std::clamp(sx, lo, hi));
}

int covered_parts(const EdgeWindow& w, const EdgeWindow& s, double lo, double hi,
                  std::array<Interval, 2>& out) {
  Order order;
  compare(w, s, lo, hi, order);
  out = order.covered;
  return order.n_covered;
}

void compare(const EdgeWindow& w, const EdgeWindow& s, double lo, double hi, Order& order) {
  order.n_covered = order.n_shorter = 0;
  lo = std::max({lo, w.b0, s.b0});
  hi = std::min({hi, w.b1, s.b1});
  if (!(hi > lo)) return;
  // Appends [x0, x1] to covered (s ≤ w there) or shorter (w < s), merging with a neighbour.
  const auto add = [&](bool covered, double x0, double x1) {
    std::array<Interval, 2>& out = covered ? order.covered : order.shorter;
    int& count = covered ? order.n_covered : order.n_shorter;
    if (count > 0 && out[static_cast<std::size_t>(count) - 1].hi == x0)
      out[static_cast<std::size_t>(count) - 1].hi = x1;
    else
      out[static_cast<std::size_t>(count++)] = {x0, x1};
  };
  // Both functions are convex: their extremes on [lo, hi] settle most pairs without roots.
  const double w_lo = w.at(lo), w_hi = w.at(hi), s_lo = s.at(lo), s_hi = s.at(hi);
  // The smallest value: at an end, or (a point window) at the foot of its source.
  const auto lowest = [&](const EdgeWindow& x, double at_lo, double at_hi) {
    return !x.line() && x.sx > lo && x.sx < hi ? x.at(x.sx) : std::min(at_lo, at_hi);
  };
  const double w_low = lowest(w, w_lo, w_hi), s_low = lowest(s, s_lo, s_hi);
  const double w_high = std::max(w_lo, w_hi), s_high = std::max(s_lo, s_hi);
  if (s_low > w_high) return add(false, lo, hi);
  if (s_high <= w_low) return add(true, lo, hi);
  std::array<double, 2> roots{};
  int n_roots = 0;
  if (!w.line() && !s.line()) {
    // w(p) = s(p) ⇔ √((p−a)² + A) = ds + √((p−a')² + A') with ds = σ' − σ; squaring twice
    // leaves (k1·p + k0)² = 4·ds²·((p − a')² + A').
    const double a = w.sx, A = w.sy * w.sy, a2 = s.sx, A2 = s.sy * s.sy, ds = s.sigma - w.sigma;
    const double k1 = 2.0 * (a2 - a), k0 = a * a - a2 * a2 + A - A2 - ds * ds;
    n_roots = quadratic_roots(k1 * k1 - 4.0 * ds * ds, 2.0 * k1 * k0 + 8.0 * ds * ds * a2,
                              k0 * k0 - 4.0 * ds * ds * (a2 * a2 + A2), roots);
  } else if (w.line() && s.line()) {
    // Two lines cross once, where (σ − σ') + (k − k')·p = 0.
    n_roots = quadratic_roots(0.0, w.sx - s.sx, w.sigma - s.sigma, roots);
  } else {
    // A point window σ + √((p−a)² + A) against a line σ' + k·p: squaring
    // (p−a)² + A = (m + k·p)² with m = σ' − σ gives (1−k²)p² − 2(a + m·k)p + a² + A − m² = 0
    // (roots of the squared equation that are not crossings only add a cut).
    const EdgeWindow& pt = w.line() ? s : w;
    const EdgeWindow& ln = w.line() ? w : s;
    const double a = pt.sx, A = pt.sy * pt.sy, k = ln.sx, m = ln.sigma - pt.sigma;
    n_roots = quadratic_roots(1.0 - k * k, -2.0 * (a + m * k), a * a + A - m * m, roots);
  }
  const Difference diff{w, s};
  std::array<double, 4> cuts{};
  int n = 0;
  cuts[static_cast<std::size_t>(n++)] = lo;
  for (int i = 0; i < n_roots; ++i) {
    const double r = roots[static_cast<std::size_t>(i)];
    if (r > lo && r < hi) cuts[static_cast<std::size_t>(n++)] = diff.polish(r, lo, hi);
  }
  cuts[static_cast<std::size_t>(n++)] = hi;
  if (n == 4 && cuts[1] > cuts[2]) std::swap(cuts[1], cuts[2]);
  for (int i = 0; i + 1 < n; ++i) {
    const double x0 = cuts[static_cast<std::size_t>(i)], x1 = cuts[static_cast<std::size_t>(i) + 1];
    if (x1 > x0) add(!(diff.value(0.5 * (x0 + x1)) < 0.0), x0, x1);
  }
}

void subtract(std::vector<Interval>& pieces, const Interval& cut) {
  const std::size_t n = pieces.size();
  for (std::size_t i = 0; i < n; ++i) {
    Interval& p = pieces[i];
    if (!(cut.hi > p.lo && cut.lo < p.hi)) continue;
    const Interval right{cut.hi, p.hi};
    p.hi = cut.lo;  // may leave p empty; emptied pieces are dropped below
    if (right.hi > right.lo) pieces.push_back(right);
  }
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(),
                              [](const Interval& p) { return !(p.hi > p.lo); }),
               pieces.end());
}

}  // namespace gics::detail
