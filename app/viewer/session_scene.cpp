// SPDX-License-Identifier: MIT
// What the Session's state shows: the render::Scene's quantities and style, the overlays, the
// plotted signatures and the hover readout (the heatmaps are session_heatmaps.cpp's).
#include "session.h"

#include "session_jobs.h"
#include "sketch.h"

#include "gics/app/source_view.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gics::viewer {
namespace {

const render::Rgba kCurrentColor = {0.05f, 0.05f, 0.05f, 1.0f};
// Bright, and every curve gets a dark edge (curve_outline_px): the sketch reads on dark heatmaps
// (it was black, invisible on viridis' dark end) and on light ones.
const render::Rgba kSketchColor = {1.0f, 0.55f, 0.0f, 1.0f};
const render::Rgba kMatchColor = app::kMatchMarkerColor;
// Measured geodesics: a bright cyan, brighter than viridis' blues and absent from magma (a
// hot pink was lost on magma's purples).
const render::Rgba kMeasureColor = {0.0f, 0.85f, 1.0f, 1.0f};
// The isocontour of the plot sample under the mouse: magenta, on no colormap's path.
const render::Rgba kHoverColor = {1.0f, 0.0f, 0.85f, 1.0f};
const render::Rgba kRidgeColor = {0.95f, 0.55f, 0.0f, 1.0f};
const render::Rgba kValleyColor = {0.0f, 0.6f, 0.45f, 1.0f};

// Curve matching: red (near) to blue (far).
render::Rgba near_far_color(double t) {
  const float u = static_cast<float>(std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0));
  return {1.0f - u, 0.0f, u, 1.0f};
}

// Equal quantities are not set again, so the renderer does not re-upload them (STYLE.md §12).
bool same_curves(const std::vector<render::Curve>& a, const std::vector<render::Curve>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const render::Curve& x, const render::Curve& y) {
                      return x.points == y.points && x.colors == y.colors && x.color == y.color &&
                             x.closed == y.closed;
                    });
}

bool same_markers(const std::vector<render::Marker>& a, const std::vector<render::Marker>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const render::Marker& x, const render::Marker& y) {
                      return x.position == y.position && x.color == y.color &&
                             x.size_px == y.size_px && x.label == y.label;
                    });
}

// The point halfway along a polyline (by length): where a measurement's label is anchored.
Eigen::Vector3d path_midpoint(const std::vector<Eigen::Vector3d>& p) {
  double total = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) total += (p[i] - p[i - 1]).norm();
  double left = 0.5 * total;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double d = (p[i] - p[i - 1]).norm();
    if (d >= left && d > 0.0) return p[i - 1] + (left / d) * (p[i] - p[i - 1]);
    left -= d;
  }
  return p.back();
}

// The path's label, two short lines ("#1  0.523412", "straight 0.40123  ×1.305") that fit in a
// small cell.
std::string measurement_label(std::size_t i, const Measurement& m) {
  return QString("#%1  %2\nstraight %3  ×%4")
      .arg(i + 1)
      .arg(m.path.length, 0, 'g', 6)
      .arg(m.straight, 0, 'g', 6)
      .arg(m.path.length / m.straight, 0, 'f', 3)
      .toStdString();
}

}  // namespace

std::vector<Session::MatchRow> Session::matches() const {
  std::vector<MatchRow> rows;
  for (std::size_t i = 0; i < state_.shapes.size(); ++i) {
    const std::vector<app::Match>& m = state_.shapes[i].matches;
    for (std::size_t r = 0; r < m.size(); ++r)
      rows.push_back({i, static_cast<int>(r + 1), m[r].vertex, m[r].distance});
  }
  return rows;
}

