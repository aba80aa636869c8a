// SPDX-License-Identifier: MIT
// The signature plot dock: length over radius for every plotted signature (pinned ones and the
// current source's), split/merge events as circles, and the sample under the mouse read out
// and announced (sample_hovered), so the window can draw that isocontour on the shape. The
// legend flows in rows above the axes and the labels sit outside them: no text is clipped at
// any width the dock allows.
#pragma once

#include "gics/render/scene.h"

#include <QWidget>

#include <optional>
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

  /// Where everything goes at the widget's current size: the axes' box, one rectangle per
  /// legend entry (swatch and name), the axis labels. Texts are elided only when one alone is
  /// wider than the widget; `legend_texts` are the strings drawn.
  struct Layout {
    QRectF plot;
    std::vector<QRectF> legend;
    std::vector<QString> legend_texts;
    QRectF x_label, y_label;
    QString x_text, y_text;
  };
  Layout layout() const;
  /// Where sample `sample` of series `series` is drawn (widget coordinates), if it exists.
  std::optional<QPointF> sample_position(int series, int sample) const;

 signals:
  /// The sample under the mouse: series index and sample index, or -1, -1 when none.
  void sample_hovered(int series, int sample);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  QPointF to_widget(const QRectF& r, double x, double y) const;
  /// The nearest sample to p within the pick radius: {series, sample} or {-1, -1}.
  std::pair<int, int> sample_at(QPoint p) const;

  std::vector<render::PlotSeries> series_;
  QString x_label_, y_label_;
  double x_max_ = 1.0, y_max_ = 1.0;
  QPoint hover_{-1, -1};
  std::pair<int, int> hovered_{-1, -1};
};

}  // namespace gics::viewer
