// SPDX-License-Identifier: MIT
#include "gics/core/applications/curvature.h"

#include "gics/core/support/error.h"

#include <Eigen/Dense>

#include <cmath>
#include <string>
#include <vector>

namespace gics {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d row(const Eigen::MatrixX3d& m, int i) {
  return m.row(i).transpose();
}

/// The rotation taking unit vector a to unit vector b about their common perpendicular
/// (identity when they coincide; the half-turn about a perpendicular axis when opposite).
Matrix3d rotation_between(const Vector3d& a, const Vector3d& b) {
  const Vector3d v = a.cross(b);
  const double c = a.dot(b);
  if (c <= -1.0 + 1e-12) {
    Vector3d axis = a.unitOrthogonal();
    return 2.0 * axis * axis.transpose() - Matrix3d::Identity();
  }
  Matrix3d vx;
  vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return Matrix3d::Identity() + vx + vx * vx / (1.0 + c);
}

Eigen::MatrixX3d vertex_normals(const Mesh& mesh) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(mesh.n_vertices(), 3);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Vector3d p0 = row(V, F(f, 0)), p1 = row(V, F(f, 1)), p2 = row(V, F(f, 2));
    const Vector3d p[3] = {p0, p1, p2};
    for (int k = 0; k < 3; ++k) {
      // Max 1999: the face normal weighted by sin(angle) / (|e1| |e2|), exact for vertices on a
      // sphere (as Rusinkiewicz 2004 uses).
      const Vector3d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      N.row(F(f, k)) += (e1.cross(e2) / (e1.squaredNorm() * e2.squaredNorm())).transpose();
    }
  }
  for (int v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0.0) N.row(v) /= len;
  }
  return N;
}

/// Per-vertex 3×3 curvature tensors (symmetric, in the tangent plane), Rusinkiewicz 2004.
std::vector<Matrix3d> vertex_tensors(const Mesh& mesh, const Eigen::MatrixX3d& N) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  std::vector<Matrix3d> T(mesh.n_vertices(), Matrix3d::Zero());
  std::vector<double> weight(mesh.n_vertices(), 0.0);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    Vector3d p[3], n[3], e[3];
    for (int k = 0; k < 3; ++k) p[k] = row(V, F(f, k)), n[k] = row(N, F(f, k));
    for (int k = 0; k < 3; ++k) e[k] = p[(k + 2) % 3] - p[(k + 1) % 3];  // opposite corner k
    const Vector3d nf = e[0].cross(e[1]).normalized();
    const Vector3d t = e[0].normalized();
    const Vector3d b = nf.cross(t);
    // Least squares for II = [a b; b c] in the frame (t, b): II·(e·t, e·b) = (dn·t, dn·b).
    Matrix3d w = Matrix3d::Zero();
    Vector3d m = Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const double u = e[k].dot(t), v = e[k].dot(b);
      const Vector3d dn = n[(k + 2) % 3] - n[(k + 1) % 3];
      const double dnu = dn.dot(t), dnv = dn.dot(b);
      w(0, 0) += u * u;
      w(0, 1) += u * v;
      w(2, 2) += v * v;
      m += Vector3d(dnu * u, dnu * v + dnv * u, dnv * v);
    }
    w(1, 1) = w(0, 0) + w(2, 2);
    w(1, 2) = w(0, 1);
    w(1, 0) = w(0, 1);
    w(2, 1) = w(1, 2);
    const Vector3d abc = w.ldlt().solve(m);
    const Matrix3d face_tensor = abc[0] * t * t.transpose() +
                                 abc[1] * (t * b.transpose() + b * t.transpose()) +
                                 abc[2] * b * b.transpose();
    const double area = mesh.face_areas()[f] / 3.0;
    for (int k = 0; k < 3; ++k) {
      const Matrix3d R = rotation_between(nf, n[k]);
      T[F(f, k)] += area * R * face_tensor * R.transpose();
      weight[F(f, k)] += area;
    }
  }
  for (std::size_t v = 0; v < T.size(); ++v)
    if (weight[v] > 0.0) T[v] /= weight[v];
  return T;
}

