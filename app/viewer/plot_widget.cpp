// SPDX-License-Identifier: MIT
#include "plot_widget.h"

#include "gics/render/plot_axes.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace gics::viewer {
namespace {

QColor qcolor(const render::Rgba& c) {
  return QColor::fromRgbF(c[0], c[1], c[2], c[3]);
}

}  // namespace

PlotWidget::PlotWidget(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(240, 160);
}

void PlotWidget::set_series(std::vector<render::PlotSeries> series, QString x_label,
                            QString y_label) {
  series_ = std::move(series);
  x_label_ = std::move(x_label);
  y_label_ = std::move(y_label);
  x_max_ = y_max_ = 0.0;
  for (const auto& s : series_) {
    for (const float x : s.x) x_max_ = std::max(x_max_, static_cast<double>(x));
    for (const float y : s.y) y_max_ = std::max(y_max_, static_cast<double>(y));
  }
  if (!(x_max_ > 0.0)) x_max_ = 1.0;
  if (!(y_max_ > 0.0)) y_max_ = 1.0;
  y_max_ *= 1.05;
  update();
}

QRectF PlotWidget::plot_rect() const {
  return QRectF(56, 10, std::max(10, width() - 56 - 12), std::max(10, height() - 10 - 40));
}

QPointF PlotWidget::to_widget(double x, double y) const {
  const QRectF r = plot_rect();
  return {r.left() + x / x_max_ * r.width(), r.bottom() - y / y_max_ * r.height()};
}

QString PlotWidget::readout_at(QPoint p) const {
  double best = 12.0 * 12.0;  // pixels², the pick radius
  QString text;
  for (const auto& s : series_)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const QPointF q = to_widget(s.x[i], s.y[i]) - QPointF(p);
      const double d = q.x() * q.x() + q.y() * q.y();
      if (d < best) {
        best = d;
        text = QString("%1  #%2  r = %3  l = %4")
                   .arg(QString::fromStdString(s.name))
                   .arg(i)
                   .arg(s.x[i], 0, 'g', 4)
                   .arg(s.y[i], 0, 'g', 4);
      }
    }
  return text;
}

void PlotWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), palette().base());
  const QRectF r = plot_rect();
  painter.setPen(palette().text().color());
  painter.drawRect(r);
  const QFontMetrics fm(font());
  for (const double t : render::nice_ticks(0.0, x_max_)) {
    const QPointF a = to_widget(t, 0.0);
    painter.drawLine(a, a + QPointF(0, 4));
    const QString label = QString::number(t, 'g', 3);
    painter.drawText(QPointF(a.x() - fm.horizontalAdvance(label) / 2.0, a.y() + 4 + fm.ascent()),
                     label);
  }
  for (const double t : render::nice_ticks(0.0, y_max_)) {
    const QPointF a = to_widget(0.0, t);
    painter.drawLine(a, a - QPointF(4, 0));
    const QString label = QString::number(t, 'g', 3);
    painter.drawText(
        QPointF(a.x() - 6 - fm.horizontalAdvance(label), a.y() + fm.ascent() / 2.0 - 1), label);
  }
  painter.drawText(QRectF(r.left(), height() - fm.height() - 2, r.width(), fm.height()),
                   Qt::AlignCenter, x_label_);
  painter.save();
  painter.translate(12, r.center().y());
  painter.rotate(-90);
  painter.drawText(QRectF(-r.height() / 2, -fm.height() / 2.0, r.height(), fm.height()),
                   Qt::AlignCenter, y_label_);
  painter.restore();
  if (series_.empty()) {
    painter.drawText(r, Qt::AlignCenter, "click a shape to see its signature");
    return;
  }
  painter.setClipRect(r.adjusted(-4, -4, 4, 4));
  for (std::size_t k = 0; k < series_.size(); ++k) {
    const auto& s = series_[k];
    QPainterPath path;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      i == 0 ? path.moveTo(to_widget(s.x[i], s.y[i])) : path.lineTo(to_widget(s.x[i], s.y[i]));
    painter.setPen(QPen(qcolor(s.color), 1.5));
    painter.setBrush(Qt::NoBrush);
    painter.drawPath(path);
    for (const std::size_t i : s.events)
      if (i < s.x.size()) painter.drawEllipse(to_widget(s.x[i], s.y[i]), 3.0, 3.0);
    const double ly = r.top() + 6 + fm.height() * static_cast<double>(k);
    painter.drawLine(QPointF(r.right() - 150, ly + fm.height() / 2.0),
                     QPointF(r.right() - 132, ly + fm.height() / 2.0));
    painter.drawText(QPointF(r.right() - 128, ly + fm.ascent()), QString::fromStdString(s.name));
  }
  const QString text = readout_at(hover_);
  if (!text.isEmpty()) {
    painter.setClipping(false);
    painter.setPen(palette().text().color());
    painter.drawText(QPointF(r.left() + 6, r.bottom() - 6), text);
  }
}

void PlotWidget::mouseMoveEvent(QMouseEvent* event) {
  hover_ = event->position().toPoint();
  setToolTip(readout_at(hover_));
  update();
}

void PlotWidget::leaveEvent(QEvent*) {
  hover_ = {-1, -1};
  update();
}

}  // namespace gics::viewer
