// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/fmm_solver.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <utility>
#include <vector>

namespace gics {
namespace {

/// A planar triangle through which w is updated from p and q, given by its side lengths
/// (|wp|, |wq|, |pq|). Either a mesh face, or a virtual triangle of an unfolded strip.
struct UpdateTriangle {
  int w = -1, p = -1, q = -1;
  double lp = 0.0, lq = 0.0, lpq = 0.0;
};

/// An in-cone test margin: a virtual vertex must make angles below 90° − ~0.06° with both sides.
constexpr double kConeMargin = 1e-3;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Position of the apex of a triangle over the edge e0 → e1 with sides |apex e0| = l0 and
/// |apex e1| = l1, on the side of the edge line away from the origin.
Eigen::Vector2d unfold(const Eigen::Vector2d& e0, const Eigen::Vector2d& e1, double l0, double l1) {
  const Eigen::Vector2d e = e1 - e0;
  const double len = e.norm();
  const double along = (l0 * l0 - l1 * l1 + len * len) / (2.0 * len);
  const double height = std::sqrt(std::max(0.0, l0 * l0 - along * along));
  Eigen::Vector2d normal(-e.y() / len, e.x() / len);
  if (normal.dot(e0) < 0.0) normal = -normal;
  return e0 + along * (e / len) + height * normal;
}

/// An update triangle as seen from one of its known corners, stored in that corner's list so
/// that accepting a vertex reads its updates in order: the triangle's data and where w sits in
/// the plane with p at the origin and q at (lpq, 0) (y > 0), computed once.
struct CornerUpdate {
  int w = -1, other = -1;  ///< the vertex updated, and the other known corner
  bool self_is_p = true;   ///< whether the listing corner is p (else q)
  double lp = 0.0, lq = 0.0, lpq = 0.0, x = 0.0, y = 0.0;
};

CornerUpdate corner_update(const UpdateTriangle& t, bool self_is_p) {
  CornerUpdate u;
  u.w = t.w;
  u.other = self_is_p ? t.q : t.p;
  u.self_is_p = self_is_p;
  u.lp = t.lp;
  u.lq = t.lq;
  u.lpq = t.lpq;
  u.x = (t.lp * t.lp - t.lq * t.lq + t.lpq * t.lpq) / (2.0 * t.lpq);
  u.y = std::sqrt(std::max(0.0, t.lp * t.lp - u.x * u.x));
  return u;
}

/// The planar wavefront update of t.w from T(p) = dp and T(q) = dq: the front through both,
/// accepted when its characteristic through w crosses the edge pq and the result is not below
/// either known value; otherwise the shorter of the two edge paths.
double triangle_update(const CornerUpdate& t, double dp, double dq) {
  double best = std::min(dp + t.lp, dq + t.lq);
  const double c = t.lpq, u = dq - dp;
  if (std::abs(u) >= c) return best;
  const double nx = u / c, ny = std::sqrt(1.0 - nx * nx);
  if (ny <= 0.0) return best;
  const double value = dp + nx * t.x + ny * t.y;
  const double foot = t.x - t.y * nx / ny;  // where the characteristic through w meets line pq
  if (foot >= 0.0 && foot <= c && value >= std::max(dp, dq)) best = std::min(best, value);
  return best;
}

/// Mesh faces as index triples with, for each corner k, the face across the opposite edge.
struct Faces {
  const Eigen::MatrixX3i& F;
  std::vector<std::array<int, 3>> across;

  explicit Faces(const Mesh& mesh) : F(mesh.F()), across(static_cast<std::size_t>(mesh.n_faces())) {
    const TriMesh& m = mesh.halfedges();
    for (const auto fh : m.faces())
      for (const auto heh : m.fh_range(fh)) {
        const int from = m.from_vertex_handle(heh).idx(), to = m.to_vertex_handle(heh).idx();
        const auto other = m.opposite_face_handle(heh);
        across[fh.idx()][third_corner(fh.idx(), from, to)] = other.is_valid() ? other.idx() : -1;
      }
  }
  /// The corner (0..2) of face f that is neither vertex a nor vertex b.
  int third_corner(int f, int a, int b) const {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) != a && F(f, k) != b) return k;
    return -1;
  }
};

