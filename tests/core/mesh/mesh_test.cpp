// SPDX-License-Identifier: MIT
// The cached measures of gics::Mesh against closed forms.
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace gics {
namespace {

TEST(Mesh, RightTriangleMeasures) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 3, 0, 0, 0, 4, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  const Mesh m = make_mesh(V, F);
  EXPECT_DOUBLE_EQ(m.face_areas()[0], 6.0);
  EXPECT_DOUBLE_EQ(m.total_area(), 6.0);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(m.vertex_areas()[i], 2.0);
  Eigen::VectorXd lengths = m.edge_lengths();
  std::sort(lengths.data(), lengths.data() + lengths.size());
  EXPECT_DOUBLE_EQ(lengths[0], 3.0);
  EXPECT_DOUBLE_EQ(lengths[1], 4.0);
  EXPECT_DOUBLE_EQ(lengths[2], 5.0);
  EXPECT_DOUBLE_EQ(m.mean_edge_length(), 4.0);
  EXPECT_EQ(m.bounding_box().min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(m.bounding_box().max, Eigen::Vector3d(3, 4, 0));
  EXPECT_DOUBLE_EQ(m.bounding_box().diagonal(), 5.0);
}

TEST(Mesh, EigenViewsMatchTheHalfedgeStructure) {
  const Mesh m = procedural::torus(2.0, 0.5, 12, 8);
  ASSERT_EQ(m.V().rows(), static_cast<Eigen::Index>(m.halfedges().n_vertices()));
  ASSERT_EQ(m.F().rows(), static_cast<Eigen::Index>(m.halfedges().n_faces()));
  ASSERT_EQ(m.E().rows(), static_cast<Eigen::Index>(m.halfedges().n_edges()));
  for (const auto fh : m.halfedges().faces()) {
    int k = 0;
    for (const auto vh : fh.vertices()) EXPECT_EQ(m.F()(fh.idx(), k++), vh.idx());
  }
  for (const auto eh : m.halfedges().edges()) {
    EXPECT_EQ(m.E()(eh.idx(), 0), eh.v0().idx());
    EXPECT_NEAR(m.edge_lengths()[eh.idx()], m.halfedges().calc_edge_length(eh), 1e-15);
  }
}

TEST(Mesh, VertexAreasPartitionTheTotalArea) {
  const Mesh m = procedural::icosphere(2.0, 3);
  EXPECT_NEAR(m.vertex_areas().sum(), m.total_area(), 1e-12 * m.total_area());
  EXPECT_NEAR(m.face_areas().sum(), m.total_area(), 1e-12 * m.total_area());
  EXPECT_GT(m.vertex_areas().minCoeff(), 0.0);
}

TEST(Mesh, SphereAreaConvergesTo4PiR2) {
  const double R = 1.5;
  double previous = std::numeric_limits<double>::infinity();  // no bound on the coarsest level
  for (int k = 1; k <= 5; ++k) {
    const double error =
        std::abs(procedural::icosphere(R, k).total_area() - 4 * std::numbers::pi * R * R);
    EXPECT_LT(error, previous / 3.5) << "subdivision " << k;  // O(h^2): about 4x per level
    previous = error;
  }
}

}  // namespace
}  // namespace gics