void Session::turn_to_vertex(std::size_t shape, int vertex) {
  if (shape >= state_.shapes.size()) return;
  const render::ShapeView& view = *state_.shapes[shape].view;
  if (vertex < 0 || vertex >= view.normals().rows()) return;
  // the vertex's normal as drawn: turned upright like the shape (Renderer::model_view)
  const Eigen::Vector3f n = render::up_rotation(view.up) * view.normals().row(vertex).transpose();
  render::Scene& scene = state_.scene;
  if (scene.shared_camera) {
    scene.camera.face({n.x(), n.y(), n.z()});
  } else {
    scene.cell_cameras.resize(scene.shapes.size(), scene.camera);
    scene.cell_cameras[shape].face({n.x(), n.y(), n.z()});
  }
  camera_turned(shape);
}

void Session::set_shape_look(std::size_t shape, render::Rgb color, float opacity) {
  if (shape >= state_.shapes.size()) return;
  render::ShapeView& view = *state_.shapes[shape].view;
  for (float& c : color) c = std::isfinite(c) ? std::clamp(c, 0.0f, 1.0f) : 0.78f;
  view.base_color = color;
  view.opacity = std::isfinite(opacity) ? std::clamp(opacity, 0.05f, 1.0f) : 1.0f;
  emit changed();
}

void Session::import_values(std::size_t shape, Eigen::VectorXd values, std::string name) {
  if (shape >= state_.shapes.size()) throw InvalidArgument("no such shape");
  ViewerShape& s = state_.shapes[shape];
  if (values.size() != s.mesh->n_vertices())
    throw InvalidArgument(name + ": " + std::to_string(values.size()) + " values for " + s.name() +
                          " with " + std::to_string(s.mesh->n_vertices()) + " vertices");
  s.imported = std::move(values);
  s.imported_name = std::move(name);
  show_imported_ = true;
  refresh_scene();
  emit changed();
}

void Session::set_show_imported(bool on) {
  show_imported_ = on;
  refresh_scene();
  emit changed();
}

void Session::clear_imported_values() {
  for (ViewerShape& s : state_.shapes) {
    s.imported.resize(0);
    s.imported_name.clear();
  }
  refresh_scene();
  emit changed();
}

void Session::camera_turned(std::optional<std::size_t> cell) {
  render::Scene& scene = state_.scene;
  if (cell || scene.shared_camera)
    scene.reframe(cell.value_or(0));
  else
    for (std::size_t i = 0; i < scene.shapes.size(); ++i) scene.reframe(i);
  emit changed();
}

void Session::set_plot_hover(int series, int sample) {
  std::optional<double> radius;
  // the current source's curve is the last plotted (plotted()); pins have no field on screen
  if (state_.source && series >= 0 && static_cast<std::size_t>(series) == state_.pinned.size() &&
      sample >= 0 && sample < state_.source->signature.radii.size()) {
    const double scale = state_.params.normalized ? state_.source->signature.dmax : 1.0;
    radius = state_.source->signature.radii[sample] * scale;
  }
  if (radius == hover_radius_) return;
  hover_radius_ = radius;
  refresh_scene();
  emit changed();
}

bool Session::plot_normalized() const {
  if (state_.params.normalized) return true;
  double lo = std::numeric_limits<double>::max(), hi = 0.0;
  for (const PlottedSignature& p : state_.pinned) {
    lo = std::min(lo, p.signature.dmax);
    hi = std::max(hi, p.signature.dmax);
  }
  if (state_.source) {
    lo = std::min(lo, state_.source->signature.dmax);
    hi = std::max(hi, state_.source->signature.dmax);
  }
  return lo > 0.0 && hi > kPlotScaleRatio * lo;
}

