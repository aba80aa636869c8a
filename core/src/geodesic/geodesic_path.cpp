// SPDX-License-Identifier: MIT
// exact_path: shortest paths traced back through the windows an ExactField keeps; and
// geodesic_paths, one solve and a path to each target.
#include "gics/core/geodesic/geodesic_path.h"

#include "exact_layout.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace gics {
namespace {

using Vec2 = Eigen::Vector2d;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A window's ray may cross its interval this far (relative to the edge) outside it, as in
/// ExactField::distance_at.
constexpr double kSlack = 1e-12;
/// A barycentric this small (or this close to 1) puts the walk on an edge (a vertex): the
/// point moves by ~1e-12 of an edge, far below the tolerance on the length.
constexpr double kSnap = 1e-12;

/// Where the walk stands: a point of a face, or a vertex (vertex ≥ 0, face one of its own).
struct Spot {
  int face = -1;
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();
  int vertex = -1;
};

/// The cheapest way back from a spot: to a window's edge crossing, a corner or a source piece.
struct Move {
  enum class Kind { none, window, corner, piece } kind = Kind::none;
  double value = kInf;  ///< the candidate's distance at the spot
  double step = 0.0;    ///< the length of the straight piece to where it leads
  Spot to;
};

class Tracer {
 public:
  explicit Tracer(const detail::ExactFieldData& data) : data_(data), layout_(*data.layout) {}

  /// The spot of a cleaned surface point: a vertex when one barycentric is 1.
  Spot spot_of(int face, Eigen::Vector3d b) const {
    for (int k = 0; k < 3; ++k)
      if (b[k] < kSnap) b[k] = 0.0;
    b /= b.sum();
    for (int k = 0; k < 3; ++k)
      if (b[k] > 1.0 - kSnap) return vertex_spot(corner(face, k));
    return {face, b, -1};
  }

  GeodesicPath trace(const Spot& target) {
    GeodesicPath path;
    path.exact = true;
    std::vector<Spot> spots{target};
    double length = 0.0;
    // Every move lowers the distance by its step; the walk crosses each face a few times at
    // most, so the bound is only a guard against a bug.
    const std::size_t limit = 8 * layout_.face_halfedge.size() + 64;
    for (;;) {
      const Spot& at = spots.back();
      if (at.vertex >= 0 && data_.vertex_distance[at.vertex] == 0.0) break;  // on the source
      const Move move = cheapest(at);
      GICS_CHECK(move.kind != Move::Kind::none && std::isfinite(move.value),
                 "exact_path: a reached point has no way back to the source");
      length += move.step;
      if (move.kind != Move::Kind::piece || move.step > 0.0) spots.push_back(move.to);
      if (move.kind == Move::Kind::piece) break;
      GICS_CHECK(spots.size() < limit, "exact_path: the walk back does not reach the source");
    }
    path.length = length;
    path.points.reserve(spots.size());
    for (auto it = spots.rbegin(); it != spots.rend(); ++it)
      path.points.push_back({it->face, it->bary});
    return path;
  }

 private:
  const detail::Halfedge& he(int h) const { return layout_.he(h); }
  int corner(int face, int k) const {
    int h = layout_.face_halfedge[static_cast<std::size_t>(face)];
    for (int i = 0; i < k; ++i) h = he(h).next;
    return he(h).from;
  }

  Spot vertex_spot(int v) const {
    const auto first = layout_.out_offsets[static_cast<std::size_t>(v)],
               last = layout_.out_offsets[static_cast<std::size_t>(v) + 1];
    for (int i = first; i < last; ++i) {
      const int h = layout_.out_halfedges[static_cast<std::size_t>(i)];
      const int face = layout_.face_of[static_cast<std::size_t>(h)];
      if (face < 0) continue;
      Spot s{face, Eigen::Vector3d::Zero(), v};
      for (int k = 0; k < 3; ++k)
        if (corner(face, k) == v) s.bary[k] = 1.0;
      return s;
    }
    GICS_CHECK(false, "exact_path: vertex without a face");
  }

