// SPDX-License-Identifier: MIT
// ExactField::level_set_lengths: the length of the exact level sets {d = r}, face by face in
// closed form, from the candidates ExactField::distance_at takes the minimum of.
#include "exact_layout.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace gics {
namespace {

using Vec = Eigen::Vector2d;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// A full turn in pseudo-angles (pseudo_angle).
constexpr double kTurn = 4.0;
/// How far (relative to the face's longest edge) a point may lie outside a window's wedge or
/// band, or outside the face, and still count as inside: distance_at's slack.
constexpr double kSlack = 1e-12;
/// Values within kTie·(r + the face's longest edge) of r count as equal to it: far above the
/// rounding of two unfoldings of one pseudo-source (~1e-15 of that), far below any real gap.
constexpr double kTie = 1e-12;
/// Cuts are kept where they lie within kMargin·(r + longest edge) of the parts of the face their
/// candidates see: far above rounding, and an extra cut costs nothing.
constexpr double kMargin = 1e-9;

Vec perp(const Vec& v) {
  return {-v.y(), v.x()};
}

/// The half-plane n·X ≥ c, n a unit vector.
struct HalfPlane {
  Vec n = Vec::Zero();
  double c = 0.0;
  double side(const Vec& x) const { return n.dot(x) - c; }
};

/// A side of the part of the face a candidate sees: the half-plane, and, on its line, the ray
/// from `origin` along which the candidate's value grows at unit rate from `value` (a window's
/// wedge side or band side). `ray` is false for a side along which the value is constant.
struct Bound {
  HalfPlane half;
  Vec origin = Vec::Zero(), direction = Vec::Zero();
  double value = 0.0;
  bool ray = false;
};

/// The side through p along the unit `direction` that holds `inside`, its value at p.
Bound bound(const Vec& p, const Vec& direction, const Vec& inside, double value, bool ray) {
  Vec n = perp(direction);
  if (n.dot(inside - p) < 0.0) n = -n;
  return {{n, n.dot(p)}, p, direction, value, ray};
}

/// An axis-aligned box.
struct Box {
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  void add(const Vec& p) {
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  }
  // Without short cuts: the four comparisons are cheaper than their branches.
  bool holds(const Vec& p) const {
    return (p.x() >= x0) & (p.x() <= x1) & (p.y() >= y0) & (p.y() <= y1);
  }
  bool meets(const Box& o, double m) const {
    return (o.x0 <= x1 + m) & (x0 <= o.x1 + m) & (o.y0 <= y1 + m) & (y0 <= o.y1 + m);
  }
};

/// One of the ways distance_at reaches the points of a face, in the frame of the face's first
/// halfedge. A point candidate is worth σ + |X − p| (its level curves are circles about p), a
/// line candidate σ + p·X for a unit p (straight level lines). It counts where all of its
/// bounds hold: a window's wedge or band, a source segment's half strip.
struct Candidate {
  bool line = false;
  Vec p = Vec::Zero();
  double sigma = 0.0;
  int n_bounds = 0;
  std::array<HalfPlane, 3> sides{};  ///< the half-planes of its bounds
  std::array<Bound, 3> bounds{};
  double lo = kInf, hi = -kInf;  ///< the least and largest value on the part of the face it sees
  Box box;                       ///< around that part