std::vector<PlottedSignature> Session::plotted() const {
  std::vector<PlottedSignature> out = state_.pinned;
  if (state_.source) {
    // Each pin says how far it is from the current signature: D_GICS is what the heatmap shows.
    for (PlottedSignature& p : out) {
      try {
        const double d = signature_distance(p.signature, state_.source->signature);
        p.label += QString("  (D_GICS to %1: %2)")
                       .arg(QString::fromStdString(state_.source->label))
                       .arg(d, 0, 'g', 4)
                       .toStdString();
      } catch (const std::exception&) {  // signatures of different options: no distance
      }
    }
    out.push_back({state_.source->label, state_.source->signature, kCurrentColor});
  }
  // Signatures of shapes of different scales, each over its d_max (plot_normalized()): in
  // mesh units the smaller shapes' curves would be squashed at the origin.
  if (!state_.params.normalized && plot_normalized())
    for (PlottedSignature& p : out)
      if (p.signature.dmax > 0.0) {
        p.signature.radii /= p.signature.dmax;
        p.signature.lengths /= p.signature.dmax;
      }
  return out;
}

QString Session::readout(std::size_t shape, int vertex, int face) const {
  if (shape >= state_.shapes.size()) return {};
  const ViewerShape& s = state_.shapes[shape];
  if (vertex < 0 || vertex >= s.mesh->n_vertices()) return {};
  const Eigen::Vector3d x = s.mesh->V().row(vertex).transpose();
  QString text = QString("%1  vertex %2").arg(QString::fromStdString(s.name())).arg(vertex);
  if (face >= 0) text += QString("  face %1").arg(face);
  text += QString("  at (%1, %2, %3)")
              .arg(x.x(), 0, 'g', 4)
              .arg(x.y(), 0, 'g', 4)
              .arg(x.z(), 0, 'g', 4);
  try {
    if (!s.curvature)
      s.curvature = std::make_shared<const Curvature>(principal_curvatures(*s.mesh));
    const Eigen::Vector3d n = s.curvature->normals.row(vertex).transpose();
    text += QString("  normal (%1, %2, %3)  k1 %4  k2 %5")
                .arg(n.x(), 0, 'f', 2)
                .arg(n.y(), 0, 'f', 2)
                .arg(n.z(), 0, 'f', 2)
                .arg(s.curvature->k_max[vertex], 0, 'g', 3)
                .arg(s.curvature->k_min[vertex], 0, 'g', 3);
  } catch (const std::exception&) {  // no curvature on this mesh: the rest still reads
  }
  if (state_.source && state_.source->shape_id == s.id() && vertex < state_.source->field.size())
    text += QString("  geodesic distance %1").arg(state_.source->field[vertex], 0, 'g', 5);
  const bool row_mode = state_.soft_map && state_.soft_map->map && state_.soft_map->vertex >= 0;
  if (row_mode && s.id() == state_.soft_map->target_id) {
    // The target shows the clicked vertex's distribution, not D_GICS: say what is on screen.
    const auto& P = state_.soft_map->map->probabilities;
    if (vertex < P.cols())
      text +=
          QString("  soft map probability %1").arg(P(state_.soft_map->vertex, vertex), 0, 'g', 4);
  } else if (vertex < s.heatmap.size()) {
    text += QString("  D_GICS %1").arg(s.heatmap[vertex], 0, 'g', 5);
    if (s.sampled) {
      const auto n = static_cast<qsizetype>(s.sampled->samples.size());
      if (s.heatmap_refined)
        text += QString(" (map from %1 samples)").arg(n);
      else if (s.heatmap_refining)
        text += QString(" (from %1 samples, refining)").arg(n);
      else if (!s.sampled_final)
        text += QString(" (from %1 first samples; the others compute)").arg(n);
      else
        text += QString(" (interpolated from %1 samples; not refined)").arg(n);
    }
  } else if (state_.source && !s.has_descriptors())
    text += QString("  D_GICS: descriptors %1").arg(to_string(s.descriptor_status));
  return text;
}

