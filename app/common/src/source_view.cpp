// SPDX-License-Identifier: MIT
#include "gics/app/source_view.h"

#include "gics/core/signature/exact_isocontours.h"
#include "gics/core/signature/isocontour.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>

namespace gics::app {
namespace {

Eigen::Vector3f to_float3(const Eigen::Vector3d& p) {
  return p.cast<float>();
}

}  // namespace

namespace {

/// The curves of one level as render curves of one colour, appended to `out`.
void append_curves(const Isocontours& level, const render::Rgb& rgb,
                   std::vector<render::Curve>& out) {
  for (const IsoCurve& c : level.curves) {
    if (c.points.size() < 2) continue;
    render::Curve curve;
    curve.points.reserve(c.points.size());
    for (const auto& p : c.points) curve.points.push_back(to_float3(p));
    curve.closed = c.closed;
    curve.color = {rgb[0], rgb[1], rgb[2], 1.0f};
    out.push_back(std::move(curve));
  }
}

// The isocontours' colours: by radius, from the colormap's dark start to its bright end.
constexpr render::Colormap kContourColormap = render::Colormap::turbo;

/// Curves for every radius, level(r) giving the level set, coloured by radius.
template <class Level>
std::vector<render::Curve> curves_by_radius(std::span<const double> radii,
                                            render::Colormap colormap, const Level& level) {
  std::vector<render::Curve> curves;
  const std::size_t n = radii.size();
  for (std::size_t i = 0; i < n; ++i) {
    const float t = n > 1 ? static_cast<float>(i) / static_cast<float>(n - 1) : 0.0f;
    append_curves(level(radii[i]), render::colormap_color(colormap, t), curves);
  }
  return curves;
}

}  // namespace

std::vector<render::Curve> isocontour_curves(const Mesh& mesh, const Eigen::VectorXd& field,
                                             std::span<const double> radii,
                                             render::Colormap colormap) {
  return curves_by_radius(radii, colormap, [&](double r) { return isocontours(mesh, field, r); });
}

DrawnField solve_drawn_field(const GeodesicSolver& solver, const Source& source) {
  DrawnField field;
  if (const auto* exact = dynamic_cast<const ExactSolver*>(&solver)) {
    field.exact = exact->solve_field(source);
    field.values = field.exact->vertices().values;
  } else {
    field.values = solver.solve(source).values;
  }
  return field;
}

std::vector<render::Curve> isocontour_curves(const Mesh& mesh, const DrawnField& field,
                                             std::span<const double> radii,
                                             render::Colormap colormap) {
  if (!field.exact) return isocontour_curves(mesh, field.values, radii, colormap);
  return curves_by_radius(radii, colormap, [&](double r) {
    return exact_isocontours(mesh, *field.exact, r, kExactCurveSubdivisions).contours;
  });
}

std::vector<render::Marker> source_markers(const Mesh& mesh, const Source& source,
                                           render::Rgba color) {
  std::vector<render::Marker> markers;
  auto add = [&](const Eigen::Vector3d& p) { markers.push_back({to_float3(p), color, 12.0f}); };
  for (const SourceElement& e : source.elements) {
    std::visit(
        [&](const auto& element) {
          using T = std::decay_t<decltype(element)>;
          if constexpr (std::is_same_v<T, int>) {
            add(mesh.V().row(element).transpose());
          } else if constexpr (std::is_same_v<T, SurfacePoint>) {
            add(position(mesh, element));
          } else if (!element.points.empty()) {
            // A polyline is drawn by its ends; its body shows in the field and contours.
            add(position(mesh, element.points.front()));
            if (element.points.size() > 1) add(position(mesh, element.points.back()));
          }
        },
        e);
  }
  return markers;
}

std::vector<double> spread_radii(std::span<const double> radii, int count) {
  std::vector<double> all(radii.begin(), radii.end());
  std::sort(all.begin(), all.end());
  if (count <= 0 || static_cast<std::size_t>(count) >= all.size() || all.empty()) return all;
  const double r_max = all.back();
  std::vector<double> chosen;
  std::vector<bool> used(all.size(), false);
  for (int k = 1; k <= count; ++k) {
    const double target = r_max * static_cast<double>(k) / static_cast<double>(count);
    std::size_t best = all.size();
    for (std::size_t i = 0; i < all.size(); ++i)
      if (!used[i] &&
          (best == all.size() || std::abs(all[i] - target) < std::abs(all[best] - target)))
        best = i;
    if (best == all.size()) break;
    used[best] = true;
    chosen.push_back(all[best]);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

Eigen::Vector3d source_normal(const Mesh& mesh, const Source& source) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto add_vertex = [&](int v, double w) {
    // Area-weighted normals of the faces around v.
    for (const auto fh : mesh.halfedges().vf_range(OpenMesh::VertexHandle(v))) {
      const int f = fh.idx();
      const Eigen::Vector3d a = mesh.V().row(mesh.F()(f, 0)), b = mesh.V().row(mesh.F()(f, 1)),
                            c = mesh.V().row(mesh.F()(f, 2));
      sum += w * (b - a).cross(c - a);
    }
  };
  for (const SourceElement& e : source.elements) {
    std::visit(
        [&](const auto& element) {
          using T = std::decay_t<decltype(element)>;
          if constexpr (std::is_same_v<T, int>) {
            add_vertex(element, 1.0);
          } else if constexpr (std::is_same_v<T, SurfacePoint>) {
            for (int k = 0; k < 3; ++k) add_vertex(mesh.F()(element.face, k), element.bary[k]);
          } else {
            for (const SurfacePoint& q : element.points)
              for (int k = 0; k < 3; ++k) add_vertex(mesh.F()(q.face, k), q.bary[k]);
          }
        },
        e);
  }
  const double n = sum.norm();
  return n > 0.0 && std::isfinite(n) ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
}

std::string radius_axis_label(bool normalized) {
  return normalized ? "geodesic radius r / d_max" : "geodesic radius r (mesh units)";
}

std::string length_axis_label(bool normalized) {
  return normalized ? "isocontour length / d_max" : "isocontour length (mesh units)";
}

SourceView compute_source_view(const Mesh& mesh, const GeodesicSolver& solver, const Source& source,
                               const SignatureOptions& options, int isocontours) {
  SourceView view;
  DrawnField field = solve_drawn_field(solver, source);
  view.field = field.values;
  SignatureOptions with_components = options;
  with_components.components = true;
  view.signature = source_signature(mesh, view.field, source, with_components);
  const Eigen::VectorXd& r = view.signature.radii;
  // Normalized signatures carry radii in units of d_max; the curves live in mesh units.
  const double scale = options.normalized ? view.signature.dmax : 1.0;
  std::vector<double> radii(static_cast<std::size_t>(r.size()));
  for (Eigen::Index i = 0; i < r.size(); ++i) radii[static_cast<std::size_t>(i)] = r[i] * scale;
  view.contour_radii = spread_radii(radii, isocontours);
  view.curves = isocontour_curves(mesh, field, view.contour_radii, kContourColormap);
  const std::size_t n = view.contour_radii.size();
  for (std::size_t i = 0; i < n; ++i) {
    const render::Rgb c = render::colormap_color(
        kContourColormap, n > 1 ? static_cast<float>(i) / static_cast<float>(n - 1) : 0.0f);
    view.plot_marks.push_back(
        {static_cast<float>(view.contour_radii[i] / scale), {c[0], c[1], c[2], 1.0f}});
  }
  view.markers = source_markers(mesh, source);
  return view;
}

render::PlotSeries signature_series(const Signature& s, std::string name, render::Rgba color) {
  render::PlotSeries series;
  series.name = std::move(name);
  series.color = color;
  for (Eigen::Index i = 0; i < s.radii.size(); ++i) {
    series.x.push_back(static_cast<float>(s.radii[i]));
    series.y.push_back(static_cast<float>(s.lengths[i]));
    if (i > 0 && s.components.size() == s.radii.size() && s.components[i] != s.components[i - 1])
      series.events.push_back(static_cast<std::size_t>(i));
  }
  return series;
}

std::vector<Match> best_matches(const Mesh& mesh, const Eigen::VectorXd& distances, int k,
                                double separation) {
  std::vector<Match> out;
  if (k <= 0 || distances.size() != mesh.n_vertices()) return out;
  std::vector<int> order;
  for (Eigen::Index v = 0; v < distances.size(); ++v)
    if (std::isfinite(distances[v])) order.push_back(static_cast<int>(v));
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return distances[a] < distances[b] || (distances[a] == distances[b] && a < b);
  });
  const double s2 = separation > 0.0 && std::isfinite(separation) ? separation * separation : 0.0;
  for (const int v : order) {
    const Eigen::Vector3d x = mesh.V().row(v).transpose();
    const bool apart = std::all_of(out.begin(), out.end(), [&](const Match& m) {
      return (mesh.V().row(m.vertex).transpose() - x).squaredNorm() >= s2;
    });
    if (s2 > 0.0 && !apart) continue;
    out.push_back({v, distances[v]});
    if (static_cast<int>(out.size()) == k) break;
  }
  return out;
}

