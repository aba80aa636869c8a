// SPDX-License-Identifier: MIT
#include "params_io.h"

#include <QString>

#include <algorithm>

namespace gics::viewer {
namespace {

QString text(std::string_view s) {
  return QString::fromUtf8(s.data(), static_cast<int>(s.size()));
}

}  // namespace

QVariantMap params_to_map(const ViewerParams& p) {
  return {{"samples", p.samples},
          {"sampling_exponent", p.sampling_exponent},
          {"ls", p.ls},
          {"method", text(to_string(p.method))},
          {"colormap", text(render::colormap_name(p.colormap))},
          {"curve_colormap", text(render::colormap_name(p.curve_colormap))},
          {"normalized", p.normalized},
          {"cone_radius", p.cone_radius},
          {"snap_to_vertex", p.snap_to_vertex},
          {"snap_sketch", p.snap_sketch},
          {"best_matches", p.best_matches},
          {"auto_range", p.auto_range},
          {"range_min", p.range_min},
          {"range_max", p.range_max},
          {"isocontours", p.isocontour_count},
          {"isoline_width", p.isoline_width_px},
          {"curve_width", p.curve_width_px},
          {"show_heatmap", p.show_heatmap},
          {"show_isolines", p.show_isolines},
          {"show_curves", p.show_curves},
          {"show_markers", p.show_markers},
          {"show_overlays", p.show_overlays},
          {"show_plot_overlay", p.show_plot_overlay},
          {"wireframe", p.wireframe},
          {"crest_threshold", p.crest_threshold},
          {"crest_min_length", p.crest_min_length},
          {"crest_types", p.crest_types}};
}

ViewerParams params_from_map(const QVariantMap& m) {
  ViewerParams p;
  const auto get = [&](const char* key, auto fallback) {
    return m.contains(key) ? m.value(key).value<decltype(fallback)>() : fallback;
  };
  p.samples = get("samples", p.samples);
  p.sampling_exponent = get("sampling_exponent", p.sampling_exponent);
  p.ls = get("ls", p.ls);
  try {
    p.method = parse_method(get("method", QString("heat")).toStdString());
    p.colormap = render::parse_colormap(get("colormap", QString("viridis")).toStdString());
    p.curve_colormap =
        render::parse_colormap(get("curve_colormap", QString("magma")).toStdString());
  } catch (const std::exception&) {  // a hand-edited file: keep the defaults
  }
  p.normalized = get("normalized", p.normalized);
  p.cone_radius = std::max(0.0, get("cone_radius", p.cone_radius));
  p.snap_to_vertex = get("snap_to_vertex", p.snap_to_vertex);
  p.snap_sketch = get("snap_sketch", p.snap_sketch);
  p.best_matches = get("best_matches", p.best_matches);
  p.auto_range = get("auto_range", p.auto_range);
  p.range_min = get("range_min", p.range_min);
  p.range_max = get("range_max", p.range_max);
  p.isocontour_count = get("isocontours", p.isocontour_count);
  p.isoline_width_px = get("isoline_width", p.isoline_width_px);
  p.curve_width_px = get("curve_width", p.curve_width_px);
  p.show_heatmap = get("show_heatmap", p.show_heatmap);
  p.show_isolines = get("show_isolines", p.show_isolines);
  p.show_curves = get("show_curves", p.show_curves);
  p.show_markers = get("show_markers", p.show_markers);
  p.show_overlays = get("show_overlays", p.show_overlays);
  p.show_plot_overlay = get("show_plot_overlay", p.show_plot_overlay);
  p.wireframe = get("wireframe", p.wireframe);
  p.crest_threshold = get("crest_threshold", p.crest_threshold);
  p.crest_min_length = get("crest_min_length", p.crest_min_length);
  p.crest_types = get("crest_types", p.crest_types);
  // Out-of-range values from a file are clamped to what the dock accepts.
  p.samples = std::clamp(p.samples, 2, 1000);
  p.isocontour_count = std::clamp(p.isocontour_count, 0, 1000);
  p.best_matches = std::clamp(p.best_matches, 0, 100);
  return p;
}

}  // namespace gics::viewer
