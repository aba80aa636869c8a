// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/laplacian.h"

#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace gics {
namespace {

/// Area of face f, validated: finite lengths that satisfy the triangle inequality strictly.
double checked_area(const EdgeLengthMesh& mesh, Eigen::Index f) {
  const Eigen::Vector3d l = mesh.lengths.row(f);
  const double area = l.allFinite() ? triangle_area(l[0], l[1], l[2]) : 0.0;
  if (!(area > 0.0))
    throw MeshError("face " + std::to_string(f) +
                    " has edge lengths that do not form a triangle (degenerate or non-finite)");
  return area;
}

void check_shapes(const EdgeLengthMesh& mesh) {
  if (mesh.F.rows() != mesh.lengths.rows())
    throw InvalidArgument("edge-length mesh: F has " + std::to_string(mesh.F.rows()) +
                          " rows but lengths has " + std::to_string(mesh.lengths.rows()));
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.n_vertices))
    throw InvalidArgument("edge-length mesh: a corner id is outside [0, " +
                          std::to_string(mesh.n_vertices) + ")");
}

}  // namespace

EdgeLengthMesh edge_length_mesh(const Mesh& mesh) {
  EdgeLengthMesh out;
  out.n_vertices = mesh.n_vertices();
  out.F = mesh.F();
  out.lengths.resize(mesh.n_faces(), 3);
  for (Eigen::Index f = 0; f < mesh.F().rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F()(f, (k + 1) % 3), b = mesh.F()(f, (k + 2) % 3);
      out.lengths(f, k) = (mesh.V().row(a) - mesh.V().row(b)).norm();
    }
  return out;
}

double triangle_area(double a, double b, double c) {
  // Kahan, "Miscalculating area and angles of a needle-like triangle": sort a >= b >= c.
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0.0 ? 0.25 * std::sqrt(p) : 0.0;
}

Eigen::Vector3d corner_cotangents(const Eigen::Vector3d& l) {
  const double area = triangle_area(l[0], l[1], l[2]);
  const Eigen::Vector3d sq = l.cwiseProduct(l);
  Eigen::Vector3d cot;
  for (int k = 0; k < 3; ++k) cot[k] = (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]) / (4.0 * area);
  return cot;
}

Eigen::SparseMatrix<double> cotan_laplacian(const EdgeLengthMesh& mesh) {
  check_shapes(mesh);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(mesh.F.rows()) * 12);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    checked_area(mesh, f);
    const Eigen::Vector3d cot = corner_cotangents(mesh.lengths.row(f));
    for (int k = 0; k < 3; ++k) {
      // Corner k is opposite the edge (i, j).
      const int i = mesh.F(f, (k + 1) % 3), j = mesh.F(f, (k + 2) % 3);
      const double w = 0.5 * cot[k];
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> L(mesh.n_vertices, mesh.n_vertices);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

Eigen::VectorXd lumped_mass(const EdgeLengthMesh& mesh) {
  check_shapes(mesh);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(mesh.n_vertices);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const double third = checked_area(mesh, f) / 3.0;
    for (int k = 0; k < 3; ++k) mass[mesh.F(f, k)] += third;
  }
  return mass;
}

Eigen::VectorXd edge_cotan_weights(const Mesh& mesh) {
  const TriMesh& m = mesh.halfedges();
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(mesh.n_edges());
  for (const auto heh : m.halfedges()) {
    if (m.is_boundary(heh)) continue;
    // The corner opposite this halfedge is the tip of its next halfedge.
    const auto next = m.next_halfedge_handle(heh);
    const auto& a = m.point(m.from_vertex_handle(heh));
    const auto& b = m.point(m.to_vertex_handle(heh));
    const auto& c = m.point(m.to_vertex_handle(next));
    const Eigen::Vector3d l((b - c).norm(), (a - c).norm(), (a - b).norm());
    weights[m.edge_handle(heh).idx()] += 0.5 * corner_cotangents(l)[2];
  }
  return weights;
}

}  // namespace gics
