// SPDX-License-Identifier: MIT
#include "histogram_widget.h"

#include <QMouseEvent>
#include <QPainter>

#include <algorithm>
#include <cmath>

namespace gics::viewer {
namespace {

constexpr double kPad = 8.0;

}  // namespace

HistogramWidget::HistogramWidget(QWidget* parent) : QWidget(parent), counts_(kBins, 0) {
  setObjectName("histogram");
  setMinimumHeight(70);
  setMouseTracking(true);
  setToolTip("the values on screen; drag the handles to set the colour range");
}

void HistogramWidget::set_values(std::span<const std::span<const float>> values,
                                 render::Colormap colormap, float range_min, float range_max) {
  colormap_ = colormap;
  min_ = range_min;
  max_ = range_max;
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (const auto& shape : values)
    for (const float v : shape)
      if (std::isfinite(v)) {
        lo = std::min(lo, static_cast<double>(v));
        hi = std::max(hi, static_cast<double>(v));
      }
  if (!(lo <= hi)) lo = hi = 0.0;
  lo_ = std::min(lo, min_);
  hi_ = std::max(hi, max_);
  if (!(hi_ > lo_)) hi_ = lo_ + 1.0;
  std::fill(counts_.begin(), counts_.end(), 0);
  for (const auto& shape : values)
    for (const float v : shape)
      if (std::isfinite(v)) {
        const int bin = static_cast<int>((v - lo_) / (hi_ - lo_) * kBins);
        ++counts_[static_cast<std::size_t>(std::clamp(bin, 0, kBins - 1))];
      }
  update();
}

double HistogramWidget::x_of(double v) const {
  return kPad + (v - lo_) / (hi_ - lo_) * (width() - 2.0 * kPad);
}

double HistogramWidget::value_at(double x) const {
  return lo_ + (x - kPad) / std::max(1.0, width() - 2.0 * kPad) * (hi_ - lo_);
}

void HistogramWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().base());
  const int top = *std::max_element(counts_.begin(), counts_.end());
  const double h = height() - 2.0 * kPad, w = (width() - 2.0 * kPad) / kBins;
  for (int b = 0; b < kBins; ++b) {
    if (counts_[static_cast<std::size_t>(b)] == 0) continue;
    // the bar in the colour its values get: the colormap over [min, max], clamped
    const double centre = lo_ + (b + 0.5) / kBins * (hi_ - lo_);
    const double t = max_ > min_ ? std::clamp((centre - min_) / (max_ - min_), 0.0, 1.0) : 0.0;
    const render::Rgb c = render::colormap_color(colormap_, static_cast<float>(t));
    // square-root heights, so a long tail of few values still shows
    const double bar =
        h * std::sqrt(static_cast<double>(counts_[static_cast<std::size_t>(b)]) / std::max(1, top));
    painter.fillRect(QRectF(kPad + b * w, kPad + h - bar, std::max(1.0, w - 1.0), bar),
                     QColor::fromRgbF(c[0], c[1], c[2]));
  }
  painter.setPen(QPen(palette().text().color(), 2.0));
  for (const double v : {min_, max_}) {
    const double x = x_of(v);
    painter.drawLine(QPointF(x, kPad / 2), QPointF(x, height() - kPad / 2));
  }
}

void HistogramWidget::mousePressEvent(QMouseEvent* event) {
  const double x = event->position().x();
  dragging_ = std::abs(x - x_of(min_)) <= std::abs(x - x_of(max_)) ? 1 : 2;
  mouseMoveEvent(event);
}

void HistogramWidget::mouseMoveEvent(QMouseEvent* event) {
  if (dragging_ == 0 || !(event->buttons() & Qt::LeftButton)) return;
  const double v = value_at(event->position().x());
  const double gap = 1e-6 * (hi_ - lo_);
  if (dragging_ == 1)
    min_ = std::min(v, max_ - gap);
  else
    max_ = std::max(v, min_ + gap);
  update();
  emit range_dragged(min_, max_);
}

void HistogramWidget::mouseReleaseEvent(QMouseEvent*) {
  dragging_ = 0;
}

}  // namespace gics::viewer
