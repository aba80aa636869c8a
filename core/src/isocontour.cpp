// SPDX-License-Identifier: MIT
#include "gics/core/isocontour.h"

#include "gics/core/error.h"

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
    const auto vertex = [&](int k) { return mesh_.F()(f, k); };
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(d_[vertex(k)])) return false;
    local = {0, 1, 2};
    std::sort(local.begin(), local.end(), [&](int x, int y) {
      return d_[vertex(x)] < d_[vertex(y)] || (d_[vertex(x)] == d_[vertex(y)] && x < y);
    });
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
    for (const auto& c : forward) curve.points.push_back(c.point);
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
  std::vector<std::pair<int, std::pair<int, int>>> links;  // (radius index, (key a, key b))
  std::array<int, 3> v{};
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (!levels.sorted_corners(f, v)) continue;
    // Radii with d[v0] < r <= d[v2].
    const auto first = std::upper_bound(radii.begin(), radii.end(), levels.value(v[0]));
    const auto last = std::upper_bound(first, radii.end(), levels.value(v[2]));
    for (auto it = first; it != last; ++it) {
      Segment s;
      if (!levels.segment(v, *it, s)) continue;
      const int i = static_cast<int>(it - radii.begin());
      out.lengths[i] += (s.a.point - s.b.point).norm();
      if (count_components) links.push_back({i, {s.a.key, s.b.key}});
    }
  }
  if (!count_components) return out;

  // Per radius, union the crossing keys its segments join; components = groups of keys.
  out.components = Eigen::VectorXi::Zero(n);
  std::stable_sort(links.begin(), links.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  const int key_count = mesh.n_edges() + mesh.n_vertices();
  std::vector<int> slot(static_cast<size_t>(key_count), -1);
  UnionFind groups;
  std::vector<int> touched;
  for (size_t begin = 0; begin < links.size();) {
    size_t end = begin;
    while (end < links.size() && links[end].first == links[begin].first) ++end;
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
    for (size_t k = begin; k < end; ++k)
      groups.unite(id(links[k].second.first), id(links[k].second.second));
    int roots = 0;
    for (int g = 0; g < static_cast<int>(groups.parent.size()); ++g) roots += groups.find(g) == g;
    out.components[links[begin].first] = roots;
    for (const int key : touched) slot[key] = -1;
    begin = end;
  }
  return out;
}

}  // namespace gics
