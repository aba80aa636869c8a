// SPDX-License-Identifier: MIT
// Validation of the topology and geometry of a soup, and the repairs build_mesh() offers.
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/mesh/topology.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace gics {
namespace {

PolygonSoup soup_of(const Mesh& mesh) {
  PolygonSoup soup;
  for (int i = 0; i < mesh.n_vertices(); ++i)
    soup.points.push_back({mesh.V()(i, 0), mesh.V()(i, 1), mesh.V()(i, 2)});
  for (int f = 0; f < mesh.n_faces(); ++f)
    soup.polygons.push_back({mesh.F()(f, 0), mesh.F()(f, 1), mesh.F()(f, 2)});
  return soup;
}

/// Two triangles in the plane sharing edge (1, 2).
PolygonSoup square() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 3, 2}}};
}

void expect_refused(PolygonSoup soup, std::initializer_list<const char*> fragments) {
  try {
    build_mesh(std::move(soup), {}, "test.off");
    ADD_FAILURE() << "accepted";
  } catch (const MeshError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("test.off: ", 0), 0u) << message;
    for (const char* fragment : fragments)
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "'" << fragment << "' not in: " << message;
  }
}

const Problem* find_problem(const MeshReport& report, ProblemKind kind) {
  const auto it = std::find_if(report.problems.begin(), report.problems.end(),
                               [&](const Problem& p) { return p.kind == kind; });
  return it == report.problems.end() ? nullptr : &*it;
}

TEST(MeshBuild, CleanSoupHasNoProblems) {
  const auto built = build_mesh(square());
  EXPECT_TRUE(built.report.problems.empty());
  EXPECT_EQ(built.mesh.n_faces(), 2);
  EXPECT_EQ(built.report.faces_flipped, 0);
}

TEST(MeshBuild, RefusesDegenerateFaces) {
  auto repeated = square();
  repeated.polygons[1] = {1, 3, 3};
  expect_refused(repeated, {"degenerate face 1", "vertex 3 twice"});
  auto collinear = square();
  collinear.points[3] = {2, -1, 0};  // on the line through vertices 1 and 2
  expect_refused(collinear, {"degenerate face 1", "zero area"});
}

TEST(MeshBuild, AcceptsThinButNonDegenerateFaces) {
  auto thin = square();
  thin.points[3] = {0.5, 0.5 + 1e-7, 0};  // a sliver of height ~1e-7: valid input
  EXPECT_NO_THROW(build_mesh(thin));
}

TEST(MeshBuild, RefusesDuplicateFaces) {
  auto soup = square();
  soup.polygons.push_back({2, 1, 3});
  expect_refused(soup, {"duplicate face", "faces 1 and 2"});
}

TEST(MeshBuild, RefusesNonManifoldEdge) {
  auto soup = square();
  soup.points.push_back({0.5, 0.5, 1});
  soup.polygons.push_back({1, 2, 4});  // a third face on edge (1, 2)
  expect_refused(soup, {"non-manifold edge (1, 2)", "3 faces"});
}

TEST(MeshBuild, RefusesNonManifoldVertex) {
  // Two triangles touching at vertex 0 only (a bow tie).
  PolygonSoup soup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}},
                   {{0, 1, 2}, {0, 3, 4}}};
  expect_refused(soup, {"non-manifold vertex 0"});
}

TEST(MeshBuild, RefusesNonOrientableSurface) {
  // A Moebius strip: a band of 5 quads with a half twist.
  const int n = 5;
  PolygonSoup soup;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.141592653589793 * i / n;
    const double w = 0.3 * std::cos(a / 2), h = 0.3 * std::sin(a / 2);
    soup.points.push_back({(1 + w) * std::cos(a), (1 + w) * std::sin(a), h});
    soup.points.push_back({(1 - w) * std::cos(a), (1 - w) * std::sin(a), -h});
  }
  for (int i = 0; i < n; ++i) {
    const long long a = 2 * i, b = 2 * i + 1;
    const bool last = i == n - 1;
    const long long c = last ? 1 : 2 * i + 2, d = last ? 0 : 2 * i + 3;  // the twist swaps sides
    soup.polygons.push_back({a, b, d});
    soup.polygons.push_back({a, d, c});
  }
  expect_refused(soup, {"non-orientable"});
}

