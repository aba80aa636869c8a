// SPDX-License-Identifier: MIT
// The exact solver on every mesh of the shared corpus (MANIFEST.tsv): one vertex source each,
// no exception, finite values on single-component meshes (but at unreferenced vertices), zero at
// the source, and agreement with CGAL's Surface_mesh_shortest_path on the meshes under 10k
// vertices; a segment source from the same vertex within its Lipschitz bounds; isocontours drawn
// on the exact level set. And one source on a 164k-vertex sphere within bounded memory.
// Labelled slow.
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/exact_isocontours.h"

#include "cgal_geodesic.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gics {
namespace {

struct Entry {
  std::string path;
  int vertices = 0;
  int components = 0;
};

std::vector<Entry> manifest() {
  std::ifstream in(test::data_dir() / "MANIFEST.tsv");
  std::vector<Entry> entries;
  std::string line;
  std::getline(in, line);  // header: path vertices faces boundary_loops components ...
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    Entry e;
    int faces = 0, loops = 0;
    if (fields >> e.path >> e.vertices >> faces >> loops >> e.components) entries.push_back(e);
  }
  return entries;
}

TEST(ExactSolverSlow, EveryCorpusMesh) {
  GICS_REQUIRE_DATA();
  const std::vector<Entry> entries = manifest();
  ASSERT_GT(entries.size(), 100u);
  for (const Entry& e : entries) {
    SCOPED_TRACE(e.path);
    const Mesh mesh = load_mesh(test::data_dir() / e.path).mesh;
    const ExactSolver solver(mesh);
    const int source = mesh.n_vertices() / 2;
    ExactField field;
    ASSERT_NO_THROW(field = solver.solve_field(Source::vertex(source)));
    const Eigen::VectorXd d = field.vertices().values;
    EXPECT_EQ(d[source], 0.0);
    // Isocontours on the exact level set at half the largest distance: the linear level set's
    // topology, and every point placed but in the few faces where the exact set has another
    // shape than the linear one (where the level meets the cut locus, or crosses an edge
    // whose ends are both on one side of it).
    double reach = 0.0;
    for (const double x : d) reach = std::isfinite(x) ? std::max(reach, x) : reach;
    ExactIsocontours exact;
    ASSERT_NO_THROW(exact = exact_isocontours(mesh, field, 0.5 * reach, 2));
    EXPECT_EQ(exact.contours.components(), isocontours(mesh, d, 0.5 * reach).components());
    std::size_t points = 0;
    for (const IsoCurve& curve : exact.contours.curves) points += curve.points.size();
    EXPECT_LE(static_cast<std::size_t>(exact.unplaced), 8 + points / 50);
    if (e.components == 1) {  // finite wherever a face uses the vertex
      int unreached = 0;
      for (int v = 0; v < d.size(); ++v)
        if (!std::isfinite(d[v]) && !mesh.halfedges().is_isolated(TriMesh::VertexHandle(v)))
          ++unreached;
      EXPECT_EQ(unreached, 0);
    }
    // A segment from the source to the centre of one of its faces: every point of it is within
    // its length of the source vertex, so its field lies in [d − length, d].
    const SurfacePoint corner = vertex_point(mesh, source);
    const SurfacePoint centre{corner.face, Eigen::Vector3d::Constant(1.0 / 3.0)};
    const double length = (position(mesh, centre) - position(mesh, corner)).norm();
    Eigen::VectorXd line;
    ASSERT_NO_THROW(line = solver.solve(Source::polyline({{corner, centre}})).values);
    EXPECT_EQ(line[source], 0.0);
    int outside = 0;
    for (int v = 0; v < d.size(); ++v) {
      if (!std::isfinite(d[v])) continue;
      const double slack = 1e-12 * (1.0 + d[v]);
      if (!(line[v] <= d[v] + slack && line[v] >= d[v] - length - slack) && ++outside <= 3)
        ADD_FAILURE() << "polyline: vertex " << v << ": " << line[v] << " vs " << d[v];
    }
    EXPECT_EQ(outside, 0);
    if (e.vertices >= 10000) continue;
    const Eigen::VectorXd reference = test::CgalGeodesic(mesh).from_vertex(source);
    const double scale = mesh.bounding_box().diagonal();
    int bad = 0;
    for (int v = 0; v < d.size(); ++v) {
      if (!std::isfinite(reference[v]) && !std::isfinite(d[v])) continue;
      if (!(std::abs(d[v] - reference[v]) <= 1e-9 * std::max(reference[v], scale)) && ++bad <= 3)
        ADD_FAILURE() << "vertex " << v << ": " << d[v] << " vs CGAL " << reference[v];
    }
    EXPECT_EQ(bad, 0);
  }
}

}  // namespace
}  // namespace gics

namespace gics {
namespace {

TEST(ExactSolverSlow, BigSphereHoldsTheWavefrontNotTheSurface) {
  // 164k vertices: kept whole, one source's 32M windows would take 1.5 GB (48 bytes each). With
  // the finished edges released, the peak stays a fraction of that, and the distances are the
  // sphere's great-circle ones to the polyhedral approximation's error (vertices on the unit
  // sphere, edges ~0.0094 long: the faces lie within h²/8 ≈ 1.1e-5 of it; 1e-3 relative is a
  // generous bound that any window lost would break by far).
  const Mesh sphere = procedural::icosphere(1.0, 7);
  ASSERT_GE(sphere.n_vertices(), ExactOptions{}.release_windows_from);
  const ExactSolver solver(sphere);
  ExactSolver::SolveStats stats;
  const Eigen::VectorXd d = solver.solve(Source::vertex(0), stats).values;
  EXPECT_LT(static_cast<double>(stats.peak_windows) * 48.0, 400e6) << stats.peak_windows;
  EXPECT_LT(stats.final_windows, stats.peak_windows);
  const Eigen::Vector3d s = sphere.V().row(0).transpose();
  double worst = 0.0;
  for (int v = 0; v < sphere.n_vertices(); v += 97) {
    const Eigen::Vector3d p = sphere.V().row(v).transpose();
    const double great_circle = std::acos(std::clamp(s.dot(p), -1.0, 1.0));
    if (great_circle < 0.05) continue;  // relative error is meaningless near the source
    worst = std::max(worst, std::abs(d[v] - great_circle) / great_circle);
  }
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
}  // namespace gics
