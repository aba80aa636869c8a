// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/laplacian.h"

#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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
  // Assembled column by column, without triplets: every face gives each of its corners two
  // off-diagonal contributions (the opposite corners), summed per neighbour in face order;
  // the diagonal is the sum of a column's weights. Both entries of an edge see the same faces
  // in the same order, so L is exactly symmetric.
  const int n = mesh.n_vertices;
  const Eigen::Index n_faces = mesh.F.rows();
  std::vector<int> first(static_cast<size_t>(n) + 1, 0);
  for (Eigen::Index f = 0; f < n_faces; ++f)
    for (int k = 0; k < 3; ++k) first[static_cast<size_t>(mesh.F(f, k)) + 1] += 2;
  for (int v = 0; v < n; ++v) first[static_cast<size_t>(v) + 1] += first[static_cast<size_t>(v)];
  struct Entry {
    int row;
    double value;
  };
  std::vector<Entry> entries(static_cast<size_t>(first.back()));
  std::vector<int> next(first.begin(), first.end() - 1);
  for (Eigen::Index f = 0; f < n_faces; ++f) {
    checked_area(mesh, f);
    const Eigen::Vector3d cot = corner_cotangents(mesh.lengths.row(f));
    for (int k = 0; k < 3; ++k) {
      // Corner k is opposite the edge (i, j).
      const int i = mesh.F(f, (k + 1) % 3), j = mesh.F(f, (k + 2) % 3);
      const double w = 0.5 * cot[k];
      entries[static_cast<size_t>(next[static_cast<size_t>(j)]++)] = {i, w};
      entries[static_cast<size_t>(next[static_cast<size_t>(i)]++)] = {j, w};
    }
  }
  std::vector<int> outer(static_cast<size_t>(n) + 1, 0), inner;
  std::vector<double> values;
  inner.reserve(entries.size() / 2 + static_cast<size_t>(n));
  values.reserve(inner.capacity());
  for (int v = 0; v < n; ++v) {
    Entry* begin = entries.data() + first[static_cast<size_t>(v)];
    Entry* end = entries.data() + first[static_cast<size_t>(v) + 1];
    // A stable sort by row keeps each neighbour's contributions in face order.
    std::stable_sort(begin, end, [](const Entry& a, const Entry& b) { return a.row < b.row; });
    if (begin == end) {  // a vertex no face uses: an empty column
      outer[static_cast<size_t>(v) + 1] = static_cast<int>(inner.size());
      continue;
    }
    double diagonal = 0.0;
    size_t diagonal_slot = SIZE_MAX;
    const auto place_diagonal = [&] {
      diagonal_slot = inner.size();
      inner.push_back(v);
      values.push_back(0.0);  // filled once the column's weights are summed
    };
    for (Entry* e = begin; e != end;) {
      double sum = 0.0;
      const int row = e->row;
      for (; e != end && e->row == row; ++e) sum += e->value;
      if (row == v) continue;  // an intrinsic self-edge: its terms cancel
      diagonal += sum;
      if (diagonal_slot == SIZE_MAX && row > v) place_diagonal();
      inner.push_back(row);
      values.push_back(-sum);
    }
    if (diagonal_slot == SIZE_MAX) place_diagonal();
    values[diagonal_slot] = diagonal;
    outer[static_cast<size_t>(v) + 1] = static_cast<int>(inner.size());
  }
  const Eigen::Map<const Eigen::SparseMatrix<double>> map(
      n, n, static_cast<Eigen::Index>(inner.size()), outer.data(), inner.data(), values.data());
  return Eigen::SparseMatrix<double>(map);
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
