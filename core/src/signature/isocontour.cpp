// SPDX-License-Identifier: MIT
#include "gics/core/signature/isocontour.h"

#include "gics/core/support/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace gics {
namespace {

/// Where a level crosses an edge: the edge's id, or the vertex id when the crossing is exactly
/// at the upper vertex (then faces around that vertex share the point). Keys of vertices are
/// offset by #E so that both live in one range.
struct Crossing {
  int key;
  Eigen::Vector3d point;
};

/// One face's piece of one level: two crossings, or none.
struct Segment {
  Crossing a, b;
};

class FaceLevels {
 public:
  FaceLevels(const Mesh& mesh, const Eigen::VectorXd& field) : mesh_(mesh), d_(field) {
    if (field.size() != mesh.n_vertices())
      throw InvalidArgument("field has " + std::to_string(field.size()) + " values, mesh has " +
                            std::to_string(mesh.n_vertices()) + " vertices");
  }

  /// Corners of face f in ascending field order, as local indices 0..2; false when a value is
  /// not finite.
  bool sorted_corners(int f, std::array<int, 3>& local) const {
    const double a = d_[mesh_.F()(f, 0)], b = d_[mesh_.F()(f, 1)], c = d_[mesh_.F()(f, 2)];
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c)) return false;
    // A three-element sorting network; ties keep local order, so the result is deterministic.
    local = {0, 1, 2};
    double x[3] = {a, b, c};
    const auto order = [&](int i, int j) {
      if (x[j] < x[i]) {
        std::swap(x[i], x[j]);
        std::swap(local[i], local[j]);
      }
    };
    order(0, 1);
    order(1, 2);
    order(0, 1);
    face_ = f;
    return true;
  }

  double value(int local) const { return d_[mesh_.F()(face_, local)]; }

  /// The crossing of level r on the edge from local corner s (below) to t (at or above).
  Crossing cross(int s, int t, double r) const {
    const int vs = mesh_.F()(face_, s), vt = mesh_.F()(face_, t);
    if (d_[vt] == r) return {mesh_.n_edges() + vt, mesh_.V().row(vt).transpose()};
    const double alpha = (r - d_[vs]) / (d_[vt] - d_[vs]);
    const Eigen::Vector3d p =
        (1.0 - alpha) * mesh_.V().row(vs).transpose() + alpha * mesh_.V().row(vt).transpose();
    return {mesh_.FE()(face_, (t == (s + 1) % 3) ? s : t), p};
  }

  /// The segment of level r in the current face with sorted local corners v, precondition
  /// value(v0) < r <= value(v2). False when it collapses onto one vertex.
  bool segment(const std::array<int, 3>& v, double r, Segment& out) const {
    if (value(v[1]) >= r) {
      out = {cross(v[0], v[1], r), cross(v[0], v[2], r)};
    } else {
      out = {cross(v[0], v[2], r), cross(v[1], v[2], r)};
    }
    return out.a.key != out.b.key;
  }

 private:
  const Mesh& mesh_;
  const Eigen::VectorXd& d_;
  mutable int face_ = -1;
};

/// upper_bound over sorted radii in O(1) on average: a table of buckets over [0, r_max]
/// gives a starting index, refined by a short forward scan.
class RadiusIndex {
 public:
  explicit RadiusIndex(std::span<const double> radii) : radii_(radii) {
    const double top = radii.empty() ? 0.0 : radii.back();
    if (!(top > 0)) return;
    scale_ = static_cast<double>(kBuckets) / top;
    table_.resize(kBuckets + 1);
    // Bucket b starts after the radii r with r·scale < b as rounded: every x in the bucket has
    // x·scale >= b as rounded, and rounding is monotone, so those radii are all <= x. (Counting
    // the radii <= b/scale instead overshot when x·scale rounded up to b.)
    size_t i = 0;
    for (int b = 0; b <= kBuckets; ++b) {
      while (i < radii.size() && radii[i] * scale_ < b) ++i;
      table_[b] = i;
    }
  }
  /// The first index whose radius exceeds x.
  size_t upper(double x) const {
    if (table_.empty() || x < 0)
      return static_cast<size_t>(std::upper_bound(radii_.begin(), radii_.end(), x) -
                                 radii_.begin());
    if (x >= radii_.back()) return radii_.size();
    size_t i = table_[static_cast<size_t>(x * scale_)];
    while (i < radii_.size() && radii_[i] <= x) ++i;
    return i;
  }

 private:
  static constexpr int kBuckets = 2048;
  std::span<const double> radii_;
  double scale_ = 0.0;
  std::vector<size_t> table_;
};

struct UnionFind {
  std::vector<int> parent;
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int x, int y) { parent[find(x)] = find(y); }
};