void smooth(const Mesh& mesh, const Eigen::MatrixX3d& N, std::vector<Matrix3d>& T) {
  const TriMesh& m = mesh.halfedges();
  const auto& area = mesh.vertex_areas();
  std::vector<Matrix3d> out(T.size());
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const Vector3d nv = row(N, v);
    Matrix3d sum = area[v] * T[v];
    double w = area[v];
    for (const auto vh : m.vv_range(TriMesh::VertexHandle(v))) {
      const int j = vh.idx();
      const Matrix3d R = rotation_between(row(N, j), nv);
      sum += area[j] * R * T[j] * R.transpose();
      w += area[j];
    }
    out[v] = w > 0.0 ? Matrix3d(sum / w) : T[v];
  }
  T.swap(out);
}

}  // namespace

void check_curvature_options(const CurvatureOptions& options) {
  if (options.smoothing < 0 || options.smoothing > CurvatureOptions::kMaxSmoothing)
    throw InvalidArgument("curvature smoothing must be 0 to " +
                          std::to_string(CurvatureOptions::kMaxSmoothing) + " rounds, got " +
                          std::to_string(options.smoothing));
}

Curvature principal_curvatures(const Mesh& mesh, const CurvatureOptions& options) {
  check_curvature_options(options);
  Curvature c;
  c.normals = vertex_normals(mesh);
  std::vector<Matrix3d> T = vertex_tensors(mesh, c.normals);
  for (int round = 0; round < options.smoothing; ++round) smooth(mesh, c.normals, T);
  const int n = mesh.n_vertices();
  c.k_max = c.k_min = Eigen::VectorXd::Zero(n);
  c.d_max = c.d_min = Eigen::MatrixX3d::Zero(n, 3);
  for (int v = 0; v < n; ++v) {
    const Vector3d nv = row(c.normals, v);
    if (nv.squaredNorm() == 0.0) continue;  // unreferenced
    const Vector3d u = nv.unitOrthogonal(), w = nv.cross(u);
    Eigen::Matrix2d M;
    M << u.dot(T[v] * u), u.dot(T[v] * w), w.dot(T[v] * u), w.dot(T[v] * w);
    M(0, 1) = M(1, 0) = 0.5 * (M(0, 1) + M(1, 0));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
    c.k_min[v] = eig.eigenvalues()[0];
    c.k_max[v] = eig.eigenvalues()[1];
    const Eigen::Vector2d a = eig.eigenvectors().col(1);
    const Vector3d d = (a[0] * u + a[1] * w).normalized();
    c.d_max.row(v) = d.transpose();
    c.d_min.row(v) = nv.cross(d).transpose();
  }
  return c;
}

Eigen::MatrixX3d vertex_gradient(const Mesh& mesh, const Eigen::VectorXd& values,
                                 const Eigen::MatrixX3d& normals) {
  if (values.size() != mesh.n_vertices() || normals.rows() != mesh.n_vertices())
    throw InvalidArgument("vertex_gradient: expected " + std::to_string(mesh.n_vertices()) +
                          " values and normals, got " + std::to_string(values.size()) + " and " +
                          std::to_string(normals.rows()));
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  Eigen::MatrixX3d G = Eigen::MatrixX3d::Zero(mesh.n_vertices(), 3);
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (int f = 0; f < mesh.n_faces(); ++f) {
    Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = row(V, F(f, k));
    const Vector3d cross = (p[1] - p[0]).cross(p[2] - p[0]);
    const double twice_area = cross.norm();
    const Vector3d nf = cross / twice_area;
    Vector3d g = Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      g += values[F(f, k)] * nf.cross(p[(k + 2) % 3] - p[(k + 1) % 3]) / twice_area;
    const double area = 0.5 * twice_area;
    for (int k = 0; k < 3; ++k) {
      G.row(F(f, k)) += area * g.transpose();
      weight[F(f, k)] += area;
    }
  }
  for (int v = 0; v < G.rows(); ++v) {
    if (weight[v] == 0.0) continue;
    const Vector3d n = row(normals, v);
    Vector3d g = row(G, v) / weight[v];
    G.row(v) = (g - g.dot(n) * n).transpose();
  }
  return G;
}

Extremality extremality(const Mesh& mesh, const Curvature& c) {
  const Eigen::MatrixX3d g_max = vertex_gradient(mesh, c.k_max, c.normals);
  const Eigen::MatrixX3d g_min = vertex_gradient(mesh, c.k_min, c.normals);
  return {g_max.cwiseProduct(c.d_max).rowwise().sum(), g_min.cwiseProduct(c.d_min).rowwise().sum()};
}

}  // namespace gics
