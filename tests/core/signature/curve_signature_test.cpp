// SPDX-License-Identifier: MIT
// Curve signatures are intrinsic: unchanged by a rigid motion and by bending a strip
// isometrically; distinct curves are told apart.
#include "gics/core/signature/curve_signature.h"
#include "gics/core/applications/crest_lines.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "point_sets.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>

namespace gics {
namespace {

Mesh moved(const Mesh& m) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  Eigen::MatrixX3d V = m.V() * R.transpose();
  V.rowwise() += Eigen::RowVector3d(3.0, -1.0, 0.25);
  return make_mesh(V, m.F());
}

/// The grid column x = i of a plane_patch / bent_strip (nx × ny quads) as a vertex polyline.
SurfacePolyline column(const Mesh& m, int nx, int ny, int i) {
  SurfacePolyline l;
  for (int j = 0; j <= ny; ++j) l.points.push_back(vertex_point(m, j * (nx + 1) + i));
  return l;
}

TEST(CurveSignature, CrestLineSignaturesAreInvariantUnderRigidMotion) {
  const Mesh a = load_mesh(test::resources_dir() / "meshes" / "elephant.off").mesh;
  ASSERT_EQ(a.n_vertices(), 2775);
  const Mesh b = moved(a);
  const CrestLines la = crest_lines(a), lb = crest_lines(b);
  ASSERT_GE(la.lines.size(), 5u);
  ASSERT_EQ(la.lines.size(), lb.lines.size());  // detection is rigid-invariant too
  std::vector<SurfacePolyline> curves;
  for (const auto& l : la.lines) curves.push_back(l.polyline());
  const auto sa = curve_signatures(HeatSolver(a), curves);
  const auto sb = curve_signatures(HeatSolver(b), curves);
  const Eigen::MatrixXd d = signature_distance_matrix(sa, sb);
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    EXPECT_LT(d(i, i), 1e-6) << "curve " << i;
    EXPECT_NEAR(sa[i].dmax, sb[i].dmax, 1e-9 * sa[i].dmax);
    // Its own copy comes first among all the moved curves.
    EXPECT_EQ(rank_rows(d)[i][0], i) << "curve " << i;
  }
}

TEST(CurveSignature, BendingAStripKeepsTheSignature) {
  const int nx = 40, ny = 10;
  const Mesh flat = procedural::plane_patch(4.0, 1.0, nx, ny);
  const Mesh bent = procedural::bent_strip(4.0, 1.0, nx, ny, 0.8 * std::numbers::pi);
  const SignatureOptions o{.samples = 50};
  const std::vector<SurfacePolyline> cf{column(flat, nx, ny, 13)}, cb{column(bent, nx, ny, 13)},
      other{column(flat, nx, ny, 3)};
  const auto sf = curve_signatures(HeatSolver(flat), cf, o);
  const auto sb = curve_signatures(HeatSolver(bent), cb, o);
  const auto so = curve_signatures(HeatSolver(flat), other, o);
  // The polyhedral strip is exactly isometric to the flat one: only rounding differs.
  EXPECT_LT(signature_distance(sf[0], sb[0]), 1e-6);
  EXPECT_GT(signature_distance(sf[0], so[0]), 1.0);  // a curve 10 columns away is far
  // The field of a line source on the flat strip is |x − x0| on the line's side: d_max = 4 − 1.3.
  EXPECT_NEAR(sf[0].dmax, 4.0 - 1.3, 4.0 / nx);
}

TEST(CurveSignature, RankRowsSortsByDistanceThenId) {
  Eigen::MatrixXd d(2, 3);
  d << 0.5, 0.1, 0.5, 2.0, 1.0, 0.0;
  const auto r = rank_rows(d);
  EXPECT_EQ(r[0], (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(r[1], (std::vector<int>{2, 1, 0}));
}

TEST(CurveSignature, InvalidCurveNamesItsIndex) {
  const Mesh m = procedural::plane_patch(1.0, 1.0, 4, 4);
  std::vector<SurfacePolyline> curves{column(m, 4, 4, 1), SurfacePolyline{}};
  try {
    curve_signatures(HeatSolver(m), curves);
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("curve 1"), std::string::npos) << e.what();
  }
}

using test::mean_closest;

// Paper §6.1 on TOSCA: two poses of the wolf share their triangulation (vertex i of one pose is
// vertex i of the other), so a crest line of pose A, carried point by point (same face and
// barycentrics) into pose B, lies where the same feature is. Its counterpart is B's crest line
// closest to it (mean of both directed mean closest-point distances, under 2 mean edges; lines
// of A with no such B line are not identifiable). Most identifiable lines must rank their
// counterpart first among all of B's lines by D_GICS.
TEST(CurveSignature, ToscaWolfPosesRankTheSameFeatureFirst) {
  GICS_REQUIRE_DATA();
  const auto dir = test::data_dir() / "tosca_hires";
  const Mesh a = load_mesh(dir / "wolf0.off").mesh;
  const CrestLines la = crest_lines(a);
  std::vector<SurfacePolyline> ca;
  for (const auto& l : la.lines) ca.push_back(l.polyline());
  const auto sa = curve_signatures(HeatSolver(a), ca);
  for (const char* pose : {"wolf1.off", "wolf2.off"}) {
    const Mesh b = load_mesh(dir / pose).mesh;
    ASSERT_EQ(b.n_vertices(), 4344);
    ASSERT_TRUE(a.F() == b.F()) << pose;
    const CrestLines lb = crest_lines(b);
    std::vector<SurfacePolyline> cb;
    for (const auto& l : lb.lines) cb.push_back(l.polyline());
    const auto ranks =
        rank_rows(signature_distance_matrix(sa, curve_signatures(HeatSolver(b), cb)));
    int identified = 0, first = 0, top3 = 0;
    for (std::size_t i = 0; i < la.lines.size(); ++i) {
      std::vector<Eigen::Vector3d> carried;
      for (const auto& p : la.lines[i].points) carried.push_back(position(b, p));
      double best = 1e300;
      int counterpart = -1;
      for (std::size_t j = 0; j < lb.lines.size(); ++j) {
        const auto& q = lb.lines[j].positions;
        const double d = 0.5 * (mean_closest(carried, q) + mean_closest(q, carried));
        if (d < best) best = d, counterpart = static_cast<int>(j);
      }
      if (best > 2.0 * b.mean_edge_length()) continue;
      ++identified;
      const auto& r = ranks[i];
      const auto rank = std::find(r.begin(), r.end(), counterpart) - r.begin();
      first += rank == 0;
      top3 += rank < 3;
    }
    EXPECT_GE(identified, static_cast<int>(0.75 * static_cast<double>(la.lines.size()))) << pose;
    EXPECT_GE(first, 0.75 * identified) << pose << ": " << first << " of " << identified;
    EXPECT_GE(top3, 0.85 * identified) << pose << ": " << top3 << " of " << identified;
  }
}

}  // namespace
}  // namespace gics