/// What unfolding the faces beyond an obtuse corner found.
struct Unfolding {
  /// The vertex inside the acute cone and its unfolded position, if one was reached.
  std::optional<std::pair<int, Eigen::Vector2d>> split;
  /// Vertices passed on the way whose straight segment to the corner stays inside the unfolded
  /// strip, with that segment's length: surface paths, used as extra edge updates.
  std::vector<std::pair<int, double>> shortcuts;
};

/// Kimmel–Sethian splitting of the obtuse corner w of face f (other corners p, q): unfolds the
/// faces beyond pq into w's plane, following the cone of directions that make acute angles
/// with both wp and wq, until a vertex falls inside it. Positions have w at the origin and p
/// at p2, q at q2 (q counter-clockwise of p). Gives up after `depth` faces or at a boundary.
Unfolding unfold_corner(const Mesh& mesh, const Faces& faces, int f, int w, int p, int q,
                        const Eigen::Vector2d& p2, const Eigen::Vector2d& q2, int depth) {
  Unfolding out;
  const Eigen::Vector2d pd = p2.normalized(), qd = q2.normalized();
  const Eigen::Vector2d mid = (pd + qd).normalized();  // the cone's axis
  int e0 = p, e1 = q, face = f;  // e0 clockwise of the axis, e1 counter-clockwise
  Eigen::Vector2d x0 = p2, x1 = q2;
  // Directions from w that cross every edge of the strip so far lie strictly between lo and hi.
  Eigen::Vector2d lo = p2, hi = q2;
  for (int step = 0; step < depth; ++step) {
    const int next = faces.across[face][faces.third_corner(face, e0, e1)];
    if (next < 0) break;
    const int r = faces.F(next, faces.third_corner(next, e0, e1));
    if (r == w || r == p || r == q) break;  // the strip wrapped around
    const double l0 = (mesh.V().row(r) - mesh.V().row(e0)).norm();
    const double l1 = (mesh.V().row(r) - mesh.V().row(e1)).norm();
    const Eigen::Vector2d x = unfold(x0, x1, l0, l1);
    const double len = x.norm();
    if (x.dot(pd) > kConeMargin * len && x.dot(qd) > kConeMargin * len) {
      out.split = std::pair{r, x};
      break;
    }
    if (cross(lo, x) > 0.0 && cross(x, hi) > 0.0) out.shortcuts.emplace_back(r, len);
    if (cross(mid, x) > 0.0) {
      e1 = r;
      x1 = x;
      if (cross(x, hi) > 0.0) hi = x;
    } else {
      e0 = r;
      x0 = x;
      if (cross(lo, x) > 0.0) lo = x;
    }
    face = next;
  }
  return out;
}

/// Lists indexed by vertex in compressed sparse rows: the items of v are items[offset[v] ..
/// offset[v+1]).
template <class T>
struct PerVertex {
  std::vector<int> offset;
  std::vector<T> items;
};

/// Groups `entries` by the vertex key(entry), keeping their order within a vertex.
template <class T, class E, class Key, class Item>
PerVertex<T> group_by_vertex(int n, const std::vector<E>& entries, Key key, Item item) {
  PerVertex<T> out;
  out.offset.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const E& e : entries) ++out.offset[key(e) + 1];
  for (int v = 0; v < n; ++v) out.offset[v + 1] += out.offset[v];
  out.items.resize(static_cast<std::size_t>(out.offset[n]));
  std::vector<int> fill(out.offset.begin(), out.offset.end() - 1);
  for (const E& e : entries) out.items[fill[key(e)]++] = item(e);
  return out;
}

/// An extra edge update: `to` reached from `from` by a straight path of `length` through
/// unfolded faces.
struct Shortcut {
  int from = -1, to = -1;
  double length = 0.0;
};

}  // namespace

struct FmmSolver::Impl {
  /// For each vertex x, the triangles in which x is p or q, seen from x.
  PerVertex<CornerUpdate> updates_of;
  /// For each vertex x, the shortcuts leaving it.
  PerVertex<Shortcut> shortcuts_of;
};

