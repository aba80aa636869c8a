// SPDX-License-Identifier: MIT
// All-vertex descriptors: equal to one-by-one signatures, deterministic, cancellable; the
// distance map; vertex lists.
#include "gics/core/signature/descriptors.h"
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

namespace gics {
namespace {

class DescriptorsTest : public ::testing::Test {
 protected:
  Mesh mesh_ = procedural::torus(2.0, 0.8, 30, 14);
  DijkstraSolver solver_{mesh_};
};

TEST_F(DescriptorsTest, RowsAreTheSignaturesOfTheirVertices) {
  const std::vector<int> vertices = {40, 3, 17, 3, 200};
  const Descriptors d = compute_descriptors(solver_, vertices, {.batch = 2});
  ASSERT_EQ(d.vertices, (std::vector<int>{3, 17, 40, 200}));
  ASSERT_EQ(d.lengths.rows(), 4);
  ASSERT_EQ(d.lengths.cols(), 100);
  EXPECT_EQ(d.mesh_checksum, mesh_.checksum());
  for (int k = 0; k < 4; ++k) {
    const Signature s = signature(solver_, Source::vertex(d.vertices[k]));
    EXPECT_EQ(d.dmax[k], s.dmax);
    EXPECT_EQ(d.lengths.row(k), s.lengths.transpose().cast<float>());
    const Signature row = d.signature(k);
    EXPECT_LT((row.radii - s.radii).cwiseAbs().maxCoeff(), 1e-12 * s.dmax);
  }
}

TEST_F(DescriptorsTest, IdenticalForOneAndTwoThreads) {
  const Descriptors one = compute_descriptors(solver_, {}, {.threads = 1, .batch = 7});
  const Descriptors two = compute_descriptors(solver_, {}, {.threads = 2, .batch = 16});
  ASSERT_EQ(one.lengths.rows(), mesh_.n_vertices());
  EXPECT_EQ(one.lengths, two.lengths);
  EXPECT_EQ(one.dmax, two.dmax);
}

TEST_F(DescriptorsTest, AbsurdThreadCountsAreClampedNotACrash) {
  // -j 70000 segfaulted inside TBB's task arena; the workers are capped at one per core.
  const Descriptors one = compute_descriptors(solver_, {}, {.threads = 1, .batch = 7});
  const Descriptors many = compute_descriptors(solver_, {}, {.threads = 70000, .batch = 7});
  EXPECT_EQ(one.lengths, many.lengths);
}

TEST_F(DescriptorsTest, ProgressReachesOneAndCancelThrows) {
  double last = 0.0;
  compute_descriptors(solver_, {}, {.progress = [&](double f) {
                        EXPECT_GE(f, last);
                        last = f;
                        return true;
                      }});
  EXPECT_DOUBLE_EQ(last, 1.0);
  EXPECT_THROW(compute_descriptors(solver_, {}, {.progress = [](double f) { return f < 0.2; }}),
               Cancelled);
}

TEST_F(DescriptorsTest, RefusesVerticesOutOfRange) {
  const std::vector<int> bad = {0, mesh_.n_vertices()};
  EXPECT_THROW(compute_descriptors(solver_, bad), InvalidArgument);
}

TEST_F(DescriptorsTest, DistanceMapIsZeroAtTheSourceAndNonNegative) {
  const Descriptors d = compute_descriptors(solver_);
  const Signature s = d.signature(25);
  const Eigen::VectorXd map = distance_map(s, d);
  ASSERT_EQ(map.size(), mesh_.n_vertices());
  EXPECT_EQ(map[25], 0.0);
  EXPECT_GE(map.minCoeff(), 0.0);
  // Rotating the torus by one of its 30 columns maps it onto itself and vertex 25 onto 26:
  // 26 is among the nearest in descriptor distance (up to noise at the last, near-zero lengths).
  const auto closer = (map.array() < map[26]).count();
  EXPECT_LT(closer, mesh_.n_vertices() / 10) << map[26];
}

TEST(VertexList, ParsesIdsAndRanges) {
  EXPECT_EQ(parse_vertex_list("0,5,10-12,5", 20), (std::vector<int>{0, 5, 10, 11, 12}));
  EXPECT_EQ(parse_vertex_list("7", 8), (std::vector<int>{7}));
  EXPECT_THROW(parse_vertex_list("8", 8), InvalidArgument);
  EXPECT_THROW(parse_vertex_list("3-1", 8), InvalidArgument);
  EXPECT_THROW(parse_vertex_list("a", 8), InvalidArgument);
  EXPECT_THROW(parse_vertex_list("1,,2", 8), InvalidArgument);
  EXPECT_THROW(parse_vertex_list("", 8), InvalidArgument);
}

TEST(VertexList, OverlappingAndRepeatedRangesMerge) {
  EXPECT_EQ(parse_vertex_list("5-9,0-6,3,8-8,9", 10),
            (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  std::string list = "0-999";
  for (int i = 0; i < 20000; ++i) list += ",0-999";  // ranges kept, not expanded each time
  const std::vector<int> ids = parse_vertex_list(list, 1000);
  ASSERT_EQ(ids.size(), 1000u);
  EXPECT_EQ(ids.front(), 0);
  EXPECT_EQ(ids.back(), 999);
}

}  // namespace
}  // namespace gics
