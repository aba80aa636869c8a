// SPDX-License-Identifier: MIT
// ExactField: the exact distance anywhere on the surface from the windows of one solve.
#include "exact_layout.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace gics {
namespace detail {

std::vector<FacePiece> faces_holding(const ExactLayout& layout, const FacePiece& piece) {
  std::vector<FacePiece> out{piece};
  const int h0 = layout.face_halfedge[static_cast<std::size_t>(piece.face)];
  for (int g = h0, k = 0; k < 3; ++k, g = layout.he(g).next) {
    const int apex = (k + 2) % 3;  // halfedge k runs from corner k to corner k + 1
    if (piece.a[apex] != 0.0 || piece.b[apex] != 0.0) continue;
    const int other = layout.he(g).opposite, face = layout.face_of[static_cast<std::size_t>(other)];
    if (face < 0) continue;
    // Re-express the barycentrics in the neighbour's corner order.
    const int from = layout.he(g).from, to = layout.he(g).to;
    FacePiece across{face, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    for (int o = layout.face_halfedge[static_cast<std::size_t>(face)], j = 0; j < 3;
         ++j, o = layout.he(o).next) {
      const int v = layout.he(o).from;
      if (v == from) across.a[j] = piece.a[k], across.b[j] = piece.b[k];
      if (v == to) across.a[j] = piece.a[(k + 1) % 3], across.b[j] = piece.b[(k + 1) % 3];
    }
    out.push_back(across);
  }
  return out;
}

}  // namespace detail

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A ray may cross its window's interval this far (relative to the edge) outside it: the path
/// it stands for bends by a negligible angle, so its length is off by far less than rounding.
constexpr double kSlack = 1e-12;

double segment_distance(const Eigen::Vector2d& x, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d t = b - a;
  const double len2 = t.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((x - a).dot(t) / len2, 0.0, 1.0) : 0.0;
  return (x - (a + s * t)).norm();
}

}  // namespace

double ExactField::distance_at(const SurfacePoint& p) const {
  GICS_CHECK(data_ != nullptr, "ExactField used before ExactSolver::solve_field filled it");
  const detail::ExactFieldData& data = *data_;
  const detail::ExactLayout& layout = *data.layout;
  const auto n_faces = static_cast<int>(layout.face_halfedge.size());
  if (p.face < 0 || p.face >= n_faces)
    throw InvalidArgument("ExactField::distance_at: face " + std::to_string(p.face) +
                          " out of range (mesh has " + std::to_string(n_faces) + " faces)");
  if (!p.bary.allFinite() || p.bary.minCoeff() < -1e-12 || std::abs(p.bary.sum() - 1.0) > 1e-6)
    throw InvalidArgument("ExactField::distance_at: barycentrics on face " +
                          std::to_string(p.face) + " must be finite, non-negative and sum to 1");
  const Eigen::Vector3d b = p.bary.cwiseMax(0.0) / p.bary.cwiseMax(0.0).sum();
  double best = kInf;
  const int h0 = layout.face_halfedge[static_cast<std::size_t>(p.face)];
  for (int g = h0, k = 0; k < 3; ++k, g = layout.he(g).next) {
    const detail::Halfedge& e = layout.he(g);
    const Eigen::Vector2d x = detail::in_frame(e, k, b);
    // Through the corner `from` (a pseudo-source, or the vertex itself).
    best = std::min(best, data.vertex_distance[e.from] + x.norm());
    // Through the windows that enter the face across this edge and see x.
    const double slack = kSlack * e.length;
    const auto first = static_cast<std::size_t>(data.window_offsets[static_cast<std::size_t>(g)]),
               last =
                   static_cast<std::size_t>(data.window_offsets[static_cast<std::size_t>(g) + 1]);
    for (std::size_t i = first; i < last; ++i) {
      const detail::FieldWindow& w = data.windows[i];
      const double cross_at =
          w.line ? x.x() - x.y() * w.sx / w.sy : w.sx + (x.x() - w.sx) * (-w.sy) / (x.y() - w.sy);
      if (!(cross_at >= w.b0 - slack && cross_at <= w.b1 + slack)) continue;
      best = std::min(best, w.line ? w.sigma + w.sx * x.x() + w.sy * x.y()
                                   : w.sigma + std::hypot(x.x() - w.sx, x.y() - w.sy));
    }
  }
  // Source pieces inside the face: straight segments in its plane.
  const auto range = std::equal_range(
      data.pieces.begin(), data.pieces.end(), detail::FacePiece{p.face, {}, {}},
      [](const detail::FacePiece& l, const detail::FacePiece& r) { return l.face < r.face; });
  const detail::Halfedge& e0 = layout.he(h0);
  const Eigen::Vector2d x0 = detail::in_frame(e0, 0, b);
  for (auto it = range.first; it != range.second; ++it)
    best = std::min(
        best, segment_distance(x0, detail::in_frame(e0, 0, it->a), detail::in_frame(e0, 0, it->b)));
  return best > layout.options.max_radius ? kInf : best;
}

std::size_t ExactField::window_count() const {
  return data_ ? data_->windows.size() : 0;
}

}  // namespace gics