/// Chains the segments of one level into polylines by shared crossing keys.
std::vector<IsoCurve> chain(const std::vector<Segment>& segments) {
  // Adjacency: key -> segments touching it.
  std::vector<std::pair<int, int>> ends;  // (key, segment index)
  ends.reserve(segments.size() * 2);
  for (int s = 0; s < static_cast<int>(segments.size()); ++s) {
    ends.push_back({segments[s].a.key, s});
    ends.push_back({segments[s].b.key, s});
  }
  std::sort(ends.begin(), ends.end());
  const auto touching = [&](int key) {
    const auto lo = std::lower_bound(ends.begin(), ends.end(), std::make_pair(key, -1));
    const auto hi = std::lower_bound(ends.begin(), ends.end(), std::make_pair(key + 1, -1));
    return std::make_pair(lo, hi);
  };
  std::vector<char> used(segments.size(), 0);
  std::vector<IsoCurve> curves;
  // Walk from a key in direction of an unused segment, appending points until stuck.
  const auto walk = [&](int segment, int from_key, std::vector<Crossing>& out) {
    int s = segment;
    int key = from_key;
    while (s >= 0) {
      used[s] = 1;
      const Crossing& next = segments[s].a.key == key ? segments[s].b : segments[s].a;
      out.push_back(next);
      key = next.key;
      s = -1;
      const auto [lo, hi] = touching(key);
      for (auto it = lo; it != hi; ++it)
        if (!used[it->second]) {
          s = it->second;
          break;
        }
    }
  };
  for (int seed = 0; seed < static_cast<int>(segments.size()); ++seed) {
    if (used[seed]) continue;
    std::vector<Crossing> forward{segments[seed].a};
    walk(seed, segments[seed].a.key, forward);
    IsoCurve curve;
    curve.closed = forward.size() > 2 && forward.back().key == forward.front().key;
    if (curve.closed) {
      forward.pop_back();
    } else {
      // Extend backwards from the seed's first end.
      std::vector<Crossing> backward;
      const auto [lo, hi] = touching(segments[seed].a.key);
      for (auto it = lo; it != hi; ++it)
        if (!used[it->second]) {
          walk(it->second, segments[seed].a.key, backward);
          break;
        }
      std::reverse(backward.begin(), backward.end());
      backward.insert(backward.end(), forward.begin(), forward.end());
      forward = std::move(backward);
    }
    for (const auto& c : forward) {
      curve.points.push_back(c.point);
      curve.on.push_back(c.key);
    }
    curves.push_back(std::move(curve));
  }
  return curves;
}

}  // namespace

double IsoCurve::length() const {
  double total = 0.0;
  for (size_t i = 1; i < points.size(); ++i) total += (points[i] - points[i - 1]).norm();
  if (closed && points.size() > 1) total += (points.front() - points.back()).norm();
  return total;
}

Isocontours isocontours(const Mesh& mesh, const Eigen::VectorXd& field, double radius) {
  // A NaN radius crosses no face and gave an empty result as if it were valid.
  if (!std::isfinite(radius))
    throw InvalidArgument("isocontour radius must be a finite number, got " +
                          std::to_string(radius));
  FaceLevels levels(mesh, field);
  std::vector<Segment> segments;
  Isocontours result;
  result.radius = radius;
  std::array<int, 3> v{};
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (!levels.sorted_corners(f, v)) continue;
    if (!(levels.value(v[0]) < radius && radius <= levels.value(v[2]))) continue;
    Segment s;
    if (!levels.segment(v, radius, s)) continue;
    result.length += (s.a.point - s.b.point).norm();
    segments.push_back(s);
  }
  result.curves = chain(segments);
  return result;
}