void Session::refresh_scene() {
  render::Scene& scene = state_.scene;
  const ViewerParams& p = state_.params;
  // Imported values, while shown, take every shape's colours (one colorbar reads them).
  const bool imported_mode =
      show_imported_ && std::any_of(state_.shapes.begin(), state_.shapes.end(),
                                    [](const ViewerShape& s) { return s.imported.size() > 0; });
  const bool heat_mode = p.show_heatmap && state_.source &&
                         std::any_of(state_.shapes.begin(), state_.shapes.end(),
                                     [](const ViewerShape& s) { return s.heatmap.size() > 0; });
  double crest_distance_max = 0.0;  // one red-to-blue scale over every shape
  for (const ViewerShape& s : state_.shapes)
    for (Eigen::Index i = 0; i < s.crest_distances.size(); ++i)
      if (std::isfinite(s.crest_distances[i]))
        crest_distance_max = std::max(crest_distance_max, s.crest_distances[i]);
  for (ViewerShape& s : state_.shapes) {
    const bool is_source = state_.source && state_.source->shape_id == s.id();
    // scalar: D_GICS in heat mode, else the source's distance field on its own shape
    const Eigen::VectorXd* values = nullptr;
    if (heat_mode && s.heatmap.size() > 0)
      values = &s.heatmap;
    else if (!heat_mode && is_source)
      values = &state_.source->field;
    Eigen::VectorXd row;  // soft map mode: the clicked vertex's distribution on the target
    const bool row_mode = state_.soft_map && state_.soft_map->map && state_.soft_map->vertex >= 0;
    if (row_mode && s.id() == state_.soft_map->target_id) {
      row = state_.soft_map->map->probabilities.row(state_.soft_map->vertex).transpose();
      values = &row;
    }
    if (imported_mode) values = s.imported.size() > 0 ? &s.imported : nullptr;
    if (values) {
      std::vector<float> scalar = app::to_float(*values);
      if (scalar != s.view->scalar()) s.view->set_scalar(std::move(scalar));
    } else if (s.view->has_scalar()) {
      s.view->clear_scalar();
    }
    // curves: isocontours on the source shape, the sketch being drawn
    std::vector<render::Curve> curves;
    // matching curves: the crest lines coloured by distance say it all (no isocontours, no
    // per-vertex best matches, which would hide them)
    const bool curve_mode = p.show_crest_lines && state_.curve_query &&
                            std::any_of(state_.shapes.begin(), state_.shapes.end(),
                                        [](const ViewerShape& x) { return x.crest_best >= 0; });
    if (is_source && p.show_curves && !curve_mode) curves = state_.source->curves;
    if (is_source && hover_radius_ && !curve_mode) {  // the plot's hovered sample, on the shape
      const double radius[1] = {*hover_radius_};
      for (render::Curve& c :
           app::isocontour_curves(*s.mesh, state_.source->field, radius, p.curve_colormap)) {
        c.color = kHoverColor;
        c.colors.clear();
        curves.push_back(std::move(c));
      }
    }
    if (state_.sketch && state_.sketch->shape_id == s.id() && !state_.sketch->clicks.empty()) {
      const SurfacePolyline line = sketched_polyline(s, *state_.sketch);
      render::Curve c;
      c.color = kSketchColor;
      for (const SurfacePoint& q : line.points)
        c.points.push_back(position(*s.mesh, q).cast<float>());
      if (c.points.size() >= 2) curves.push_back(std::move(c));
    }
    if (p.show_crest_lines && s.crest_lines) {
      const bool matching = s.crest_distances.size() > 0;
      const std::vector<CrestLine>& lines = s.crest_lines->lines;
      for (std::size_t i = 0; i < lines.size(); ++i) {
        render::Curve c;
        c.closed = lines[i].closed;
        for (const Eigen::Vector3d& q : lines[i].positions) c.points.push_back(q.cast<float>());
        if (matching)
          c.color = near_far_color(s.crest_distances[static_cast<Eigen::Index>(i)] /
                                   std::max(crest_distance_max, 1e-300));
        else
          c.color = lines[i].type == CrestType::ridge ? kRidgeColor : kValleyColor;
        if (c.points.size() >= 2) curves.push_back(std::move(c));
      }
    }
    std::vector<render::Label> labels;
    for (std::size_t i = 0; i < state_.measurements.size(); ++i) {
      const Measurement& m = state_.measurements[i];
      if (m.shape_id != s.id() || !m.done || m.positions.size() < 2) continue;
      render::Curve c;
      c.color = kMeasureColor;
      for (const Eigen::Vector3d& q : m.positions) c.points.push_back(q.cast<float>());
      curves.push_back(std::move(c));
      labels.push_back(
          {path_midpoint(m.positions).cast<float>(), measurement_label(i, m), kMeasureColor});
    }
    s.view->set_labels(std::move(labels));
    if (!same_curves(curves, s.view->curves())) s.view->set_curves(std::move(curves));
    // markers: the source, the best matches, the sketch's clicks
    std::vector<render::Marker> markers;
    s.matches.clear();
    if (s.heatmap.size() > 0 && p.best_matches > 0 && !curve_mode)
      s.matches =
          app::best_matches(*s.mesh, s.heatmap, p.best_matches, app::match_separation(*s.mesh));
    if (p.show_markers) {
      markers = app::match_markers(*s.mesh, s.matches, kMatchColor);
      if (is_source && !curve_mode)
        markers.insert(markers.end(), state_.source->markers.begin(), state_.source->markers.end());
    }
    if (p.show_crest_lines && s.crest_lines && s.crest_best >= 0) {  // the best match, marked
      const std::vector<Eigen::Vector3d>& q =
          s.crest_lines->lines[static_cast<std::size_t>(s.crest_best)].positions;
      const std::size_t step = std::max<std::size_t>(1, q.size() / 8);
      for (std::size_t k = 0; k < q.size(); k += step)
        markers.push_back({q[k].cast<float>(), kMatchColor, 10.0f});
    }
    if (state_.soft_map && state_.soft_map->map && state_.soft_map->vertex >= 0 &&
        state_.soft_map->source_id == s.id())
      markers.push_back({s.mesh->V().row(state_.soft_map->vertex).transpose().cast<float>(),
                         kSourceColor, 12.0f});
    if (state_.sketch && state_.sketch->shape_id == s.id())
      for (const SurfacePoint& q : state_.sketch->clicks)
        markers.push_back({position(*s.mesh, q).cast<float>(), kSketchColor, 9.0f});
    for (const Measurement& m : state_.measurements)  // A and B, also while computing
      if (m.shape_id == s.id())
        for (const SurfacePoint& q : {m.a, m.b})
          markers.push_back({position(*s.mesh, q).cast<float>(), kMeasureColor, 9.0f});
    if (state_.measure_start && state_.measure_start->shape_id == s.id())
      markers.push_back(
          {position(*s.mesh, state_.measure_start->a).cast<float>(), kMeasureColor, 11.0f});
    if (!same_markers(markers, s.view->markers())) s.view->set_markers(std::move(markers));
  }
  // one style for every shape, so one colorbar reads them all
  render::ScalarStyle& style = scene.scalar;
  style.colormap = p.colormap;
  style.isoline_width_px = p.isoline_width_px;
  style.isolines = false;
  style.isoline_levels.clear();
  float max = 1.0f, min = 0.0f;
  const bool row_mode = state_.soft_map && state_.soft_map->map && state_.soft_map->vertex >= 0;
  if (imported_mode) {
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    std::string names;
    for (const ViewerShape& s : state_.shapes)
      if (s.imported.size() > 0) {
        for (const double v : s.imported)
          if (std::isfinite(v)) {
            lo = std::min(lo, static_cast<float>(v));
            hi = std::max(hi, static_cast<float>(v));
          }
        if (names.find(s.imported_name) == std::string::npos) {
          if (!names.empty()) names += ", ";
          names += s.imported_name;
        }
      }
    if (lo <= hi) {
      min = lo;
      max = hi;
    }
    scene.overlays.colorbar_label = "imported " + names;
  } else if (row_mode) {
    max = static_cast<float>(
        state_.soft_map->map->probabilities.row(state_.soft_map->vertex).maxCoeff());
    scene.overlays.colorbar_label = "soft map probability";
  } else if (heat_mode) {
    max = state_.heatmap_max;
    scene.overlays.colorbar_label = "D_GICS";
  } else if (state_.source) {
    max = static_cast<float>(state_.source->signature.dmax);
    scene.overlays.colorbar_label = "geodesic distance";
    if (p.show_isolines) {
      style.isolines = true;
      // The isocontours' radii (spread evenly, in mesh units like the field), at most 128.
      for (const double r : state_.source->contour_radii)
        if (style.isoline_levels.size() < 128)
          style.isoline_levels.push_back(static_cast<float>(r));
    }
  }
  style.min = p.auto_range ? min : p.range_min;
  style.max = p.auto_range ? std::max(max, 1e-12f) : p.range_max;
  if (style.max <= style.min) style.max = style.min + 1e-6f;
  scene.curve_width_px = p.curve_width_px;
  scene.curve_outline_px = 0.6f;
  scene.wireframe = p.wireframe;
  refresh_overlays();
}

