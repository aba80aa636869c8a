// SPDX-License-Identifier: MIT
// The signature plot's axes, shared by the overlay panel and the SVG file (app/plot_export.h)
// so both show the same ranges and ticks.
#pragma once

#include "gics/render/scene.h"

#include <string>
#include <vector>

namespace gics::render {

/// Nice tick values (1, 2, 2.5, 5 × 10^k steps) covering [lo, hi], about `count` of them.
std::vector<double> nice_ticks(double lo, double hi, int count = 5);

/// A tick value as text: up to 4 significant digits, no trailing zeros ("0.25", "1200", "1e-05").
std::string format_tick(double value);

/// Both axes of a plot: they start at 0 (radii from the source, lengths) and end at the first
/// tick at or above the largest finite value of the series and marks.
struct PlotAxes {
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
  std::vector<double> x_ticks, y_ticks;
};
PlotAxes plot_axes(const std::vector<PlotSeries>& series, const std::vector<PlotMark>& marks = {},
                   int x_ticks = 5, int y_ticks = 5);

}  // namespace gics::render