  double value(const Vec& x) const { return line ? sigma + p.dot(x) : sigma + (x - p).norm(); }
  bool sees(const Vec& x, double slack) const {
    for (int i = 0; i < n_bounds; ++i)
      if (!(sides[static_cast<std::size_t>(i)].side(x) >= -slack)) return false;
    return true;
  }
};

/// The corners of `in` (n of them, convex, counter-clockwise) clipped to {side ≥ −slack},
/// written to `out` (Sutherland–Hodgman); returns how many (≤ n + 1).
int clip(const std::array<Vec, 6>& in, int n, const HalfPlane& h, double slack,
         std::array<Vec, 6>& out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Vec& a = in[static_cast<std::size_t>(i)];
    const Vec& b = in[static_cast<std::size_t>(i + 1 < n ? i + 1 : 0)];
    const double sa = h.side(a) + slack, sb = h.side(b) + slack;
    if (sa >= 0.0 && m < 6) out[static_cast<std::size_t>(m++)] = a;
    if ((sa >= 0.0) != (sb >= 0.0) && m < 6)
      out[static_cast<std::size_t>(m++)] = a + (sa / (sa - sb)) * (b - a);
  }
  return m;
}

/// The pseudo-angle of a non-zero vector: in [0, 4), increasing with its angle, 0, 1, 2, 3 on
/// the axes and 2 more for the opposite vector (so a difference above 2 is more than a half
/// turn). It orders the cuts of a circle without trigonometry.
double pseudo_angle(const Vec& v) {
  const double x = v.x(), y = v.y();
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

/// The level curve of a candidate at r: a circle of radius rho about `centre`, or a line through
/// `centre` along the unit `along`.
struct Curve {
  bool line = false;
  Vec centre = Vec::Zero(), along = Vec::Zero();
  double rho = 0.0;

  /// Where it meets the line n·X = h (n unit); returns how many points (≤ 2).
  int meet_line(const Vec& n, double h, std::array<Vec, 2>& points) const {
    if (line) {
      const double across = n.dot(along);
      if (across == 0.0) return 0;
      points[0] = centre + ((h - n.dot(centre)) / across) * along;
      return 1;
    }
    const double s = n.dot(centre) - h;  // signed distance of the centre
    if (!(std::abs(s) < rho)) return 0;
    const double w = std::sqrt((rho - std::abs(s)) * (rho + std::abs(s)));
    const Vec foot = centre - s * n, t = perp(n);
    points[0] = foot + w * t;
    points[1] = foot - w * t;
    return 2;
  }

  /// Where it meets the circle of radius rho_k about k.
  int meet_circle(const Vec& k, double rho_k, std::array<Vec, 2>& points) const {
    if (line) {
      const Vec to = k - centre;
      const double off = to.dot(perp(along)), tk = to.dot(along);
      if (!(std::abs(off) < rho_k)) return 0;
      const double w = std::sqrt((rho_k - std::abs(off)) * (rho_k + std::abs(off)));
      points[0] = centre + (tk - w) * along;
      points[1] = centre + (tk + w) * along;
      return 2;
    }
    const Vec between = k - centre;
    const double d2 = between.squaredNorm(), sum = rho + rho_k, gap = rho - rho_k;
    if (!(d2 < sum * sum) || !(d2 > gap * gap)) return 0;
    const double d = std::sqrt(d2);
    const double x = (rho * rho - rho_k * rho_k + d2) / (2.0 * d);
    const double y = std::sqrt(std::max(0.0, (rho - x) * (rho + x)));
    const Vec u = between / d;
    points[0] = centre + x * u + y * perp(u);
    points[1] = centre + x * u - y * perp(u);
    return 2;
  }

  /// Where it meets another level curve.
  int meet(const Curve& other, std::array<Vec, 2>& points) const {
    return other.line ? meet_line(perp(other.along), perp(other.along).dot(other.centre), points)
                      : meet_circle(other.centre, other.rho, points);
  }
};

/// The candidates of one face and the lengths of their level curves.
class FaceLevels {
 public:
  /// Collects the candidates of face f that are below `top` somewhere (the largest radius
  /// asked); false when no value in the face is finite.
  bool build(const detail::ExactFieldData& data, int f, double top) {
    const detail::ExactLayout& layout = *data.layout;
    candidates_.clear();
    const int h0 = layout.face_halfedge[static_cast<std::size_t>(f)];
    const detail::Halfedge& e0 = layout.he(h0);
    corner_ = {Vec(0.0, 0.0), Vec(e0.length, 0.0), Vec(e0.cx, e0.cy)};
    scale_ = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec &a = corner_[k], &b = corner_[(k + 1) % 3];
      edge_[k] = bound(a, (b - a).normalized(), corner_[(k + 2) % 3], 0.0, false).half;
      scale_ = std::max(scale_, (b - a).norm());
    }
    slack_ = kSlack * scale_;
    // The corners: paths through each of them, d(v) + |x − v|. They bound the distance from
    // above everywhere; as candidates only those of pseudo-sources and of the source can be
    // below the windows (a path through any other vertex is longer than one beside it, by more
    // than rounding: ExactSolver's kAngleSlack), except where windows stop at max_radius.
    const bool everywhere = std::isfinite(layout.options.max_radius);
    hi_ = kInf;
    for (int g = h0, k = 0; k < 3; ++k, g = layout.he(g).next) {
      const detail::Halfedge& e = layout.he(g);
      const double d = data.vertex_distance[e.from];
      if (!std::isfinite(d)) continue;
      hi_ = std::min(hi_, d + std::max(e.length, layout.he(e.prev).length));
      if (d <= top && (everywhere || d == 0.0 || layout.pseudo[static_cast<std::size_t>(e.from)]))
        add(false, corner_[static_cast<std::size_t>(k)], d, {});
    }
    if (!std::isfinite(hi_)) return false;
    // Source pieces inside the face: two half circles and two straight sides of a stadium.
    const auto range = std::equal_range(
        data.pieces.begin(), data.pieces.end(), detail::FacePiece{f, {}, {}},
        [](const detail::FacePiece& l, const detail::FacePiece& r) { return l.face < r.face; });
    for (auto it = range.first; it != range.second; ++it) {
      const Vec a = detail::in_frame(e0, 0, it->a), b = detail::in_frame(e0, 0, it->b);
      add(false, a, 0.0, {});
      if (!((b - a).squaredNorm() > 0.0)) continue;
      add(false, b, 0.0, {});
      const Vec t = (b - a).normalized();
      for (const double sign : {1.0, -1.0}) {
        const Vec u = sign * perp(t);
        add(true, u, -u.dot(a),
            {bound(a, u, b, 0.0, true), bound(b, u, a, 0.0, true), bound(a, t, a + u, 0.0, false)});
      }
    }
    // The windows entering across each edge, moved from the edge's frame into the face's.
    for (int g = h0, k = 0; k < 3; ++k, g = layout.he(g).next) {
      const detail::Halfedge& e = layout.he(g);
      const Vec origin = corner_[static_cast<std::size_t>(k)];
      const Vec along = (corner_[static_cast<std::size_t>((k + 1) % 3)] - origin) / e.length;
      const Vec up = perp(along);
      const auto first = static_cast<std::size_t>(data.window_offsets[static_cast<std::size_t>(g)]);
      const auto last =
          static_cast<std::size_t>(data.window_offsets[static_cast<std::size_t>(g) + 1]);
      for (std::size_t i = first; i < last; ++i) {
        const detail::FieldWindow& w = data.windows[i];
        const Vec q0 = origin + w.b0 * along, q1 = origin + w.b1 * along;
        if (w.line) {
          const Vec u = w.sx * along + w.sy * up;
          const double sigma = w.sigma - u.dot(origin);
          if (sigma + std::min(u.dot(q0), u.dot(q1)) > top) continue;  // its least value
          add(true, u, sigma,
              {bound(q0, u, q0 + along, sigma + u.dot(q0), true),
               bound(q1, u, q1 - along, sigma + u.dot(q1), true)});
        } else {
          const Vec s = origin + w.sx * along + w.sy * up;
          // Both sides of the wedge, unless the source lies on the edge (a ray along it).
          if (!((q0 - s).squaredNorm() > 0.0) || !((q1 - s).squaredNorm() > 0.0)) {
            if (w.sigma <= top) add(false, s, w.sigma, {});
            continue;
          }
          const double foot = std::clamp((s - q0).dot(along), 0.0, w.b1 - w.b0);
          const double nearest = (q0 + foot * along - s).norm();
          if (w.sigma + nearest > top) continue;
          add(false, s, w.sigma,
              {bound(s, (q0 - s).normalized(), q0 + along, w.sigma, true),
               bound(s, (q1 - s).normalized(), q1 - along, w.sigma, true)},
              nearest);
        }
      }
    }
    lo_ = kInf;
    for (const Candidate& c : candidates_) lo_ = std::min(lo_, c.lo);
    return true;
  }

  /// The range of the distance over the face: every level set inside it lies in [lo, hi].
  double lo() const { return lo_; }
  double hi() const { return hi_; }

  /// The length of the level set {d = r} inside the face.
  double length(double r) {
    const double tie = kTie * (r + scale_), margin = kMargin * (r + scale_);
    blockers_.clear();
    n_levels_ = 0;
    for (int i = 0; i < static_cast<int>(candidates_.size()); ++i) {
      const Candidate& c = candidates_[static_cast<std::size_t>(i)];
      if (c.lo > r + tie) continue;  // above r wherever it counts: neither level nor lower
      blockers_.push_back(threshold(i, r, tie));
      if (c.hi >= r - tie) add_level(i, r, margin);  // otherwise below r: it only blocks
    }
    for (int s = 0; s < n_levels_; ++s) {
      Level& level = levels_[static_cast<std::size_t>(s)];
      visible_pieces(level, margin);
    }
    // Where two level curves cross, both inside the parts they see. The points are computed
    // once for both curves, so that both cut where rounding puts the crossing. And where one
    // curve ends on a side of the part its candidate sees, if that end lies on the other curve
    // (within 4 ties): there the first candidate starts or stops blocking at the value r.
    // (Where a side crosses a curve at any other value, the distance is below r on both sides
    // of it, or the side's candidate is above r on both: no change.) Both happen only where
    // the visible pieces of the two curves meet, so only for pairs whose boxes meet.
    std::array<Vec, 2> points;
    for (int s = 0; s < n_levels_; ++s) {
      Level& a = levels_[static_cast<std::size_t>(s)];
      if (a.visible.empty()) continue;
      const Candidate& ca = candidates_[static_cast<std::size_t>(a.candidate)];
      for (int t = s + 1; t < n_levels_; ++t) {
        Level& b = levels_[static_cast<std::size_t>(t)];
        if (b.visible.empty() || !a.box.meets(b.box, margin)) continue;
        const Candidate& cb = candidates_[static_cast<std::size_t>(b.candidate)];
        const int n = a.curve.meet(b.curve, points);
        for (int i = 0; i < n; ++i) {
          const Vec& x = points[static_cast<std::size_t>(i)];
          if (!in_face(x, margin) || !ca.sees(x, margin) || !cb.sees(x, margin)) continue;
          a.cut(x);
          b.cut(x);
        }
        cut_at_ends(a, ca, b, r, tie);
        cut_at_ends(b, cb, a, r, tie);
      }
    }
    double total = 0.0;
    for (int s = 0; s < n_levels_; ++s) total += pieces(s);
    return total;
  }

 private:
  /// A cut of a level curve: its offset from the centre, and its pseudo-angle (a circle) or
  /// abscissa (a line), `at`, which orders the cuts.
  struct Cut {
    double at = 0.0;
    Vec offset = Vec::Zero();
    int edge = -1;  ///< the face's edge it crosses, if any
    bool operator<(const Cut& other) const { return at < other.at; }
  };

  /// A piece of a level curve: from cut `from` to cut `to`, `span` further on (in `at`).
  struct Piece {
    Cut from, to;
    double span = 0.0;
  };

  /// What blocks() needs of a candidate at r: it blocks where it sees x and its value is at or
  /// below `at_most` (it comes first among equals) or below `below`; for a point candidate the
  /// bounds are on the squared distance from its centre (negative: never).
  struct Blocker {
    const Candidate* candidate = nullptr;
    int index = -1;
    double at_most = 0.0, below = 0.0;
    Box box;  ///< around where it can block: the part of the face it sees, within its disk

    bool blocks(int c, const Vec& x, double slack) const {
      if (!box.holds(x) || !candidate->sees(x, slack)) return false;
      const double v = candidate->line ? candidate->p.dot(x) : (x - candidate->p).squaredNorm();
      return index < c ? v <= at_most : v < below;
    }
  };

  /// A candidate's level curve at the radius of the call to length(): its ends on the sides of
  /// the part of the face the candidate sees, the pieces inside that part and their bounding
  /// box, and the cuts of those pieces by the other levels.
  struct Level {
    int candidate = -1;
    Curve curve;
    int n_ends = 0;
    std::array<Vec, 3> ends;
    std::vector<Piece> visible;
    Box box;
    std::vector<Cut> cuts;

    void cut(const Vec& x, int edge = -1) {
      const Vec off = x - curve.centre;
      cuts.push_back({curve.line ? off.dot(curve.along) : pseudo_angle(off), off, edge});
    }
  };

  /// Cuts level a (of candidate ca) where an end of level b lies on it, within 4 ties.
  static void cut_at_ends(Level& a, const Candidate& ca, const Level& b, double r, double tie) {
    for (int i = 0; i < b.n_ends; ++i) {
      const Vec& x = b.ends[static_cast<std::size_t>(i)];
      const bool on =
          a.curve.line ? std::abs(ca.value(x) - r) <= 4.0 * tie
                       : std::abs((x - a.curve.centre).squaredNorm() - a.curve.rho * a.curve.rho) <=
                             8.0 * tie * (a.curve.rho + 2.0 * tie);
      if (on) a.cut(x);
    }
  }

  Blocker threshold(int i, double r, double tie) const {
    const Candidate& c = candidates_[static_cast<std::size_t>(i)];
    Blocker b{&c, i, 0.0, 0.0, c.box};
    b.box.x0 -= slack_, b.box.y0 -= slack_, b.box.x1 += slack_, b.box.y1 += slack_;
    const double most = r + tie - c.sigma, below = r - tie - c.sigma;
    if (c.line) {
      b.at_most = most, b.below = below;
    } else {
      b.at_most = most >= 0.0 ? most * most : -1.0;
      b.below = below > 0.0 ? below * below : -1.0;
      b.box.x0 = std::max(b.box.x0, c.p.x() - most), b.box.x1 = std::min(b.box.x1, c.p.x() + most);
      b.box.y0 = std::max(b.box.y0, c.p.y() - most), b.box.y1 = std::min(b.box.y1, c.p.y() + most);
    }
    return b;
  }

  void add(bool line, const Vec& p, double sigma, std::initializer_list<Bound> bounds,
           double nearest = 0.0) {
    Candidate& c = candidates_.emplace_back();
    c.line = line;
    c.p = p;
    c.sigma = sigma;
    std::array<std::array<Vec, 6>, 2> poly;  // the face clipped by the bounds, in turn
    std::copy(corner_.begin(), corner_.end(), poly[0].begin());
    int n = 3;
    std::size_t now = 0;
    for (const Bound& b : bounds) {
      c.sides[static_cast<std::size_t>(c.n_bounds)] = b.half;
      c.bounds[static_cast<std::size_t>(c.n_bounds++)] = b;
      n = clip(poly[now], n, b.half, slack_, poly[1 - now]);
      now = 1 - now;
    }
    if (n == 0) {
      candidates_.pop_back();
      return;
    }
    double far = 0.0;
    for (int i = 0; i < n; ++i) {
      const Vec& v = poly[now][static_cast<std::size_t>(i)];
      c.box.add(v);
      if (line) {
        c.lo = std::min(c.lo, c.value(v));
        c.hi = std::max(c.hi, c.value(v));
      } else {
        far = std::max(far, (v - p).squaredNorm());
      }
    }
    // A circle's nearest point may lie inside the polygon: a corner or a source point is in
    // the face; a window is nearest on its interval [q0, q1] of the edge, where its rays enter.
    if (!line) c.lo = sigma + nearest, c.hi = sigma + std::sqrt(far);
  }

  /// Adds candidate i's level curve at r with its ends; false when it has none (σ ≥ r).
  bool add_level(int i, double r, double margin) {
    const Candidate& c = candidates_[static_cast<std::size_t>(i)];
    Curve curve;
    curve.line = c.line;
    if (c.line) {
      curve.centre = (r - c.sigma) * c.p;
      curve.along = perp(c.p);
    } else {
      curve.centre = c.p;
      curve.rho = r - c.sigma;
      if (!(curve.rho > 0.0)) return false;
    }
    if (levels_.size() <= static_cast<std::size_t>(n_levels_)) levels_.emplace_back();
    Level& level = levels_[static_cast<std::size_t>(n_levels_++)];
    level.candidate = i;
    level.curve = curve;
    level.n_ends = 0;
    for (int b = 0; b < c.n_bounds; ++b) {
      const Bound& side = c.bounds[static_cast<std::size_t>(b)];
      if (!side.ray || !(r >= side.value)) continue;
      const Vec x = side.origin + (r - side.value) * side.direction;
      if (in_face(x, margin) && c.sees(x, margin))
        level.ends[static_cast<std::size_t>(level.n_ends++)] = x;
    }
    return true;
  }

  /// The pieces of the level's curve inside the part of the face its candidate sees: cut
  /// where the curve crosses the face's edges and at its ends, kept where their midpoints lie
  /// inside. Leaves the level's cuts empty for the other levels' cuts.
  void visible_pieces(Level& level, double margin) {
    const Candidate& c = candidates_[static_cast<std::size_t>(level.candidate)];
    const Curve& curve = level.curve;
    std::vector<Cut>& cuts = level.cuts;
    cuts.clear();
    level.visible.clear();
    level.box = Box{};
    std::array<Vec, 2> points;
    for (int k = 0; k < 3; ++k) {
      const HalfPlane& e = edge_[static_cast<std::size_t>(k)];
      const int n = curve.meet_line(e.n, e.c, points);
      for (int i = 0; i < n; ++i) {
        const Vec& x = points[static_cast<std::size_t>(i)];
        if (in_face(x, margin) && c.sees(x, margin)) level.cut(x, k);
      }
    }
    for (int i = 0; i < level.n_ends; ++i) level.cut(level.ends[static_cast<std::size_t>(i)]);
    std::sort(cuts.begin(), cuts.end());
    const auto keep = [&](const Cut& from, const Cut& to, double span) {
      if (!(span > 0.0)) return;
      const Vec mid = halfway(curve, from, to, span);
      int skip = -1;  // the edge whose side is settled without the midpoint
      if (!curve.line && from.edge >= 0 && from.edge == to.edge && &from != &to &&
          std::abs(edge_[static_cast<std::size_t>(from.edge)].side(mid)) <= margin) {
        // An arc between two crossings of one edge that hugs it: near a tangency, where its
        // midpoint is within rounding of the edge and cannot tell the sides (both faces of
        // the edge would count it). The centre can: the short arc between the crossings lies
        // beyond the edge from the centre, the long one on its side.
        const bool beyond = span < 0.5 * kTurn;
        const HalfPlane& e = edge_[static_cast<std::size_t>(from.edge)];
        if (beyond == (e.side(curve.centre) >= 0.0)) return;
        skip = from.edge;
      }
      for (int k = 0; k < 3; ++k)
        if (k != skip && !(edge_[static_cast<std::size_t>(k)].side(mid) >= -slack_)) return;
      if (!c.sees(mid, slack_)) return;
      level.visible.push_back({from, to, span});
      level.box.add(curve.centre + from.offset);
      level.box.add(curve.centre + to.offset);
      if (curve.line) return;
      // The extreme points of the circle that the arc passes, at angles 0, π/2, π, −π/2.
      static constexpr std::array<double, 4> kX{1.0, 0.0, -1.0, 0.0}, kY{0.0, 1.0, 0.0, -1.0};
      for (std::size_t q = 0; q < 4; ++q) {
        double turn = static_cast<double>(q) - from.at;  // the axes' pseudo-angles: 0, 1, 2, 3
        if (turn < 0.0) turn += kTurn;
        if (turn < span) level.box.add(curve.centre + curve.rho * Vec(kX[q], kY[q]));
      }
    };
    if (curve.line) {
      for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
        keep(cuts[i], cuts[i + 1], cuts[i + 1].at - cuts[i].at);
    } else if (cuts.empty()) {
      const Cut start{0.0, Vec(curve.rho, 0.0)};
      keep(start, start, kTurn);
    } else {
      for (std::size_t i = 0; i < cuts.size(); ++i) {
        const Cut& to = cuts[(i + 1) % cuts.size()];
        keep(cuts[i], to, i + 1 < cuts.size() ? to.at - cuts[i].at : to.at + kTurn - cuts[i].at);
      }
    }
    cuts.clear();
  }

  /// The point of the curve halfway from cut `from` to cut `to`, `span` further on.
  static Vec halfway(const Curve& curve, const Cut& from, const Cut& to, double span) {
    if (curve.line) return curve.centre + (from.at + 0.5 * span) * curve.along;
    // The bisector of the two offsets (both of length rho, to rounding), turned around beyond
    // a half turn; a quarter turn on from `from` near a half turn, where it is ill-conditioned.
    Vec mid = (from.offset + to.offset) / curve.rho;
    if (!(mid.squaredNorm() > 1e-4))
      mid = perp(from.offset);
    else if (span > 0.5 * kTurn)
      mid = -mid;
    return curve.centre + curve.rho * mid.normalized();
  }

  /// The length of the curve from cut `from` to cut `to`, `span` further on.
  static double length_between(const Curve& curve, const Cut& from, const Cut& to, double span) {
    if (curve.line) return span;
    if (span >= kTurn) return kTwoPi * curve.rho;
    // The angle from `from` to `to`, counter-clockwise: below a half turn where the span is
    // (the pseudo-angle keeps half turns), rounding notwithstanding.
    const Vec &a = from.offset, &b = to.offset;
    double angle = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    if (span < 0.5 * kTurn) {
      if (angle < 0.0) angle = angle < -0.5 * std::numbers::pi ? angle + kTwoPi : 0.0;
    } else if (angle < 0.5 * std::numbers::pi) {
      angle += kTwoPi;
    }
    return curve.rho * std::min(angle, kTwoPi);
  }

  bool in_face(const Vec& x, double slack) const {
    for (const HalfPlane& e : edge_)
      if (!(e.side(x) >= -slack)) return false;
    return true;
  }

  /// The length of the parts of level s's visible pieces, between consecutive cuts, whose
  /// midpoints are on the level set: below no other candidate (the lower-numbered of equal
  /// ones counts it).
  double pieces(int s) {
    Level& level = levels_[static_cast<std::size_t>(s)];
    if (level.visible.empty()) return 0.0;
    const auto counts = [&](const Vec& x) {
      for (const Blocker& b : blockers_)
        if (b.index != level.candidate && b.blocks(level.candidate, x, slack_)) return false;
      return true;
    };
    const Curve& curve = level.curve;
    double total = 0.0;
    for (const Piece& piece : level.visible) {
      // The cuts inside the piece, measured from its start.
      inner_.clear();
      for (const Cut& cut : level.cuts) {
        double at = cut.at - piece.from.at;
        if (!curve.line && at < 0.0) at += kTurn;
        if (at > 0.0 && at < piece.span) inner_.push_back({at, cut.offset});
      }
      std::sort(inner_.begin(), inner_.end());
      inner_.push_back({piece.span, piece.to.offset});
      Cut start{0.0, piece.from.offset};
      for (const Cut& end : inner_) {
        const double span = end.at - start.at;
        if (span > 0.0) {
          const Cut from{piece.from.at + start.at, start.offset};
          if (counts(halfway(curve, from, end, span)))
            total += length_between(curve, from, end, span);
        }
        start = end;
      }
    }
    return total;
  }

  std::vector<Candidate> candidates_;
  std::array<Vec, 3> corner_;
  std::array<HalfPlane, 3> edge_;
  double scale_ = 0.0, slack_ = 0.0, lo_ = kInf, hi_ = kInf;
  std::vector<Blocker> blockers_;  ///< every candidate below r somewhere (levels included)
  std::vector<Level> levels_;
  int n_levels_ = 0;
  std::vector<Cut> inner_;
};

}  // namespace