FmmSolver::FmmSolver(const Mesh& mesh, FmmOptions options)
    : GeodesicSolver(mesh), impl_(std::make_unique<Impl>()) {
  const Faces faces(mesh);
  const auto& V = mesh.V();
  const auto dist = [&](int a, int b) { return (V.row(a) - V.row(b)).norm(); };
  std::vector<UpdateTriangle> triangles;
  triangles.reserve(static_cast<std::size_t>(3 * mesh.n_faces()));
  std::vector<Shortcut> shortcuts;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int w = faces.F(f, k), p = faces.F(f, (k + 1) % 3), q = faces.F(f, (k + 2) % 3);
      const double lp = dist(w, p), lq = dist(w, q), lpq = dist(p, q);
      const double cos_w = (lp * lp + lq * lq - lpq * lpq) / (2.0 * lp * lq);
      if (cos_w < 0.0 && options.unfolding_depth > 0) {
        const double sin_w = std::sqrt(std::max(0.0, 1.0 - cos_w * cos_w));
        const Eigen::Vector2d p2(lp, 0.0), q2(lq * cos_w, lq * sin_w);
        const Unfolding unfolded =
            unfold_corner(mesh, faces, f, w, p, q, p2, q2, options.unfolding_depth);
        for (const auto& [r, length] : unfolded.shortcuts) shortcuts.push_back({r, w, length});
        if (unfolded.split) {
          const auto& [s, x] = *unfolded.split;
          triangles.push_back({w, p, s, lp, x.norm(), (x - p2).norm()});
          triangles.push_back({w, s, q, x.norm(), lq, (x - q2).norm()});
          continue;
        }
      }
      triangles.push_back({w, p, q, lp, lq, lpq});
    }

  // Each triangle is listed under both of its known corners.
  std::vector<std::pair<int, CornerUpdate>> corner_of;  // (p or q, the triangle seen from it)
  corner_of.reserve(2 * triangles.size());
  for (const UpdateTriangle& t : triangles) {
    corner_of.emplace_back(t.p, corner_update(t, true));
    corner_of.emplace_back(t.q, corner_update(t, false));
  }
  const int nv = mesh.n_vertices();
  impl_->updates_of = group_by_vertex<CornerUpdate>(
      nv, corner_of, [](const auto& c) { return c.first; }, [](const auto& c) { return c.second; });
  impl_->shortcuts_of = group_by_vertex<Shortcut>(
      nv, shortcuts, [](const Shortcut& c) { return c.from; }, [](const Shortcut& c) { return c; });
}

FmmSolver::~FmmSolver() = default;

DistanceField FmmSolver::solve(const Source& source) const {
  validate(source, mesh());
  DistanceField field;
  field.method = Method::fmm;
  field.values =
      Eigen::VectorXd::Constant(mesh().n_vertices(), std::numeric_limits<double>::infinity());
  Eigen::VectorXd& d = field.values;

  using Entry = std::pair<double, int>;  // (tentative distance, vertex); stale entries skipped
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> trial;
  for (const auto& [v, dist] : seed_distances(mesh(), source)) {
    d[v] = dist;
    trial.emplace(dist, v);
  }
  std::vector<char> accepted(static_cast<std::size_t>(mesh().n_vertices()), 0);
  while (!trial.empty()) {
    const auto [dist, x] = trial.top();
    trial.pop();
    if (accepted[x] || dist > d[x]) continue;
    accepted[x] = 1;
    const auto& updates = impl_->updates_of;
    for (int k = updates.offset[x]; k < updates.offset[x + 1]; ++k) {
      const CornerUpdate& t = updates.items[static_cast<std::size_t>(k)];
      if (accepted[t.w]) continue;
      const int other = t.other;
      double value;
      if (accepted[other])
        value =
            t.self_is_p ? triangle_update(t, dist, d[other]) : triangle_update(t, d[other], dist);
      else
        value = dist + (t.self_is_p ? t.lp : t.lq);
      if (value < d[t.w]) {
        d[t.w] = value;
        trial.emplace(value, t.w);
      }
    }
    const auto& cuts = impl_->shortcuts_of;
    for (int k = cuts.offset[x]; k < cuts.offset[x + 1]; ++k) {
      const Shortcut& c = cuts.items[k];
      const double value = dist + c.length;
      if (!accepted[c.to] && value < d[c.to]) {
        d[c.to] = value;
        trial.emplace(value, c.to);
      }
    }
  }
  return field;
}

}  // namespace gics
