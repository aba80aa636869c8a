// SPDX-License-Identifier: MIT
// The signature plot as files: CSV (one row per sample of every series) and a hand-written SVG
// (axes, ticks, one polyline per series, split/merge events as circles, a legend).
#pragma once

#include "gics/render/scene.h"

#include <string>
#include <vector>

namespace gics::viewer {

/// "series,index,radius,length,event" rows, one per point, with a header line.
std::string plot_csv(const std::vector<render::PlotSeries>& series);

/// A standalone SVG document of width×height user units.
std::string plot_svg(const std::vector<render::PlotSeries>& series, const std::string& x_label,
                     const std::string& y_label, int width = 640, int height = 400);

/// Nice tick values covering [lo, hi] (about `count` of them).
std::vector<double> nice_ticks(double lo, double hi, int count = 5);

}  // namespace gics::viewer
