// SPDX-License-Identifier: MIT
#include "gics/core/signature/exact_isocontours.h"

#include "gics/core/support/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace gics {
namespace {

/// Bisection steps at most, and the relative width at which a bracket counts as a point.
constexpr int kMaxSteps = 200;
constexpr double kTolerance = 1e-14;

/// A root of g on the bracket [lo, hi], where g(lo) and g(hi) have opposite signs (or one is
/// 0): regula falsi with the Illinois modification, falling back to bisection where a value is
/// not finite (beyond the field's reach), until the bracket is `width` wide.
template <class G>
double bracketed_root(const G& g, double lo, double hi, double g_lo, double g_hi, double width) {
  if (g_lo == 0.0) return lo;
  if (g_hi == 0.0) return hi;
  int side = 0;  // which end stayed put last time (Illinois halves its value)
  for (int step = 0; step < kMaxSteps && std::abs(hi - lo) > width; ++step) {
    double x = 0.5 * (lo + hi);
    if (std::isfinite(g_lo) && std::isfinite(g_hi)) {
      x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
      if (!(x > std::min(lo, hi) && x < std::max(lo, hi))) x = 0.5 * (lo + hi);
    }
    const double gx = g(x);
    if (gx == 0.0) return x;
    if ((gx < 0.0) == (g_lo < 0.0)) {
      lo = x, g_lo = gx;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = x, g_hi = gx;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

/// A face of the mesh with what placing points in it needs.
class FaceFrame {
 public:
  FaceFrame(const Mesh& mesh, int f) : face_(f) {
    for (int k = 0; k < 3; ++k) corner_[k] = mesh.V().row(mesh.F()(f, k)).transpose();
    u_ = corner_[1] - corner_[0];
    v_ = corner_[2] - corner_[0];
    normal_ = u_.cross(v_).normalized();
    const double uu = u_.dot(u_), uv = u_.dot(v_), vv = v_.dot(v_);
    det_ = uu * vv - uv * uv;
  }

  int face() const { return face_; }
  const Eigen::Vector3d& normal() const { return normal_; }

  /// Barycentrics (F() order) of a point of the face's plane; negative outside the face.
  Eigen::Vector3d barycentrics(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d w = x - corner_[0];
    const double uu = u_.dot(u_), uv = u_.dot(v_), vv = v_.dot(v_);
    const double wu = w.dot(u_), wv = w.dot(v_);
    const double s = (vv * wu - uv * wv) / det_, t = (uu * wv - uv * wu) / det_;
    return {1.0 - s - t, s, t};
  }

  /// The surface point of barycentrics b, clamped onto the face (rounding puts points on an
  /// edge a hair outside).
  SurfacePoint at(const Eigen::Vector3d& b) const {
    const Eigen::Vector3d clamped = b.cwiseMax(0.0);
    return {face_, clamped / clamped.sum()};
  }

 private:
  int face_;
  Eigen::Vector3d corner_[3], u_, v_, normal_;
  double det_ = 0.0;
};

/// The faces holding a crossing: the one or two faces of an edge, or the faces around a vertex.
std::vector<int> faces_of(const Mesh& mesh, int on) {
  const TriMesh& m = mesh.halfedges();
  std::vector<int> faces;
  if (on < mesh.n_edges()) {
    const auto e = m.edge_handle(static_cast<unsigned>(on));
    for (int side = 0; side < 2; ++side) {
      const auto f = m.face_handle(m.halfedge_handle(e, static_cast<unsigned>(side)));
      if (f.is_valid()) faces.push_back(f.idx());
    }
  } else {
    for (const auto f : m.vf_range(m.vertex_handle(static_cast<unsigned>(on - mesh.n_edges()))))
      faces.push_back(f.idx());
  }
  return faces;
}

/// A face holding both crossings (consecutive points of a curve always share one).
int common_face(const Mesh& mesh, int a, int b) {
  const std::vector<int> fa = faces_of(mesh, a), fb = faces_of(mesh, b);
  for (const int f : fa)
    if (std::find(fb.begin(), fb.end(), f) != fb.end()) return f;
  throw InvalidArgument("exact_isocontours: consecutive curve points share no face");
}

class Placer {
 public:
  Placer(const Mesh& mesh, const ExactField& field, double radius)
      : mesh_(mesh), field_(field), radius_(radius) {}

  /// The point of edge `on` where the exact distance equals the radius; a vertex crossing
  /// stays the vertex.
  Eigen::Vector3d on_edge(int on, const Eigen::Vector3d& linear) const {
    if (on >= mesh_.n_edges()) return linear;
    const int a = mesh_.E()(on, 0), b = mesh_.E()(on, 1);
    const FaceFrame frame(mesh_, faces_of(mesh_, on).front());
    int la = 0, lb = 0;
    for (int k = 0; k < 3; ++k) {
      if (mesh_.F()(frame.face(), k) == a) la = k;
      if (mesh_.F()(frame.face(), k) == b) lb = k;
    }
    const auto g = [&](double t) {
      Eigen::Vector3d bary = Eigen::Vector3d::Zero();
      bary[la] = 1.0 - t;
      bary[lb] = t;
      return field_.distance_at(frame.at(bary)) - radius_;
    };
    const Eigen::VectorXd& d = field_.vertices().values;
    const double t = bracketed_root(g, 0.0, 1.0, d[a] - radius_, d[b] - radius_, kTolerance);
    const Eigen::Vector3d pa = mesh_.V().row(a).transpose(), pb = mesh_.V().row(b).transpose();
    return (1.0 - t) * pa + t * pb;
  }

  /// `count` − 1 points of the exact level set inside `frame`'s face between p and q (both on
  /// it), appended to `out`; chord points where none is found.
  void inside(const FaceFrame& frame, const Eigen::Vector3d& p, const Eigen::Vector3d& q, int count,
              std::vector<Eigen::Vector3d>& out, int& unplaced) const {
    const Eigen::Vector3d chord = q - p;
    const double length = chord.norm();
    if (!(length > 0.0)) return;
    const Eigen::Vector3d across = frame.normal().cross(chord / length);
    for (int j = 1; j < count; ++j) {
      const Eigen::Vector3d base = p + (static_cast<double>(j) / count) * chord;
      const Eigen::Vector3d b0 = frame.barycentrics(base),
                            step = frame.barycentrics(base + across) - b0;
      // The part of the perpendicular inside the face: b0 + s·step ≥ 0.
      double s_min = -std::numeric_limits<double>::infinity(), s_max = -s_min;
      for (int k = 0; k < 3; ++k) {
        if (step[k] > 0.0) s_min = std::max(s_min, -b0[k] / step[k]);
        if (step[k] < 0.0) s_max = std::min(s_max, -b0[k] / step[k]);
      }
      s_min = std::min(s_min, 0.0);
      s_max = std::max(s_max, 0.0);
      const auto g = [&](double s) {
        return field_.distance_at(frame.at(b0 + s * step)) - radius_;
      };
      double s = 0.0;
      if (nearest_root(g, s_min, s_max, length / (4.0 * count), s))
        out.push_back(base + s * across);
      else {
        out.push_back(base);
        ++unplaced;
      }
    }
  }

 private:
  /// The root of g nearest 0 on [lo, hi] (lo ≤ 0 ≤ hi), found by probing outwards on both
  /// sides from `step`, doubling, and bracketing the first sign change.
  template <class G>
  static bool nearest_root(const G& g, double lo, double hi, double step, double& root) {
    const double g0 = g(0.0);
    if (g0 == 0.0) {
      root = 0.0;
      return true;
    }
    const double width = kTolerance * std::max(hi - lo, step);
    double inner[2] = {0.0, 0.0}, g_inner[2] = {g0, g0};
    bool open[2] = {hi > 0.0, lo < 0.0};
    for (double reach = step; open[0] || open[1]; reach *= 2.0) {
      for (int side = 0; side < 2; ++side) {
        if (!open[side]) continue;
        const double limit = side == 0 ? hi : lo;
        double x = side == 0 ? reach : -reach;
        if (std::abs(x) >= std::abs(limit)) {
          x = limit;
          open[side] = false;
        }
        const double gx = g(x);
        if (gx == 0.0 || (std::isfinite(gx) && (gx < 0.0) != (g0 < 0.0)) ||
            (!std::isfinite(gx) && g0 < 0.0)) {
          root = bracketed_root(g, inner[side], x, g_inner[side], gx, width);
          return true;
        }
        inner[side] = x;
        g_inner[side] = gx;
      }
    }
    return false;
  }

  const Mesh& mesh_;
  const ExactField& field_;
  double radius_;
};

}  // namespace

ExactIsocontours exact_isocontours(const Mesh& mesh, const ExactField& field, double radius,
                                   int subdivisions) {
  if (!std::isfinite(radius))
    throw InvalidArgument("isocontour radius must be a finite number, got " +
                          std::to_string(radius));
  if (subdivisions < 1)
    throw InvalidArgument("exact_isocontours: subdivisions must be ≥ 1, got " +
                          std::to_string(subdivisions));
  const Isocontours linear = isocontours(mesh, field.vertices().values, radius);
  const Placer placer(mesh, field, radius);
  ExactIsocontours result;
  result.contours.radius = radius;
  for (const IsoCurve& curve : linear.curves) {
    const std::size_t n = curve.points.size();
    std::vector<Eigen::Vector3d> exact(n);
    for (std::size_t i = 0; i < n; ++i) exact[i] = placer.on_edge(curve.on[i], curve.points[i]);
    IsoCurve out;
    out.closed = curve.closed;
    const std::size_t pieces = curve.closed ? n : n - 1;
    for (std::size_t i = 0; i < n; ++i) {
      out.points.push_back(exact[i]);
      if (i >= pieces) continue;
      const std::size_t j = (i + 1) % n;
      const FaceFrame frame(mesh, common_face(mesh, curve.on[i], curve.on[j]));
      placer.inside(frame, exact[i], exact[j], subdivisions, out.points, result.unplaced);
    }
    result.contours.length += out.length();
    result.contours.curves.push_back(std::move(out));
  }
  return result;
}

}  // namespace gics