Eigen::VectorXd ExactField::level_set_lengths(std::span<const double> radii) const {
  GICS_CHECK(data_ != nullptr, "ExactField used before ExactSolver::solve_field filled it");
  for (std::size_t i = 0; i < radii.size(); ++i) {
    if (!std::isfinite(radii[i]) || radii[i] < 0.0)
      throw InvalidArgument("ExactField::level_set_lengths: radius " + std::to_string(i) +
                            " must be finite and >= 0, got " + std::to_string(radii[i]));
    if (i > 0 && radii[i] < radii[i - 1])
      throw InvalidArgument("ExactField::level_set_lengths: radii must be ascending (radius " +
                            std::to_string(i) + " is below radius " + std::to_string(i - 1) + ")");
  }
  const detail::ExactFieldData& data = *data_;
  const detail::ExactLayout& layout = *data.layout;
  Eigen::VectorXd lengths = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(radii.size()));
  // distance_at is +infinity beyond max_radius: no level set there.
  const auto reach = std::upper_bound(radii.begin(), radii.end(), layout.options.max_radius);
  FaceLevels face;
  const auto n_faces = static_cast<int>(layout.face_halfedge.size());
  for (int f = 0; f < n_faces; ++f) {
    // The corners bound the distance before any window is read: d(v) − |x − v| ≤ d(x) ≤
    // d(v) + |x − v| for each corner v (the distance is 1-Lipschitz along the surface).
    double lo = -kInf, hi = kInf;
    const int h0 = layout.face_halfedge[static_cast<std::size_t>(f)];
    for (int g = h0, k = 0; k < 3; ++k, g = layout.he(g).next) {
      const detail::Halfedge& e = layout.he(g);
      const double d = data.vertex_distance[e.from];
      if (!std::isfinite(d)) continue;
      const double far = std::max(e.length, layout.he(e.prev).length);
      lo = std::max(lo, d - far);
      hi = std::min(hi, d + far);
    }
    if (!std::isfinite(hi)) continue;
    const double tie = kTie * (hi + layout.he(h0).length);
    auto first = std::lower_bound(radii.begin(), reach, lo - tie);
    auto last = std::upper_bound(first, reach, hi + tie);
    if (first == last || !face.build(data, f, *(last - 1) + tie)) continue;
    first = std::lower_bound(first, last, face.lo() - tie);
    last = std::upper_bound(first, last, face.hi() + tie);
    for (auto it = first; it != last; ++it) lengths[it - radii.begin()] += face.length(*it);
  }
  return lengths;
}

}  // namespace gics
