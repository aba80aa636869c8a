// SPDX-License-Identifier: MIT
// The signature plot as files: CSV (one row per sample of every series) and a hand-written SVG
// (axes and ticks as the overlay panel draws them, one polyline per series, split/merge events as
// circles, the isocontour radii as coloured ticks, a legend), so a paper can take the curve as
// vectors. Shared by `gics render --plot-svg`, `gics figure` and the viewer's plot export.
#pragma once

#include "gics/render/scene.h"

#include <string>
#include <vector>

namespace gics::app {

/// "series,index,radius,length,event" rows, one per point, with a header line.
std::string plot_csv(const std::vector<render::PlotSeries>& series);

struct PlotSvgOptions {
  std::string title;
  std::string x_label, y_label;
  std::vector<render::PlotMark> marks;  ///< e.g. the isocontour radii drawn, in their colours
  std::string marks_label = "isocontours drawn";
  /// Size in user units (1 unit = 1 pt when `millimetres` is set, else 1 px).
  double width = 640, height = 400;
  bool millimetres = false;  ///< width and height are millimetres (for print); text is 8 pt
};

/// A standalone SVG document.
std::string plot_svg(const std::vector<render::PlotSeries>& series, const PlotSvgOptions& options);

}  // namespace gics::app
