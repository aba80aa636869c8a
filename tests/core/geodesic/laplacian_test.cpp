// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace gics {
namespace {

/// Largest |entry| of L, the scale that round-off in L·x is measured against.
double scale(const Eigen::SparseMatrix<double>& L) {
  double m = 0.0;
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it)
      m = std::max(m, std::abs(it.value()));
  return m;
}

TEST(Laplacian, AnnihilatesConstants) {
  for (const Mesh& mesh : {procedural::icosphere(1.5, 3), procedural::torus(2.0, 0.5, 30, 12),
                           procedural::plane_patch(1.0, 2.0, 12, 9, 0.3)}) {
    const Eigen::SparseMatrix<double> L = cotan_laplacian(edge_length_mesh(mesh));
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(mesh.n_vertices());
    EXPECT_LE((L * ones).cwiseAbs().maxCoeff(), 1e-12 * scale(L));
  }
}

TEST(Laplacian, SymmetricWithPositiveDiagonal) {
  const Mesh mesh = procedural::plane_patch(1.0, 1.0, 10, 10, 0.4, 7);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(edge_length_mesh(mesh));
  EXPECT_LE((L - Eigen::SparseMatrix<double>(L.transpose())).norm(), 1e-14 * L.norm());
  EXPECT_GT(L.diagonal().minCoeff(), 0.0);
}

TEST(Laplacian, ReproducesLinearFunctionsInsideAFlatPatch) {
  const int n = 10;
  const Mesh mesh = procedural::plane_patch(3.0, 2.0, n, n, 0.2, 3);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(edge_length_mesh(mesh));
  const Eigen::VectorXd f = 0.7 * mesh.V().col(0) - 1.3 * mesh.V().col(1) +
                            Eigen::VectorXd::Constant(mesh.n_vertices(), 2.0);
  const Eigen::VectorXd Lf = L * f;
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) EXPECT_NEAR(Lf[j * (n + 1) + i], 0.0, 1e-12 * scale(L) * 3.0);
}

TEST(Laplacian, DirichletEnergyOfALinearFunctionIsAreaTimesGradientSquared) {
  const Mesh mesh = procedural::plane_patch(3.0, 2.0, 9, 7, 0.3, 5);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(edge_length_mesh(mesh));
  const Eigen::VectorXd f = 2.0 * mesh.V().col(0) + mesh.V().col(1);
  EXPECT_NEAR(f.dot(L * f), mesh.total_area() * 5.0, 1e-10 * mesh.total_area());
}

TEST(Laplacian, EqualsTheSumOfFaceContributions) {
  // The column-wise assembly against the textbook one: ½ cot of each corner to the opposite
  // edge's two off-diagonal entries (negated) and to its endpoints' diagonals.
  for (const Mesh& mesh :
       {procedural::torus(2.0, 0.7, 17, 9), procedural::plane_patch(1.0, 2.0, 8, 11, 0.35, 2)}) {
    const EdgeLengthMesh elm = edge_length_mesh(mesh);
    std::vector<Eigen::Triplet<double>> t;
    for (Eigen::Index f = 0; f < elm.F.rows(); ++f) {
      const Eigen::Vector3d cot = corner_cotangents(elm.lengths.row(f));
      for (int k = 0; k < 3; ++k) {
        const int i = elm.F(f, (k + 1) % 3), j = elm.F(f, (k + 2) % 3);
        t.insert(t.end(), {{i, j, -0.5 * cot[k]},
                           {j, i, -0.5 * cot[k]},
                           {i, i, 0.5 * cot[k]},
                           {j, j, 0.5 * cot[k]}});
      }
    }
    Eigen::SparseMatrix<double> expected(elm.n_vertices, elm.n_vertices);
    expected.setFromTriplets(t.begin(), t.end());
    const Eigen::SparseMatrix<double> L = cotan_laplacian(elm);
    ASSERT_EQ(L.nonZeros(), expected.nonZeros());
    EXPECT_LE(scale(L - expected), 1e-14 * scale(L));
    EXPECT_EQ(L.nonZeros(), Eigen::SparseMatrix<double>(L - expected).nonZeros());  // same pattern
  }
}

TEST(Laplacian, MassSumsToTotalAreaAndMatchesVertexAreas) {
  for (const Mesh& mesh : {procedural::icosphere(2.0, 3), procedural::cylinder(1.0, 3.0, 24, 10)}) {
    const Eigen::VectorXd mass = lumped_mass(edge_length_mesh(mesh));
    EXPECT_NEAR(mass.sum(), mesh.total_area(), 1e-12 * mesh.total_area());
    EXPECT_LE((mass - mesh.vertex_areas()).cwiseAbs().maxCoeff(),
              1e-12 * mesh.vertex_areas().maxCoeff());
  }
}

TEST(Laplacian, TriangleAreaIsStableForNeedles) {
  EXPECT_NEAR(triangle_area(3.0, 4.0, 5.0), 6.0, 1e-14);
  // Isosceles needle: sides 1, 1 and 1e-9, area = ½·1e-9·√(1 − 0.25e-18).
  EXPECT_NEAR(triangle_area(1.0, 1e-9, 1.0) / 0.5e-9, 1.0, 1e-9);
  EXPECT_EQ(triangle_area(1.0, 2.0, 3.5), 0.0);
}

TEST(Laplacian, CornerCotangents) {
  const Eigen::Vector3d equilateral = corner_cotangents(Eigen::Vector3d(1.0, 1.0, 1.0));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(equilateral[k], 1.0 / std::sqrt(3.0), 1e-15);
  const Eigen::Vector3d right = corner_cotangents(Eigen::Vector3d(3.0, 4.0, 5.0));
  EXPECT_NEAR(right[2], 0.0, 1e-15);        // right angle opposite the hypotenuse
  EXPECT_NEAR(right[0], 4.0 / 3.0, 1e-14);  // angle opposite side 3
}

TEST(Laplacian, EdgeWeightsAreTheOffDiagonals) {
  const Mesh mesh = procedural::plane_patch(1.0, 1.0, 8, 6, 0.3);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(edge_length_mesh(mesh));
  const Eigen::VectorXd w = edge_cotan_weights(mesh);
  ASSERT_EQ(w.size(), mesh.n_edges());
  for (int e = 0; e < mesh.n_edges(); ++e)
    EXPECT_NEAR(w[e], -L.coeff(mesh.E()(e, 0), mesh.E()(e, 1)), 1e-13 * scale(L));
}

TEST(Laplacian, RejectsLengthsThatAreNoTriangle) {
  EdgeLengthMesh bad;
  bad.n_vertices = 3;
  bad.F = Eigen::RowVector3i(0, 1, 2);
  bad.lengths = Eigen::RowVector3d(1.0, 1.0, 3.0);
  EXPECT_THROW(cotan_laplacian(bad), MeshError);
  EXPECT_THROW(lumped_mass(bad), MeshError);
  bad.lengths = Eigen::RowVector3d(1.0, std::nan(""), 1.0);
  EXPECT_THROW(cotan_laplacian(bad), MeshError);
  bad.lengths = Eigen::RowVector3d(1.0, 1.0, 1.0);
  bad.F = Eigen::RowVector3i(0, 1, 3);
  EXPECT_THROW(cotan_laplacian(bad), InvalidArgument);
}

}  // namespace
}  // namespace gics
