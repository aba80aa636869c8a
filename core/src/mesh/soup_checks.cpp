// SPDX-License-Identifier: MIT
#include "soup_checks.h"

#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace gics::detail {
namespace {

std::string format_point(const std::array<double, 3>& p) {
  std::ostringstream out;
  out << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return out.str();
}

/// One face's use of an undirected edge {a < b}.
struct EdgeUse {
  int a, b;
  int face;
  bool forward;  // the face runs a -> b
};

std::vector<EdgeUse> sorted_edge_uses(const std::vector<Triangle>& triangles) {
  std::vector<EdgeUse> uses;
  uses.reserve(triangles.size() * 3);
  for (int f = 0; f < static_cast<int>(triangles.size()); ++f) {
    for (int j = 0; j < 3; ++j) {
      const int from = triangles[f][j];
      const int to = triangles[f][(j + 1) % 3];
      uses.push_back({std::min(from, to), std::max(from, to), f, from < to});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  return uses;
}

/// Calls fn(first, last) for each run of uses of the same undirected edge.
template <class Fn>
void for_each_edge(const std::vector<EdgeUse>& uses, Fn&& fn) {
  for (size_t i = 0; i < uses.size();) {
    size_t j = i + 1;
    while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
    fn(i, j);
    i = j;
  }
}

int local_corner(const Triangle& t, int v) {
  for (int j = 0; j < 3; ++j)
    if (t[j] == v) return j;
  return -1;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int x, int y) {
    x = find(x);
    y = find(y);
    if (x != y) parent[std::max(x, y)] = std::min(x, y);
  }
};

void check_degenerate(const TriangleSoup& soup, double tolerance, const std::string& prefix) {
  for (size_t t = 0; t < soup.triangles.size(); ++t) {
    const auto& tri = soup.triangles[t];
    const long long poly = soup.polygon_of[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
      throw MeshError(prefix + "degenerate face " + std::to_string(poly) + ": it uses vertex " +
                      std::to_string(tri[0] == tri[1] || tri[0] == tri[2] ? tri[0] : tri[1]) +
                      " twice");
    double e[3][3];
    double longest2 = 0.0;
    for (int j = 0; j < 3; ++j) {
      const auto& p = soup.points[tri[j]];
      const auto& q = soup.points[tri[(j + 1) % 3]];
      double len2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        e[j][k] = q[k] - p[k];
        len2 += e[j][k] * e[j][k];
      }
      longest2 = std::max(longest2, len2);
    }
    const double cx = e[0][1] * e[1][2] - e[0][2] * e[1][1];
    const double cy = e[0][2] * e[1][0] - e[0][0] * e[1][2];
    const double cz = e[0][0] * e[1][1] - e[0][1] * e[1][0];
    const double twice_area = std::sqrt(cx * cx + cy * cy + cz * cz);
    if (!(twice_area > tolerance * longest2))
      throw MeshError(prefix + "degenerate face " + std::to_string(poly) + " (vertices " +
                      std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
                      std::to_string(tri[2]) + ") has zero area");
  }
}

void check_duplicate_faces(const TriangleSoup& soup, const std::string& prefix) {
  std::vector<std::pair<Triangle, int>> keys(soup.triangles.size());
  for (size_t t = 0; t < soup.triangles.size(); ++t) {
    Triangle k = soup.triangles[t];
    std::sort(k.begin(), k.end());
    keys[t] = {k, static_cast<int>(t)};
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i) {
    if (keys[i].first == keys[i - 1].first) {
      const auto& k = keys[i].first;
      throw MeshError(
          prefix + "duplicate face: faces " + std::to_string(soup.polygon_of[keys[i - 1].second]) +
          " and " + std::to_string(soup.polygon_of[keys[i].second]) + " both join vertices " +
          std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " + std::to_string(k[2]));
    }
  }
}

}  // namespace

void check_points_and_indices(const PolygonSoup& soup, const std::string& prefix) {
  for (size_t i = 0; i < soup.points.size(); ++i) {
    const auto& p = soup.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw MeshError(prefix + "vertex " + std::to_string(i) + " has a non-finite coordinate " +
                      format_point(p));
  }
  const auto n = static_cast<long long>(soup.points.size());
  for (size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    if (poly.size() < 3)
      throw MeshError(prefix + "face " + std::to_string(f) + " has " + std::to_string(poly.size()) +
                      " corners; a face needs at least 3");
    for (const long long v : poly)
      if (v < 0 || v >= n)
        throw MeshError(prefix + "face " + std::to_string(f) + " refers to vertex " +
                        std::to_string(v) + ", but there are " + std::to_string(n) +
                        " vertices (valid ids 0.." + std::to_string(n - 1) + ")");
  }
}

long long find_duplicate_vertices(const std::vector<std::array<double, 3>>& points,
                                  std::vector<int>& representative) {
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return std::tie(points[x], x) < std::tie(points[y], y); });
  representative.resize(points.size());
  long long duplicates = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && points[order[i]] == points[order[i - 1]]) {
      representative[order[i]] = representative[order[i - 1]];
      ++duplicates;
    } else {
      representative[order[i]] = order[i];
    }
  }
  return duplicates;
}

