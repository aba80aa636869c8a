// SPDX-License-Identifier: MIT
// The colormap editor's histogram: how the values on screen spread (every visible shape's), the
// bars coloured by the colormap over the colour range, with a handle at each end of the range
// that the mouse drags to set it (MeshLab's and ParaView's transfer-function editors).
#pragma once

#include "gics/render/colormap.h"

#include <QWidget>

#include <span>
#include <vector>

namespace gics::viewer {

class HistogramWidget : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kBins = 64;

  explicit HistogramWidget(QWidget* parent = nullptr);

  /// The values shown (non-finite ones are left out), the colormap and the colour range.
  void set_values(std::span<const std::span<const float>> values, render::Colormap colormap,
                  float range_min, float range_max);
  const std::vector<int>& counts() const { return counts_; }
  double lo() const { return lo_; }  ///< the histogram's span: the values' and the range's
  double hi() const { return hi_; }
  /// The widget x of value v, and back.
  double x_of(double v) const;
  double value_at(double x) const;
  QSize sizeHint() const override { return {260, 90}; }

 signals:
  /// A handle was dragged: the new colour range (min < max).
  void range_dragged(double min, double max);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  std::vector<int> counts_;
  render::Colormap colormap_ = render::Colormap::viridis;
  double lo_ = 0.0, hi_ = 1.0, min_ = 0.0, max_ = 1.0;
  int dragging_ = 0;  // 0 none, 1 the min handle, 2 the max handle
};

}  // namespace gics::viewer
