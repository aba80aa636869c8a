// SPDX-License-Identifier: MIT
#include "source_view_adapter.h"

#include "gics/core/isocontour.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gics::viewer {

SourceState compute_source_state(const Mesh& mesh, const GeodesicSolver& solver,
                                 const Source& source, const ViewerParams& params) {
  SourceState s;
  s.source = source;
  s.field = solver.solve(source).values;
  s.signature = signature(mesh, s.field, params.signature_options());
  const Eigen::Index n = s.signature.radii.size();
  const int count = std::clamp<int>(params.isocontour_count, 0, static_cast<int>(n));
  for (int j = 0; j < count; ++j) {
    const Eigen::Index i = count == 1 ? n - 1 : (j + 1) * (n - 1) / count;
    const double r =
        params.normalized ? s.signature.radii[i] * s.signature.dmax : s.signature.radii[i];
    const render::Rgb c = render::colormap_color(
        params.curve_colormap, static_cast<float>(j) / static_cast<float>(std::max(1, count - 1)));
    for (const IsoCurve& curve : isocontours(mesh, s.field, r).curves) {
      render::Curve out;
      out.closed = curve.closed;
      out.color = {c[0], c[1], c[2], 1.0f};
      for (const auto& p : curve.points) out.points.push_back(p.cast<float>());
      if (out.points.size() >= 2) s.curves.push_back(std::move(out));
    }
  }
  for (const SourceSegment& seg : source_segments(mesh, source)) {
    const Eigen::Vector3d a = position(mesh, SurfacePoint{seg.face, seg.a_bary});
    const Eigen::Vector3d b = position(mesh, SurfacePoint{seg.face, seg.b_bary});
    if ((a - b).norm() == 0.0) {
      s.markers.push_back({a.cast<float>(), {1.0f, 0.15f, 0.1f, 1.0f}, 14.0f});
    } else {
      render::Curve c;
      c.points = {a.cast<float>(), b.cast<float>()};
      c.color = {1.0f, 0.15f, 0.1f, 1.0f};
      s.curves.push_back(std::move(c));
    }
  }
  return s;
}

std::vector<render::Marker> best_matches(const Mesh& mesh, const Eigen::VectorXd& distances, int k,
                                         const render::Rgba& color) {
  std::vector<int> order(static_cast<std::size_t>(distances.size()));
  std::iota(order.begin(), order.end(), 0);
  std::erase_if(order, [&](int v) { return !std::isfinite(distances[v]); });
  const std::size_t m =
      std::min<std::size_t>(order.size(), static_cast<std::size_t>(std::max(0, k)));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m), order.end(),
                    [&](int a, int b) { return distances[a] < distances[b]; });
  std::vector<render::Marker> out;
  for (std::size_t i = 0; i < m; ++i)
    out.push_back({mesh.V().row(order[i]).transpose().cast<float>(), color, 10.0f});
  return out;
}

render::PlotSeries plot_series(const Signature& signature, const std::string& name,
                               const render::Rgba& color) {
  render::PlotSeries s;
  s.name = name;
  s.color = color;
  for (Eigen::Index i = 0; i < signature.radii.size(); ++i) {
    s.x.push_back(static_cast<float>(signature.radii[i]));
    s.y.push_back(static_cast<float>(signature.lengths[i]));
    if (i > 0 && signature.components.size() == signature.radii.size() &&
        signature.components[i] != signature.components[i - 1])
      s.events.push_back(static_cast<std::size_t>(i));
  }
  return s;
}

}  // namespace gics::viewer
