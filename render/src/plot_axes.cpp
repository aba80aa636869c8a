// SPDX-License-Identifier: MIT
#include "gics/render/plot_axes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gics::render {
namespace {

double nice_step(double lo, double hi, int count) {
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

// [0, the first tick at or above hi].
std::pair<double, std::vector<double>> axis(double hi, int count) {
  if (!(hi > 0.0) || !std::isfinite(hi)) hi = 1.0;
  const double step = nice_step(0.0, hi, count);
  const double top = std::ceil(hi / step - 1e-9) * step;
  return {top, nice_ticks(0.0, top, count)};
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double step = nice_step(lo, hi, count);
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::string format_tick(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

PlotAxes plot_axes(const std::vector<PlotSeries>& series, const std::vector<PlotMark>& marks,
                   int x_ticks, int y_ticks) {
  double x = 0.0, y = 0.0;
  for (const PlotSeries& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x = std::max(x, static_cast<double>(s.x[i]));
      y = std::max(y, static_cast<double>(s.y[i]));
    }
  for (const PlotMark& m : marks)
    if (std::isfinite(m.x)) x = std::max(x, static_cast<double>(m.x));
  PlotAxes a;
  std::tie(a.x1, a.x_ticks) = axis(x, x_ticks);
  std::tie(a.y1, a.y_ticks) = axis(y, y_ticks);
  return a;
}

}  // namespace gics::render