TEST(MeshBuild, RefusesBadIndicesAndCoordinates) {
  auto soup = square();
  soup.polygons[0] = {0, 1, 7};
  expect_refused(soup, {"face 0 refers to vertex 7", "4 vertices"});
  auto small = square();
  small.polygons[0] = {0, 1};
  expect_refused(small, {"face 0 has 2 corners"});
  auto nan = square();
  nan.points[2][1] = std::nan("");
  expect_refused(nan, {"vertex 2", "non-finite"});
  expect_refused(PolygonSoup{}, {"no faces"});
}

TEST(MeshBuild, ReportsAndOnRequestRemovesUnreferencedVertices) {
  auto soup = square();
  soup.points.insert(soup.points.begin(), {9, 9, 9});  // vertex 0 is now unused
  for (auto& poly : soup.polygons)
    for (auto& v : poly) ++v;
  const auto kept = build_mesh(soup);
  ASSERT_NE(find_problem(kept.report, ProblemKind::unreferenced_vertices), nullptr);
  EXPECT_EQ(find_problem(kept.report, ProblemKind::unreferenced_vertices)->count, 1);
  EXPECT_FALSE(find_problem(kept.report, ProblemKind::unreferenced_vertices)->repaired);
  EXPECT_EQ(kept.mesh.n_vertices(), 5);
  EXPECT_EQ(topology(kept.mesh).unreferenced_vertices, 1);
  // The unused vertex does not stretch the bounding box.
  EXPECT_DOUBLE_EQ(kept.mesh.bounding_box().max.x(), 1.0);

  const auto repaired = build_mesh(soup, {.repair = true});
  EXPECT_TRUE(find_problem(repaired.report, ProblemKind::unreferenced_vertices)->repaired);
  EXPECT_EQ(repaired.mesh.n_vertices(), 4);
  EXPECT_EQ(repaired.report.vertex_map, (std::vector<int>{-1, 0, 1, 2, 3}));
}

TEST(MeshBuild, ReportsAndOnRequestWeldsDuplicateVertices) {
  // The square as two separate triangles: vertices 3, 4 repeat 1, 2.
  PolygonSoup soup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}},
                   {{0, 1, 2}, {3, 5, 4}}};
  const auto kept = build_mesh(soup);
  ASSERT_NE(find_problem(kept.report, ProblemKind::duplicate_vertices), nullptr);
  EXPECT_EQ(find_problem(kept.report, ProblemKind::duplicate_vertices)->count, 2);
  EXPECT_EQ(topology(kept.mesh).components, 2);

  const auto welded = build_mesh(soup, {.repair = true});
  EXPECT_EQ(welded.mesh.n_vertices(), 4);
  EXPECT_EQ(topology(welded.mesh).components, 1);
  EXPECT_EQ(topology(welded.mesh).boundary_loops, 1);
  EXPECT_EQ(welded.report.vertex_map[3], welded.report.vertex_map[1]);
}

TEST(MeshBuild, MakesOrientationConsistentKeepingTheMajority) {
  const Mesh sphere = procedural::icosphere(1.0, 2);
  auto soup = soup_of(sphere);
  // Flip the faces around vertex 0 (a fan of 5, bounded by 5 edges).
  std::vector<int> flipped;
  for (size_t f = 0; f < soup.polygons.size(); ++f)
    if (std::find(soup.polygons[f].begin(), soup.polygons[f].end(), 0) != soup.polygons[f].end()) {
      std::swap(soup.polygons[f][1], soup.polygons[f][2]);
      flipped.push_back(static_cast<int>(f));
    }
  ASSERT_EQ(flipped.size(), 5u);
  const auto built = build_mesh(soup);
  const Problem* p = find_problem(built.report, ProblemKind::inconsistent_orientation);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 5);
  EXPECT_TRUE(p->repaired);
  EXPECT_EQ(built.report.faces_flipped, 5);
  // The result equals the original, consistently oriented sphere.
  EXPECT_EQ(built.mesh.F(), sphere.F());
}

}  // namespace
}  // namespace gics