  /// The point at fraction t along halfedge h (from its from-vertex), as a spot of the face
  /// across h (where the walk goes on); a vertex when t is within kSnap of an end.
  Spot crossing(int h, double t) const {
    if (t <= kSnap) return vertex_spot(he(h).from);
    if (t >= 1.0 - kSnap) return vertex_spot(he(h).to);
    const int opposite = he(h).opposite;
    const int face = layout_.face_of[static_cast<std::size_t>(opposite)];
    const int side = face >= 0 ? opposite : h;  // on the boundary: stay in h's own face
    const int f = layout_.face_of[static_cast<std::size_t>(side)];
    Spot s{f, Eigen::Vector3d::Zero(), -1};
    const double from_share = side == h ? 1.0 - t : t;  // at he(side).from
    for (int g = layout_.face_halfedge[static_cast<std::size_t>(f)], k = 0; k < 3;
         ++k, g = he(g).next)
      if (g == side) s.bary[k] = from_share, s.bary[(k + 1) % 3] = 1.0 - from_share;
    return s;
  }

  /// Every face holding the spot with its barycentrics there.
  std::vector<std::pair<int, Eigen::Vector3d>> holding(const Spot& s) const {
    std::vector<std::pair<int, Eigen::Vector3d>> out;
    if (s.vertex >= 0) {
      const auto first = layout_.out_offsets[static_cast<std::size_t>(s.vertex)],
                 last = layout_.out_offsets[static_cast<std::size_t>(s.vertex) + 1];
      for (int i = first; i < last; ++i) {
        const int h = layout_.out_halfedges[static_cast<std::size_t>(i)];
        const int face = layout_.face_of[static_cast<std::size_t>(h)];
        if (face < 0) continue;
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k)
          if (corner(face, k) == s.vertex) b[k] = 1.0;
        out.emplace_back(face, b);
      }
      return out;
    }
    out.emplace_back(s.face, s.bary);
    for (int g = layout_.face_halfedge[static_cast<std::size_t>(s.face)], k = 0; k < 3;
         ++k, g = he(g).next) {
      if (s.bary[(k + 2) % 3] != 0.0) continue;  // not on halfedge k
      const int opposite = he(g).opposite,
                face = layout_.face_of[static_cast<std::size_t>(opposite)];
      if (face < 0) continue;
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (int o = layout_.face_halfedge[static_cast<std::size_t>(face)], j = 0; j < 3;
           ++j, o = he(o).next) {
        if (he(o).from == he(g).from) b[j] = s.bary[k];
        if (he(o).from == he(g).to) b[j] = s.bary[(k + 1) % 3];
      }
      out.emplace_back(face, b);
    }
    return out;
  }

  /// The cheapest candidate over the faces holding the spot that leads somewhere else (a
  /// window whose crossing is the spot itself, or the spot's own corner, is no way back).
  Move cheapest(const Spot& spot) const {
    Move best;
    const auto consider = [&best](Move m) {
      if (m.value < best.value) best = std::move(m);
    };
    for (const auto& [f, b] : holding(spot)) {
      const int h0 = layout_.face_halfedge[static_cast<std::size_t>(f)];
      for (int g = h0, k = 0; k < 3; ++k, g = he(g).next) {
        const detail::Halfedge& e = he(g);
        const double tiny = kSnap * e.length;
        const Vec2 x = detail::in_frame(e, k, b);
        // Straight to the corner `from`.
        if (x.norm() > tiny)
          consider({Move::Kind::corner, data_.vertex_distance[e.from] + x.norm(), x.norm(),
                    vertex_spot(e.from)});
        // Back along the ray of a window entering the face across this edge.
        const double slack = kSlack * e.length;
        const auto first =
                       static_cast<std::size_t>(data_.window_offsets[static_cast<std::size_t>(g)]),
                   last = static_cast<std::size_t>(
                       data_.window_offsets[static_cast<std::size_t>(g) + 1]);
        for (std::size_t i = first; i < last; ++i) {
          const detail::FieldWindow& w = data_.windows[i];
          const double cross_at = w.line ? x.x() - x.y() * w.sx / w.sy
                                         : w.sx + (x.x() - w.sx) * (-w.sy) / (x.y() - w.sy);
          if (!(cross_at >= w.b0 - slack && cross_at <= w.b1 + slack)) continue;
          const double value = w.line ? w.sigma + w.sx * x.x() + w.sy * x.y()
                                      : w.sigma + std::hypot(x.x() - w.sx, x.y() - w.sy);
          if (!(value < best.value)) continue;
          const double c = std::clamp(cross_at, 0.0, e.length);
          const double step = std::hypot(x.x() - c, x.y());
          if (!(step > tiny)) continue;
          consider({Move::Kind::window, value, step, crossing(g, c / e.length)});
        }
      }
      // A source piece inside the face: straight to its nearest point, the end of the walk.
      const auto range = std::equal_range(
          data_.pieces.begin(), data_.pieces.end(), detail::FacePiece{f, {}, {}},
          [](const detail::FacePiece& l, const detail::FacePiece& r) { return l.face < r.face; });
      const detail::Halfedge& e0 = he(h0);
      const Vec2 x0 = detail::in_frame(e0, 0, b);
      for (auto it = range.first; it != range.second; ++it) {
        const Vec2 a = detail::in_frame(e0, 0, it->a), t = detail::in_frame(e0, 0, it->b) - a;
        const double len2 = t.squaredNorm();
        const double s = len2 > 0.0 ? std::clamp((x0 - a).dot(t) / len2, 0.0, 1.0) : 0.0;
        const double step = (x0 - (a + s * t)).norm();
        if (step < best.value)
          consider({Move::Kind::piece, step, step, spot_of(f, (1.0 - s) * it->a + s * it->b)});
      }
    }
    return best;
  }