LevelSetMeasures level_set_measures(const Mesh& mesh, const Eigen::VectorXd& field,
                                    std::span<const double> radii, bool count_components) {
  if (!std::is_sorted(radii.begin(), radii.end()))
    throw InvalidArgument("level_set_measures: radii must be sorted ascending");
  FaceLevels levels(mesh, field);
  const int n = static_cast<int>(radii.size());
  LevelSetMeasures out;
  out.lengths = Eigen::VectorXd::Zero(n);
  // Per radius, the crossing keys each of its segments joins (for the component count).
  std::vector<std::vector<std::array<int, 2>>> links(count_components ? static_cast<size_t>(n) : 0);
  // Per vertex, the first radius above its value (upper() is monotone, so a face's radii are
  // those from its lowest corner's index to its highest's); past n for non-finite values.
  const RadiusIndex index(radii);
  const int unreached = n + 1;
  std::vector<int> above(static_cast<size_t>(field.size()));
  const double* d = field.data();
  for (size_t i = 0; i < above.size(); ++i)
    above[i] = std::isfinite(d[i]) ? static_cast<int>(index.upper(d[i])) : unreached;
  // The hot loop reads the columns of F and V and the field through raw pointers.
  const int* corner[3] = {mesh.F().col(0).data(), mesh.F().col(1).data(), mesh.F().col(2).data()};
  const double* packed = mesh.V_packed().data();  // x, y, z of a vertex side by side
  // Radii with min < r <= max cross a face. The crossed faces are listed first, without
  // branches: whether a face is crossed is a coin toss the branch predictor would lose.
  std::vector<int> crossed(static_cast<size_t>(mesh.n_faces()));
  size_t n_crossed = 0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int ia = above[corner[0][f]], ib = above[corner[1][f]], ic = above[corner[2][f]];
    const int first = std::min({ia, ib, ic}), last = std::max({ia, ib, ic});
    crossed[n_crossed] = f;
    n_crossed += first != last && last != unreached;  // not crossed, or a value not finite
  }
  std::array<int, 3> v{};
  for (size_t i = 0; i < n_crossed; ++i) {
    const int f = crossed[i];
    const int ia = above[corner[0][f]], ib = above[corner[1][f]], ic = above[corner[2][f]];
    const int first = std::min({ia, ib, ic}), last = std::max({ia, ib, ic});
    // The field is linear in the face, so its level segments are parallel and their length is
    // linear in r: (r − lo)·chord/(mid − lo) on (lo, mid], (hi − r)·chord/(hi − mid) on
    // (mid, hi], the chord being the segment through the middle corner. With e1 = p1 − p0,
    // e2 = p2 − p0, δ1 = b − a and δ2 = c − a, w = (δ2 e1 − δ1 e2)/(hi − lo) runs along the
    // level lines (∇d·w ∝ δ2 δ1 − δ1 δ2 = 0) and |w| = chord: with the corners in ascending order
    // w is the chord's vector, and reordering them only flips its sign. So no sorting, and the
    // positions load as soon as the face is known. (The division keeps the square of w, like
    // the chord's, independent of the field's scale.)
    const int c0 = corner[0][f], c1 = corner[1][f], c2 = corner[2][f];
    const double a = d[c0], b = d[c1], c = d[c2];
    const double* p0 = packed + 3 * static_cast<size_t>(c0);
    const double* p1 = packed + 3 * static_cast<size_t>(c1);
    const double* p2 = packed + 3 * static_cast<size_t>(c2);
    const double lo = std::min({a, b, c}), hi = std::max({a, b, c});
    const double mid = std::max(std::min(a, b), std::min(std::max(a, b), c));
    const double scale = 1.0 / (hi - lo);
    const double db = (b - a) * scale, dc = (c - a) * scale;
    double w2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double w = dc * (p1[k] - p0[k]) - db * (p2[k] - p0[k]);
      w2 += w * w;
    }
    const double chord = std::sqrt(w2);
    // Radii <= mid come first; a slope whose range is empty (a division by 0) goes unused.
    const int middle = ia + ib + ic - first - last;
    const double rise = chord / (mid - lo), fall = chord / (hi - mid);
    double* lengths = out.lengths.data();
    for (int k = first; k < last; ++k)
      lengths[k] += k < middle ? (radii[k] - lo) * rise : (hi - radii[k]) * fall;
    if (!count_components) continue;
    levels.sorted_corners(f, v);  // sets the face for segment()
    for (int k = first; k != last; ++k) {
      Segment s;
      if (levels.segment(v, radii[k], s)) links[k].push_back({s.a.key, s.b.key});
    }
  }
  if (!count_components) return out;

  // Per radius, union the crossing keys its segments join; components = groups of keys.
  out.components = Eigen::VectorXi::Zero(n);
  std::vector<int> slot(static_cast<size_t>(mesh.n_edges() + mesh.n_vertices()), -1);
  UnionFind groups;
  std::vector<int> touched;
  for (int i = 0; i < n; ++i) {
    groups.parent.clear();
    touched.clear();
    const auto id = [&](int key) {
      if (slot[key] < 0) {
        slot[key] = static_cast<int>(groups.parent.size());
        groups.parent.push_back(slot[key]);
        touched.push_back(key);
      }
      return slot[key];
    };
    for (const auto& [a, b] : links[i]) groups.unite(id(a), id(b));
    int roots = 0;
    for (int g = 0; g < static_cast<int>(groups.parent.size()); ++g) roots += groups.find(g) == g;
    out.components[i] = roots;
    for (const int key : touched) slot[key] = -1;
  }
  return out;
}

}  // namespace gics