void Session::refresh_overlays() {
  render::Overlays& o = state_.scene.overlays;
  const ViewerParams& p = state_.params;
  o.enabled = p.show_overlays;
  o.text.clear();
  if (state_.source) o.text.push_back("source: " + state_.source->label);
  if (state_.soft_map)
    if (const auto a = state_.index_of(state_.soft_map->source_id))
      if (const auto b = state_.index_of(state_.soft_map->target_id)) {
        // ASCII (the overlay font has no arrows), short (clear of the cell labels)
        std::string line = "soft map " + state_.shapes[*a].name() + "->" + state_.shapes[*b].name();
        if (!state_.soft_map->map)
          line += " (computing)";
        else if (state_.soft_map->vertex >= 0)
          line = "soft map v:" + std::to_string(state_.soft_map->vertex);
        o.text.push_back(std::move(line));
      }
  // The curve matches stay on screen while the query does (the status bar's hover readout used
  // to replace them for good).
  if (state_.curve_query && !curve_matches_.isEmpty())
    o.text.push_back(curve_matches_.toStdString());
  // The last measurements' readouts (each path's label repeats its numbers).
  constexpr std::size_t kShownMeasurements = 3;
  const std::size_t n = state_.measurements.size();
  const std::size_t first = n > kShownMeasurements ? n - kShownMeasurements : 0;
  if (first > 0)
    o.text.push_back(std::to_string(first) + " earlier measurement" + (first == 1 ? "" : "s") +
                     " (Ctrl+Z removes the last, Source → Clear measurements all)");
  for (std::size_t i = first; i < n; ++i) o.text.push_back(measurement_text(i).toStdString());
  if (state_.measure_start)
    if (const auto index = state_.index_of(state_.measure_start->shape_id))
      o.text.push_back("measure: A on " + state_.shapes[*index].name() + ", click B");
  o.plot = p.show_plot_overlay;
  o.plot_title = "signature";
  o.plot_x_label = app::radius_axis_label(plot_normalized());
  o.plot_y_label = app::length_axis_label(plot_normalized());
  o.plot_series.clear();
  o.plot_marks.clear();
  if (state_.source && p.show_curves) o.plot_marks = state_.source->plot_marks;
  if (state_.source && !p.normalized && plot_normalized() && state_.source->signature.dmax > 0.0)
    for (render::PlotMark& m : o.plot_marks)  // over d_max, like the curves (plotted())
      m.x /= static_cast<float>(state_.source->signature.dmax);
  for (const PlottedSignature& s : plotted())
    o.plot_series.push_back(app::signature_series(s.signature, s.label, s.color));
}

}  // namespace gics::viewer