  const detail::ExactFieldData& data_;
  const detail::ExactLayout& layout_;
};

void check_target(const SurfacePoint& p, int n_faces, const char* where) {
  if (p.face < 0 || p.face >= n_faces)
    throw InvalidArgument(std::string(where) + ": target face " + std::to_string(p.face) +
                          " out of range (mesh has " + std::to_string(n_faces) + " faces)");
  if (!p.bary.allFinite() || p.bary.minCoeff() < -1e-12 || std::abs(p.bary.sum() - 1.0) > 1e-6)
    throw InvalidArgument(std::string(where) + ": target barycentrics on face " +
                          std::to_string(p.face) + " must be finite, non-negative and sum to 1");
}

}  // namespace

GeodesicPath exact_path(const ExactField& field, const SurfacePoint& target) {
  GICS_CHECK(field.data_ != nullptr, "exact_path: ExactField not filled by solve_field");
  const detail::ExactFieldData& data = *field.data_;
  check_target(target, static_cast<int>(data.layout->face_halfedge.size()), "exact_path");
  Tracer tracer(data);
  const Eigen::Vector3d b = target.bary.cwiseMax(0.0) / target.bary.cwiseMax(0.0).sum();
  const Spot start = tracer.spot_of(target.face, b);
  if (!std::isfinite(field.distance_at({target.face, b}))) return {};
  GeodesicPath path = tracer.trace(start);
  path.points.back() = {target.face, b};  // the target as given, not snapped
  return path;
}

std::vector<GeodesicPath> geodesic_paths(const GeodesicSolver& solver, const Source& source,
                                         std::span<const SurfacePoint> targets,
                                         const Progress& progress) {
  const Mesh& mesh = solver.mesh();
  validate(source, mesh);
  for (const SurfacePoint& t : targets) check_target(t, mesh.n_faces(), "geodesic_paths");
  std::vector<GeodesicPath> paths;
  paths.reserve(targets.size());
  if (const auto* exact = dynamic_cast<const ExactSolver*>(&solver)) {
    const ExactField field = exact->solve_field(source, progress);
    for (const SurfacePoint& t : targets) paths.push_back(exact_path(field, t));
  } else {
    const DistanceField field = solver.solve(source, progress);
    for (const SurfacePoint& t : targets) paths.push_back(descent_path(mesh, source, field, t));
  }
  return paths;
}

Eigen::MatrixX3d path_positions(const Mesh& mesh, const GeodesicPath& path) {
  Eigen::MatrixX3d out(static_cast<Eigen::Index>(path.points.size()), 3);
  for (std::size_t i = 0; i < path.points.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = position(mesh, path.points[i]).transpose();
  return out;
}

}  // namespace gics
