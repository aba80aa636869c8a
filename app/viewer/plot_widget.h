// SPDX-License-Identifier: MIT
// The signature plot dock: length over radius for every plotted signature (pinned ones and the
// current source's), split/merge events as circles, and the sample under the mouse read out.
#pragma once

#include "gics/render/scene.h"

#include <QWidget>

#include <vector>

namespace gics::viewer {

class PlotWidget : public QWidget {
  Q_OBJECT

 public:
  explicit PlotWidget(QWidget* parent = nullptr);

  void set_series(std::vector<render::PlotSeries> series, QString x_label, QString y_label);
  const std::vector<render::PlotSeries>& series() const { return series_; }
  QString x_label() const { return x_label_; }
  QString y_label() const { return y_label_; }
  /// The readout of the sample nearest to widget position p ("" when none).
  QString readout_at(QPoint p) const;
  QSize sizeHint() const override { return {360, 240}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  QRectF plot_rect() const;
  QPointF to_widget(double x, double y) const;

  std::vector<render::PlotSeries> series_;
  QString x_label_, y_label_;
  double x_max_ = 1.0, y_max_ = 1.0;
  QPoint hover_{-1, -1};
};

}  // namespace gics::viewer
