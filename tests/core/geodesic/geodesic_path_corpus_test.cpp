// SPDX-License-Identifier: MIT
// Exact paths on every mesh of the shared corpus (../shared/data/single): each traced length
// equals its field to 1e-12 and, on meshes up to 10k vertices, CGAL's exact distance to 1e-9;
// heat descent paths end on the source and are at most a quarter longer.
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/geodesic_path.h"
#include "gics/core/mesh/mesh_io.h"

#include "cgal_geodesic.h"
#include "surface_samples.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

namespace gics {
namespace {

using test::random_points;

int index_of_max(const Eigen::Vector3d& b) {
  Eigen::Index k = 0;
  b.maxCoeff(&k);
  return static_cast<int>(k);
}

TEST(ExactPathCorpus, EqualsTheFieldAndCgal) {
  GICS_REQUIRE_DATA();
  int meshes = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(test::data_dir() / "single")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".off" && ext != ".obj" && ext != ".ply") continue;
    const Mesh mesh = load_mesh(entry.path()).mesh;
    const std::string name = entry.path().filename().string();
    const ExactSolver solver(mesh);
    const int source = mesh.n_vertices() / 3;
    const ExactField field = solver.solve_field(Source::vertex(source));
    const std::vector<SurfacePoint> targets = random_points(mesh, 200, 5);
    std::vector<double> lengths;
    for (const SurfacePoint& t : targets) {
      const GeodesicPath path = exact_path(field, t);
      const double d = field.distance_at(t);
      ASSERT_TRUE(path.reachable()) << name;
      EXPECT_NEAR(path.length, d, 1e-12 * d) << name;
      lengths.push_back(path.length);
    }
    if (mesh.n_vertices() <= 10'000) {
      const std::vector<SurfacePoint> some(targets.begin(), targets.begin() + 30);
      const std::vector<double> reference = test::CgalGeodesic(mesh).from_vertex_at(source, some);
      for (std::size_t i = 0; i < some.size(); ++i)
        EXPECT_NEAR(lengths[i], reference[i], 1e-9 * reference[i]) << name;
    }
    // Heat descent paths: on the surface, so never shorter than the exact distance, and within
    // the heat method's error of it.
    const std::unique_ptr<GeodesicSolver> heat = make_solver(mesh, Method::heat);
    const DistanceField heat_field = heat->solve(Source::vertex(source));
    double worst = 0.0;
    for (std::size_t i = 0; i < 50; ++i) {
      const GeodesicPath path = descent_path(mesh, Source::vertex(source), heat_field, targets[i]);
      ASSERT_TRUE(path.reachable()) << name;
      EXPECT_EQ(path.points.front().bary.maxCoeff(), 1.0) << name << ": ends off the source";
      EXPECT_EQ(mesh.F()(path.points.front().face, index_of_max(path.points.front().bary)), source);
      EXPECT_GE(path.length, lengths[i] * (1.0 - 1e-12)) << name;
      worst = std::max(worst, path.length / lengths[i]);
    }
    std::printf("%-24s heat descent / exact length: worst %.3f\n", name.c_str(), worst);
    EXPECT_LT(worst, 1.25) << name;
    ++meshes;
  }
  EXPECT_GE(meshes, 10);
}

}  // namespace
}  // namespace gics
