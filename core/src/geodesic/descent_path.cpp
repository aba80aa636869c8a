// SPDX-License-Identifier: MIT
// descent_path: an approximate path to the source by steepest descent of a per-vertex field,
// linear in each face (heat, fast marching, Dijkstra).
#include "gics/core/geodesic/geodesic_path.h"

#include "gics/core/support/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace gics {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A barycentric this small (or this close to 1) puts the walk on an edge (a vertex).
constexpr double kSnap = 1e-12;

/// Where the walk stands: a point of a face, or a vertex (vertex ≥ 0).
struct Spot {
  int face = -1;
  Vec3 bary = Vec3::Zero();
  int vertex = -1;
};

/// A straight piece of the source in 3D, inside every face listed for it.
struct Piece {
  Vec3 a, b;
};

Vec3 nearest_on(const Piece& p, const Vec3& x) {
  const Vec3 t = p.b - p.a;
  const double len2 = t.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((x - p.a).dot(t) / len2, 0.0, 1.0) : 0.0;
  return p.a + s * t;
}

class Descent {
 public:
  Descent(const Mesh& mesh, const Source& source, const Eigen::VectorXd& d)
      : mesh_(mesh), d_(d), face_pieces_(static_cast<std::size_t>(mesh.n_faces())) {
    for (const SourceSegment& s : source_segments(mesh, source)) {
      const SurfacePoint pa{s.face, s.a_bary}, pb{s.face, s.b_bary};
      const std::vector<int> fa = touching_faces(mesh, pa), fb = touching_faces(mesh, pb);
      std::vector<int> both;
      std::set_intersection(fa.begin(), fa.end(), fb.begin(), fb.end(), std::back_inserter(both));
      pieces_.push_back({position(mesh, pa), position(mesh, pb)});
      for (const int f : both)
        face_pieces_[static_cast<std::size_t>(f)].push_back(static_cast<int>(pieces_.size() - 1));
    }
  }

  Spot spot_of(int face, Vec3 b) const {
    for (int k = 0; k < 3; ++k)
      if (b[k] < kSnap) b[k] = 0.0;
    b /= b.sum();
    for (int k = 0; k < 3; ++k)
      if (b[k] > 1.0 - kSnap) return {face, Vec3::Unit(k), mesh_.F()(face, k)};
    return {face, b, -1};
  }

  double value(const Spot& s) const {
    if (s.vertex >= 0) return d_[s.vertex];
    double v = 0.0;
    for (int k = 0; k < 3; ++k)
      if (s.bary[k] > 0.0) v += s.bary[k] * d_[mesh_.F()(s.face, k)];
    return v;
  }

  GeodesicPath trace(const Spot& target) {
    std::vector<Vec3> where{at(target)};
    std::vector<SurfacePoint> points{point(target)};
    Spot spot = target;
    const std::size_t limit = 8 * static_cast<std::size_t>(mesh_.n_faces()) + 64;
    for (;;) {
      if (const Piece* p = source_piece(spot)) {
        const Vec3 x = at(spot), y = nearest_on(*p, x);
        if ((y - x).norm() > 0.0) {
          where.push_back(y);
          points.push_back(surface_point_at(spot, y));
        }
        break;
      }
      std::optional<Spot> next = spot.vertex >= 0 ? from_vertex(spot.vertex) : from_point(spot);
      if (!next) {
        // A local minimum off the source (the heat method's smoothing leaves some beside it):
        // on to the source along the shortest edge path from the nearest corner.
        std::vector<int> chain;
        if (spot.vertex < 0) chain.push_back(nearest_corner(spot));
        const auto rest = edge_path_to_source(spot.vertex >= 0 ? spot.vertex : chain[0]);
        if (!rest) return {};
        chain.insert(chain.end(), rest->begin(), rest->end());
        for (const int v : chain) {
          const SurfacePoint p = vertex_point(mesh_, v);
          spot = Spot{p.face, p.bary, v};
          where.push_back(at(spot));
          points.push_back(p);
        }
        GICS_CHECK(source_piece(spot) != nullptr, "descent_path: no edge path to the source");
        continue;
      }
      spot = *next;
      where.push_back(at(spot));
      points.push_back(point(spot));
      GICS_CHECK(points.size() < limit, "descent_path: the descent does not end");
    }
    GeodesicPath path;
    path.length = 0.0;
    for (std::size_t i = 1; i < where.size(); ++i) path.length += (where[i] - where[i - 1]).norm();
    path.points.assign(points.rbegin(), points.rend());
    return path;
  }