double match_separation(const Mesh& mesh) {
  if (mesh.n_vertices() == 0) return 0.0;
  const Eigen::Vector3d lo = mesh.V().colwise().minCoeff(), hi = mesh.V().colwise().maxCoeff();
  return 0.05 * (hi - lo).norm();
}

std::vector<render::Marker> match_markers(const Mesh& mesh, const std::vector<Match>& matches,
                                          render::Rgba color) {
  std::vector<render::Marker> markers;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    render::Marker m{mesh.V().row(matches[i].vertex).transpose().cast<float>(), color,
                     i == 0 ? 16.0f : 10.0f};
    m.label = std::to_string(i + 1);
    m.vertex = matches[i].vertex;
    markers.push_back(std::move(m));
  }
  return markers;
}

std::vector<render::Marker> best_match_markers(const Mesh& mesh, const Eigen::VectorXd& distances,
                                               int k, render::Rgba color) {
  return match_markers(mesh, best_matches(mesh, distances, k, match_separation(mesh)), color);
}

std::vector<float> to_float(const Eigen::VectorXd& values) {
  std::vector<float> out(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i)
    out[static_cast<std::size_t>(i)] = static_cast<float>(values[i]);
  return out;
}

double finite_max(std::span<const Eigen::VectorXd> fields) {
  double m = 0.0;
  for (const auto& f : fields)
    for (Eigen::Index i = 0; i < f.size(); ++i)
      if (std::isfinite(f[i])) m = std::max(m, f[i]);
  return m;
}

}  // namespace gics::app
