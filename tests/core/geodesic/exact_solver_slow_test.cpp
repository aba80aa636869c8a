// SPDX-License-Identifier: MIT
// The exact solver on every mesh of the shared corpus (MANIFEST.tsv): one vertex source each,
// no exception, finite values on single-component meshes (but at unreferenced vertices), zero at
// the source, and agreement with CGAL's Surface_mesh_shortest_path on the meshes under 10k
// vertices; a segment source from the same vertex within its Lipschitz bounds; isocontours drawn
// on the exact level set. Labelled slow.
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/mesh/mesh_io.h"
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