 private:
  Vec3 corner(int f, int k) const { return mesh_.V().row(mesh_.F()(f, k)).transpose(); }
  Vec3 at(const Spot& s) const {
    if (s.vertex >= 0) return mesh_.V().row(s.vertex).transpose();
    return s.bary[0] * corner(s.face, 0) + s.bary[1] * corner(s.face, 1) +
           s.bary[2] * corner(s.face, 2);
  }
  SurfacePoint point(const Spot& s) const {
    return s.vertex >= 0 ? vertex_point(mesh_, s.vertex) : SurfacePoint{s.face, s.bary};
  }
  std::vector<int> faces_of(const Spot& s) const {
    return touching_faces(mesh_, s.vertex >= 0 ? vertex_point(mesh_, s.vertex) : point(s));
  }

  int nearest_corner(const Spot& s) const {
    int k = 0;
    s.bary.maxCoeff(&k);
    return mesh_.F()(s.face, k);
  }

  /// Dijkstra on the edges from v to the nearest vertex whose faces hold a source piece: the
  /// vertices after v, that one last; empty when v's own faces hold one, nullopt when no edge
  /// path leads there (a field finite on a component the source is not on).
  std::optional<std::vector<int>> edge_path_to_source(int v) const {
    const TriMesh& m = mesh_.halfedges();
    std::vector<double> dist(static_cast<std::size_t>(mesh_.n_vertices()), kInf);
    std::vector<int> parent(static_cast<std::size_t>(mesh_.n_vertices()), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[static_cast<std::size_t>(v)] = 0.0;
    queue.push({0.0, v});
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist[static_cast<std::size_t>(u)]) continue;
      if (source_piece(Spot{-1, Vec3::Zero(), u}) != nullptr) {
        std::vector<int> chain;
        for (int w = u; w != v; w = parent[static_cast<std::size_t>(w)]) chain.push_back(w);
        return std::vector<int>(chain.rbegin(), chain.rend());
      }
      for (const auto wh : m.vv_range(TriMesh::VertexHandle(u))) {
        const int w = wh.idx();
        const double dw = d + (mesh_.V().row(w) - mesh_.V().row(u)).norm();
        if (dw < dist[static_cast<std::size_t>(w)]) {
          dist[static_cast<std::size_t>(w)] = dw;
          parent[static_cast<std::size_t>(w)] = u;
          queue.push({dw, w});
        }
      }
    }
    return std::nullopt;
  }

  /// The nearest source piece among those inside a face holding the spot, or null.
  const Piece* source_piece(const Spot& s) const {
    const Vec3 x = at(s);
    const Piece* best = nullptr;
    double best_distance = kInf;
    for (const int f : faces_of(s))
      for (const int i : face_pieces_[static_cast<std::size_t>(f)]) {
        const double dist = (nearest_on(pieces_[static_cast<std::size_t>(i)], x) - x).norm();
        if (dist < best_distance)
          best_distance = dist, best = &pieces_[static_cast<std::size_t>(i)];
      }
    return best;
  }

  /// The point y (inside a face holding s) as a surface point of that face.
  SurfacePoint surface_point_at(const Spot& s, const Vec3& y) const {
    SurfacePoint best;
    double best_error = kInf;
    for (const int f : faces_of(s)) {
      const Vec3 b = bary_of(f, y);
      const double error = -std::min(b.minCoeff(), 0.0);
      if (error < best_error)
        best_error = error, best = {f, b.cwiseMax(0.0) / b.cwiseMax(0.0).sum()};
    }
    return best;
  }

  Vec3 bary_of(int f, const Vec3& y) const {
    const Vec3 p0 = corner(f, 0), e1 = corner(f, 1) - p0, e2 = corner(f, 2) - p0, r = y - p0;
    const double a = e1.dot(e1), b = e1.dot(e2), c = e2.dot(e2), det = a * c - b * b;
    const double u = (c * r.dot(e1) - b * r.dot(e2)) / det,
                 v = (a * r.dot(e2) - b * r.dot(e1)) / det;
    return {1.0 - u - v, u, v};
  }

  /// In face f, the rate of change of each barycentric along −∇d (per unit of the parameter,
  /// the step being s·|∇d|), and |∇d|; false when a corner is unreached or the face flat.
  bool descent(int f, Vec3& rate, double& slope) const {
    std::array<Vec3, 3> p{corner(f, 0), corner(f, 1), corner(f, 2)};
    const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double twice_area = n.norm();
    if (!(twice_area > 0.0)) return false;
    std::array<Vec3, 3> grad_phi;
    Vec3 g = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const double di = d_[mesh_.F()(f, i)];
      if (!std::isfinite(di)) return false;
      grad_phi[static_cast<std::size_t>(i)] = n.cross(p[static_cast<std::size_t>((i + 2) % 3)] -
                                                      p[static_cast<std::size_t>((i + 1) % 3)]) /
                                              (twice_area * twice_area);
      g += di * grad_phi[static_cast<std::size_t>(i)];
    }
    slope = g.norm();
    if (!(slope > 0.0)) return false;
    for (int i = 0; i < 3; ++i) rate[i] = -grad_phi[static_cast<std::size_t>(i)].dot(g);
    return true;
  }

  /// From b in face f along the descent `rate` to where the walk leaves the face.
  Spot leave(int f, const Vec3& b, const Vec3& rate) const {
    double s = kInf;
    for (int i = 0; i < 3; ++i)
      if (rate[i] < 0.0 && b[i] > 0.0) s = std::min(s, b[i] / -rate[i]);
    GICS_CHECK(std::isfinite(s), "descent_path: the descent does not leave its face");
    Vec3 out = b + s * rate;
    for (int i = 0; i < 3; ++i)
      if (rate[i] < 0.0 && b[i] > 0.0 && b[i] / -rate[i] == s) out[i] = 0.0;
    return spot_of(f, out.cwiseMax(0.0));
  }

  /// From a point inside a face or on an edge: into the steepest face it can descend into,
  /// else along its edge to the lower end.
  std::optional<Spot> from_point(const Spot& s) const {
    const double here = value(s);
    int best_face = -1;
    Vec3 best_b, best_rate;
    double best_slope = 0.0;
    for (const int f : faces_of(s)) {
      const Vec3 b = bary_in_face(mesh_, point(s), f);
      Vec3 rate;
      double slope = 0.0;
      if (!descent(f, rate, slope)) continue;
      bool enters = true;  // a zero barycentric must not fall
      for (int i = 0; i < 3; ++i)
        if (b[i] == 0.0 && rate[i] < 0.0) enters = false;
      if (enters && slope > best_slope)
        best_face = f, best_b = b, best_rate = rate, best_slope = slope;
    }
    if (best_face >= 0) return leave(best_face, best_b, best_rate);
    // A valley edge (or a flat face): to the lowest corner with positive weight below here.
    int lowest = -1;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh_.F()(s.face, k);
      if (s.bary[k] > 0.0 && d_[v] < here && (lowest < 0 || d_[v] < d_[lowest])) lowest = v;
    }
    if (lowest < 0) return std::nullopt;
    return spot_of(s.face, Vec3::Unit(index_in(s.face, lowest)));
  }

  int index_in(int f, int v) const {
    for (int k = 0; k < 3; ++k)
      if (mesh_.F()(f, k) == v) return k;
    GICS_CHECK(false, "descent_path: vertex not in its face");
  }

  /// From vertex v: the steepest of the faces whose descent starts into them and the edges
  /// to lower neighbours.
  std::optional<Spot> from_vertex(int v) const {
    const TriMesh& m = mesh_.halfedges();
    const Vec3 x = mesh_.V().row(v).transpose();
    double best_slope = 0.0;
    std::optional<Spot> best;
    for (const auto fh : m.vf_range(TriMesh::VertexHandle(v))) {
      const int f = fh.idx(), k = index_in(f, v);
      Vec3 rate;
      double slope = 0.0;
      if (!descent(f, rate, slope) || !(slope > best_slope)) continue;
      if (rate[(k + 1) % 3] < 0.0 || rate[(k + 2) % 3] < 0.0) continue;  // not into this face
      best_slope = slope;
      best = leave(f, Vec3::Unit(k), rate);
    }
    for (const auto vh : m.vv_range(TriMesh::VertexHandle(v))) {
      const int u = vh.idx();
      const double length = (mesh_.V().row(u).transpose() - x).norm();
      if (!(d_[u] < d_[v]) || !(length > 0.0)) continue;
      const double slope = (d_[v] - d_[u]) / length;
      if (slope > best_slope) best_slope = slope, best = Spot{-1, Vec3::Zero(), u};
    }
    if (best && best->vertex >= 0) {
      const SurfacePoint p = vertex_point(mesh_, best->vertex);
      best = Spot{p.face, p.bary, best->vertex};
    }
    return best;
  }

  const Mesh& mesh_;
  const Eigen::VectorXd& d_;
  std::vector<Piece> pieces_;
  std::vector<std::vector<int>> face_pieces_;
};

}  // namespace

GeodesicPath descent_path(const Mesh& mesh, const Source& source, const DistanceField& field,
                          const SurfacePoint& target) {
  if (field.values.size() != mesh.n_vertices())
    throw InvalidArgument("descent_path: field has " + std::to_string(field.values.size()) +
                          " values, the mesh " + std::to_string(mesh.n_vertices()) + " vertices");
  for (Eigen::Index v = 0; v < field.values.size(); ++v)
    if (std::isnan(field.values[v]))
      throw InvalidArgument("descent_path: field is NaN at vertex " + std::to_string(v));
  validate(source, mesh);
  validate(Source::point(target), mesh);
  Descent walk(mesh, source, field.values);
  const Eigen::Vector3d b = target.bary.cwiseMax(0.0) / target.bary.cwiseMax(0.0).sum();
  const Spot start = walk.spot_of(target.face, b);
  if (!std::isfinite(walk.value(start))) return {};
  GeodesicPath path = walk.trace(start);
  path.points.back() = {target.face, b};
  return path;
}

}  // namespace gics
