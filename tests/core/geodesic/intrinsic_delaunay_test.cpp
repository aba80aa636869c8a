// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/intrinsic_delaunay.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"

#include <gtest/gtest.h>

namespace gics {
namespace {

constexpr double tolerance = 1e-10;

/// A plane patch sheared by x += shear·y: long, obtuse triangles, far from Delaunay.
Mesh skewed_patch(double shear) {
  const Mesh flat = procedural::plane_patch(2.0, 1.0, 12, 8, 0.2, 11);
  Eigen::MatrixX3d V = flat.V();
  V.col(0) += shear * V.col(1);
  return make_mesh(V, flat.F(), "skewed");
}

void expect_delaunay(const IntrinsicTriangulation& idt) {
  for (Eigen::Index e = 0; e < idt.edge_weights.size(); ++e)
    if (!idt.boundary[e]) {
      EXPECT_GE(idt.edge_weights[e], -tolerance) << "edge " << e;
    }
}

TEST(IntrinsicDelaunay, FlipsUntilEveryInteriorEdgeIsDelaunay) {
  for (const Mesh& mesh : {skewed_patch(3.0), procedural::plane_patch(1.0, 1.0, 15, 15, 0.45, 2)}) {
    const Eigen::VectorXd before = edge_cotan_weights(mesh);
    ASSERT_LT(before.minCoeff(), -tolerance) << "fixture should not be Delaunay";
    const IntrinsicTriangulation idt = intrinsic_delaunay(mesh);
    EXPECT_GT(idt.flips, 0);
    expect_delaunay(idt);
  }
}

TEST(IntrinsicDelaunay, PreservesCountsBoundaryAndArea) {
  const Mesh mesh = skewed_patch(2.5);
  const IntrinsicTriangulation idt = intrinsic_delaunay(mesh);
  EXPECT_EQ(idt.edges.rows(), mesh.n_edges());
  EXPECT_EQ(idt.edge_lengths.size(), mesh.n_edges());
  EXPECT_EQ(idt.triangles.F.rows(), mesh.n_faces());
  EXPECT_EQ(idt.triangles.n_vertices, mesh.n_vertices());
  // Boundary edges never flip: same endpoints and length as the input edge of that id.
  for (int e = 0; e < mesh.n_edges(); ++e) {
    const bool on_boundary =
        mesh.halfedges().is_boundary(mesh.halfedges().edge_handle(static_cast<unsigned>(e)));
    ASSERT_EQ(idt.boundary[e], on_boundary);
    if (on_boundary) {
      EXPECT_DOUBLE_EQ(idt.edge_lengths[e], mesh.edge_lengths()[e]);
    }
  }
  // Flips re-cut quads: the total area is unchanged.
  EXPECT_NEAR(lumped_mass(idt.triangles).sum(), mesh.total_area(), 1e-12 * mesh.total_area());
}

TEST(IntrinsicDelaunay, LaplacianOfTheFlatMetricStillReproducesLinearFunctions) {
  const Mesh mesh = skewed_patch(3.0);
  const IntrinsicTriangulation idt = intrinsic_delaunay(mesh);
  ASSERT_GT(idt.flips, 0);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(idt.triangles);
  const Eigen::VectorXd Lx = L * mesh.V().col(0), Ly = L * mesh.V().col(1);
  const double s = L.diagonal().maxCoeff() * mesh.bounding_box().diagonal();
  for (const auto vh : mesh.halfedges().vertices()) {
    if (mesh.halfedges().is_boundary(vh)) continue;
    EXPECT_NEAR(Lx[vh.idx()], 0.0, 1e-12 * s);
    EXPECT_NEAR(Ly[vh.idx()], 0.0, 1e-12 * s);
  }
  // Non-negative interior weights (boundary edges keep theirs): off-diagonals ≤ 0 in the
  // rows of interior vertices.
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it)
      if (it.row() != it.col() && !mesh.halfedges().is_boundary(mesh.halfedges().vertex_handle(
                                      static_cast<unsigned>(it.row())))) {
        EXPECT_LE(it.value(), tolerance * L.diagonal().maxCoeff());
      }
}

TEST(IntrinsicDelaunay, LeavesADelaunayMeshAlone) {
  for (const Mesh& mesh :
       {procedural::plane_patch(1.0, 1.0, 8, 8), procedural::icosphere(1.0, 2)}) {
    ASSERT_GE(edge_cotan_weights(mesh).minCoeff(), -tolerance);
    const IntrinsicTriangulation idt = intrinsic_delaunay(mesh);
    EXPECT_EQ(idt.flips, 0);
    const Eigen::SparseMatrix<double> L0 = cotan_laplacian(edge_length_mesh(mesh));
    const Eigen::SparseMatrix<double> L1 = cotan_laplacian(idt.triangles);
    EXPECT_LE((L1 - L0).norm(), 1e-14 * L0.norm());
  }
}

TEST(IntrinsicDelaunay, EdgesJoinTheCornersOfTheirFaces) {
  const Mesh mesh = procedural::plane_patch(1.0, 1.0, 10, 10, 0.45, 9);
  const IntrinsicTriangulation idt = intrinsic_delaunay(mesh);
  // Every face side is an edge of the list with the face's length for it.
  for (Eigen::Index f = 0; f < idt.triangles.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = idt.triangles.F(f, (k + 1) % 3), b = idt.triangles.F(f, (k + 2) % 3);
      bool found = false;
      for (Eigen::Index e = 0; e < idt.edges.rows() && !found; ++e)
        found = ((idt.edges(e, 0) == a && idt.edges(e, 1) == b) ||
                 (idt.edges(e, 0) == b && idt.edges(e, 1) == a)) &&
                idt.edge_lengths[e] == idt.triangles.lengths(f, k);
      EXPECT_TRUE(found) << "face " << f << " side " << k;
    }
}

}  // namespace
}  // namespace gics