long long triangulate(const PolygonSoup& soup, TriangleSoup& out) {
  long long polygons = 0;
  out.triangles.clear();
  out.polygon_of.clear();
  out.triangles.reserve(soup.polygons.size());
  out.polygon_of.reserve(soup.polygons.size());
  for (size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    if (poly.size() > 3) ++polygons;
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      out.triangles.push_back(
          {static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
      out.polygon_of.push_back(static_cast<long long>(f));
    }
  }
  return polygons;
}

void check_triangles(const TriangleSoup& soup, double degenerate_tolerance,
                     const std::string& prefix) {
  check_degenerate(soup, degenerate_tolerance, prefix);
  check_duplicate_faces(soup, prefix);

  const auto uses = sorted_edge_uses(soup.triangles);
  UnionFind corners(soup.triangles.size() * 3);
  for_each_edge(uses, [&](size_t first, size_t last) {
    const auto& u = uses[first];
    if (last - first > 2)
      throw MeshError(prefix + "non-manifold edge (" + std::to_string(u.a) + ", " +
                      std::to_string(u.b) + ") is shared by " + std::to_string(last - first) +
                      " faces");
    if (last - first == 2) {
      const int f = uses[first].face;
      const int g = uses[first + 1].face;
      for (const int v : {u.a, u.b})
        corners.unite(3 * f + local_corner(soup.triangles[f], v),
                      3 * g + local_corner(soup.triangles[g], v));
    }
  });

  // A manifold vertex has all its corners in one fan.
  std::vector<int> fan_root(soup.points.size(), -1);
  for (size_t t = 0; t < soup.triangles.size(); ++t) {
    for (int j = 0; j < 3; ++j) {
      const int v = soup.triangles[t][j];
      const int root = corners.find(static_cast<int>(3 * t) + j);
      if (fan_root[v] < 0)
        fan_root[v] = root;
      else if (fan_root[v] != root)
        throw MeshError(prefix + "non-manifold vertex " + std::to_string(v) +
                        ": its faces form more than one fan");
    }
  }
}

Orientation orient_consistently(TriangleSoup& soup, const std::string& prefix) {
  const auto uses = sorted_edge_uses(soup.triangles);
  const size_t nf = soup.triangles.size();
  // Face adjacency across interior edges, with whether the two faces agree in orientation.
  std::vector<std::vector<std::pair<int, bool>>> adjacent(nf);
  Orientation result;
  for_each_edge(uses, [&](size_t first, size_t last) {
    if (last - first != 2) return;
    const auto& x = uses[first];
    const auto& y = uses[first + 1];
    const bool agree = x.forward != y.forward;
    if (!agree) ++result.inconsistent_edges;
    adjacent[x.face].push_back({y.face, agree});
    adjacent[y.face].push_back({x.face, agree});
  });

  std::vector<signed char> flip(nf, -1);
  std::vector<int> component;
  std::vector<int> stack;
  for (size_t seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    component.clear();
    flip[seed] = 0;
    stack.push_back(static_cast<int>(seed));
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      component.push_back(f);
      for (const auto& [g, agree] : adjacent[f]) {
        const signed char wanted = static_cast<signed char>(agree ? flip[f] : 1 - flip[f]);
        if (flip[g] < 0) {
          flip[g] = wanted;
          stack.push_back(g);
        } else if (flip[g] != wanted) {
          throw MeshError(prefix + "non-orientable surface: the component containing face " +
                          std::to_string(soup.polygon_of[seed]) +
                          " cannot be oriented consistently");
        }
      }
    }
    long long flipped = 0;
    for (const int f : component) flipped += flip[f];
    const bool invert = 2 * flipped > static_cast<long long>(component.size());
    for (const int f : component) {
      if (invert) flip[f] = static_cast<signed char>(1 - flip[f]);
      if (flip[f]) {
        std::swap(soup.triangles[f][1], soup.triangles[f][2]);
        ++result.faces_flipped;
      }
    }
  }
  return result;
}

}  // namespace gics::detail
