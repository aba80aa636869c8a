// SPDX-License-Identifier: MIT
// gics::app's translation of core results into render quantities (shared by gics render and
// gics-viewer): curves per radius, source markers, plot series and best matches.
#include "gics/app/source_view.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/mesh/procedural.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gics {
namespace {

TEST(SourceView, IsocontourCurvesAreOneClosedLoopPerRadiusOnAPlane) {
  const Mesh plane = procedural::plane_patch(4.0, 4.0, 40, 40);
  // The Euclidean distance from the patch's centre: its level sets are circles.
  const Eigen::Vector3d c = 0.5 * (plane.bounding_box().min + plane.bounding_box().max);
  Eigen::VectorXd field(plane.n_vertices());
  for (int v = 0; v < plane.n_vertices(); ++v) field[v] = (plane.V().row(v).transpose() - c).norm();
  const std::vector<double> radii = {0.5, 1.0, 1.5};
  const auto curves = app::isocontour_curves(plane, field, radii, render::Colormap::viridis);
  ASSERT_EQ(curves.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(curves[i].closed);
    for (const auto& p : curves[i].points)
      EXPECT_NEAR((p.cast<double>() - c).norm(), radii[i], 0.02);
  }
  // Coloured by radius: the first at the colormap's start, the last at its end.
  const render::Rgb lo = render::colormap_color(render::Colormap::viridis, 0.0f);
  const render::Rgb hi = render::colormap_color(render::Colormap::viridis, 1.0f);
  for (int k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(curves.front().color[k], lo[k]);
    EXPECT_FLOAT_EQ(curves.back().color[k], hi[k]);
  }
}

TEST(SourceView, SpreadRadiiPicksEvenlySpacedSignatureRadii) {
  // x⁴ sampling of 100 radii: half of them lie within 6% of r_max of the source.
  std::vector<double> radii;
  for (int i = 1; i <= 100; ++i) radii.push_back(std::pow(i / 100.0, 4.0) * 2.0);
  const std::vector<double> chosen = app::spread_radii(radii, app::kDefaultIsocontours);
  ASSERT_EQ(chosen.size(), static_cast<std::size_t>(app::kDefaultIsocontours));
  EXPECT_DOUBLE_EQ(chosen.back(), 2.0);
  const double even = 2.0 / app::kDefaultIsocontours;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    EXPECT_NE(std::find(radii.begin(), radii.end(), chosen[k]), radii.end());  // a sample
    // Each within a sample spacing of its even target (x⁴ spacing at the top is 4%·r_max).
    EXPECT_NEAR(chosen[k], even * static_cast<double>(k + 1), 0.5 * even);
    if (k > 0) {
      EXPECT_GT(chosen[k] - chosen[k - 1], 0.5 * even);  // neighbours stay apart
    }
  }
  EXPECT_EQ(app::spread_radii(radii, 0).size(), radii.size());    // 0: all of them
  EXPECT_EQ(app::spread_radii(radii, 500).size(), radii.size());  // more than there are
}

TEST(SourceView, ASourceViewDrawsTheDefaultNumberOfIsocontours) {
  const Mesh sphere = procedural::icosphere(1.0, 3);
  const auto solver = make_solver(sphere, Method::heat);
  SignatureOptions options;
  options.samples = 100;
  const app::SourceView view =
      app::compute_source_view(sphere, *solver, Source::vertex(0), options);
  EXPECT_EQ(view.contour_radii.size(), static_cast<std::size_t>(app::kDefaultIsocontours));
  EXPECT_EQ(view.plot_marks.size(), view.contour_radii.size());
  // One loop per radius on a sphere (the last, near the antipode, may vanish between vertices).
  EXPECT_GE(view.curves.size(), view.contour_radii.size() - 1);
  EXPECT_LE(view.curves.size(), view.contour_radii.size());
  const app::SourceView all =
      app::compute_source_view(sphere, *solver, Source::vertex(0), options, 0);
  EXPECT_EQ(all.contour_radii.size(), 100u);
}

TEST(SourceView, SourceNormalIsTheSurfaceNormal) {
  const Mesh sphere = procedural::icosphere(1.0, 3);
  const Eigen::Vector3d p = sphere.V().row(7).transpose();
  EXPECT_GT(app::source_normal(sphere, Source::vertex(7)).dot(p.normalized()), 0.99);
}

TEST(SourceView, MarkersSitAtPointsAndPolylineEnds) {
  const Mesh plane = procedural::plane_patch(1.0, 1.0, 4, 4);
  SurfacePolyline line;
  for (int v : {0, 1, 2, 3}) line.points.push_back(vertex_point(plane, v));
  Source source = Source::polyline(line);
  source.elements.emplace_back(12);
  const auto markers = app::source_markers(plane, source);
  ASSERT_EQ(markers.size(), 3u);  // the polyline's two ends and the vertex
  EXPECT_NEAR((markers[0].position.cast<double>() - plane.V().row(0).transpose()).norm(), 0.0,
              1e-6);
  EXPECT_NEAR((markers[1].position.cast<double>() - plane.V().row(3).transpose()).norm(), 0.0,
              1e-6);
  EXPECT_NEAR((markers[2].position.cast<double>() - plane.V().row(12).transpose()).norm(), 0.0,
              1e-6);
}

TEST(SourceView, SignatureSeriesMarksComponentChanges) {
  Signature s;
  s.radii = Eigen::Vector4d(1, 2, 3, 4);
  s.lengths = Eigen::Vector4d(1, 2, 2, 0);
  s.components = Eigen::Vector4i(1, 2, 2, 1);
  const render::PlotSeries series = app::signature_series(s, "p");
  EXPECT_EQ(series.x.size(), 4u);
  EXPECT_EQ(series.events, (std::vector<std::size_t>{1, 3}));
}

TEST(SourceView, BestMatchesAreTheSmallestFiniteDistances) {
  const Mesh plane = procedural::plane_patch(1.0, 1.0, 2, 2);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(plane.n_vertices(), 5.0);
  d[4] = 0.5;
  d[7] = 0.25;
  d[2] = std::numeric_limits<double>::infinity();
  const auto markers = app::best_match_markers(plane, d, 2);
  ASSERT_EQ(markers.size(), 2u);
  EXPECT_NEAR((markers[0].position.cast<double>() - plane.V().row(7).transpose()).norm(), 0.0,
              1e-6);
  EXPECT_NEAR((markers[1].position.cast<double>() - plane.V().row(4).transpose()).norm(), 0.0,
              1e-6);
  const std::vector<Eigen::VectorXd> fields = {d};
  EXPECT_EQ(app::finite_max(fields), 5.0);  // the infinity is ignored
}

}  // namespace
}  // namespace gics
