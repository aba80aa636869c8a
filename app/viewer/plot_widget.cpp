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

constexpr double kMargin = 6.0, kSwatch = 18.0, kPickRadius = 12.0;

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
  // The hovered sample stays while it exists (the window re-sends the series on every change,
  // the hover's own highlight included); gone, the window hears so.
  if (hovered_.first >= 0) {
    const auto k = static_cast<std::size_t>(hovered_.first);
    if (k >= series_.size() || static_cast<std::size_t>(hovered_.second) >= series_[k].x.size()) {
      hovered_ = {-1, -1};
      emit sample_hovered(-1, -1);
    }
  }
  update();
}

PlotWidget::Layout PlotWidget::layout() const {
  Layout L;
  const QFontMetricsF fm(font());
  const double w = width(), line = fm.height();
  const double text_room = std::max(10.0, w - 2.0 * kMargin);
  // the legend: entries flow in rows across the top
  double x = kMargin, y = kMargin;
  for (const auto& s : series_) {
    if (s.name.empty()) continue;
    const QString text =
        fm.elidedText(QString::fromStdString(s.name), Qt::ElideRight, text_room - kSwatch - 4.0);
    const double entry = kSwatch + 4.0 + fm.horizontalAdvance(text);
    if (x > kMargin && x + entry > w - kMargin) {
      x = kMargin;
      y += line;
    }
    L.legend.emplace_back(x, y, entry, line);
    L.legend_texts.push_back(text);
    x += entry + 12.0;
  }
  if (!L.legend.empty()) y += line + 2.0;
  // the y label above the axes, horizontal, so a long one is never cut by the plot's height
  L.y_text = fm.elidedText(y_label_, Qt::ElideRight, text_room);
  L.y_label = QRectF(kMargin, y, fm.horizontalAdvance(L.y_text), line);
  y += line + 2.0;
  double tick_w = 0.0;
  for (const double t : render::nice_ticks(0.0, y_max_))
    tick_w = std::max(tick_w, fm.horizontalAdvance(QString::number(t, 'g', 3)));
  const double left = kMargin + tick_w + 8.0;
  // below the axes: tick labels, then the x label
  const double bottom_band = 4.0 + line + line + 4.0;
  const double right = std::max(left + 10.0, w - kMargin - 0.5 * fm.horizontalAdvance("0.000"));
  L.plot = QRectF(left, y + 0.5 * line, right - left,
                  std::max(10.0, height() - (y + 0.5 * line) - bottom_band));
  L.x_text = fm.elidedText(x_label_, Qt::ElideRight, text_room);
  const double xw = fm.horizontalAdvance(L.x_text);
  const double xl = std::clamp(L.plot.center().x() - 0.5 * xw, kMargin, w - kMargin - xw);
  L.x_label = QRectF(xl, L.plot.bottom() + 4.0 + line, xw, line);
  return L;
}

std::optional<QPointF> PlotWidget::sample_position(int series, int sample) const {
  if (series < 0 || sample < 0 || static_cast<std::size_t>(series) >= series_.size())
    return std::nullopt;
  const auto& s = series_[static_cast<std::size_t>(series)];
  const auto i = static_cast<std::size_t>(sample);
  if (i >= s.x.size() || i >= s.y.size()) return std::nullopt;
  return to_widget(layout().plot, s.x[i], s.y[i]);
}

QPointF PlotWidget::to_widget(const QRectF& r, double x, double y) const {
  return {r.left() + x / x_max_ * r.width(), r.bottom() - y / y_max_ * r.height()};
}

std::pair<int, int> PlotWidget::sample_at(QPoint p) const {
  const QRectF r = layout().plot;
  double best = kPickRadius * kPickRadius;  // pixels²
  std::pair<int, int> hit{-1, -1};
  for (std::size_t k = 0; k < series_.size(); ++k) {
    const auto& s = series_[k];
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const QPointF q = to_widget(r, s.x[i], s.y[i]) - QPointF(p);
      const double d = q.x() * q.x() + q.y() * q.y();
      if (d < best) {
        best = d;
        hit = {static_cast<int>(k), static_cast<int>(i)};
      }
    }
  }
  return hit;
}

QString PlotWidget::readout_at(QPoint p) const {
  const auto [k, i] = sample_at(p);
  if (k < 0) return {};
  const auto& s = series_[static_cast<std::size_t>(k)];
  const auto j = static_cast<std::size_t>(i);
  return QString("%1  #%2  r = %3  l = %4")
      .arg(QString::fromStdString(s.name))
      .arg(i)
      .arg(s.x[j], 0, 'g', 4)
      .arg(s.y[j], 0, 'g', 4);
}

void PlotWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), palette().base());
  const Layout L = layout();
  const QRectF r = L.plot;
  const QColor ink = palette().text().color();
  painter.setPen(ink);
  painter.drawRect(r);
  const QFontMetricsF fm(font());
  for (const double t : render::nice_ticks(0.0, x_max_)) {
    const QPointF a = to_widget(r, t, 0.0);
    painter.drawLine(a, a + QPointF(0, 4));
    const QString label = QString::number(t, 'g', 3);
    painter.drawText(QPointF(a.x() - fm.horizontalAdvance(label) / 2.0, a.y() + 4 + fm.ascent()),
                     label);
  }
  for (const double t : render::nice_ticks(0.0, y_max_)) {
    const QPointF a = to_widget(r, 0.0, t);
    painter.drawLine(a, a - QPointF(4, 0));
    const QString label = QString::number(t, 'g', 3);
    painter.drawText(
        QPointF(a.x() - 6 - fm.horizontalAdvance(label), a.y() + fm.ascent() / 2.0 - 1), label);
  }
  painter.drawText(L.x_label, Qt::AlignLeft | Qt::AlignVCenter, L.x_text);
  painter.drawText(L.y_label, Qt::AlignLeft | Qt::AlignVCenter, L.y_text);
  if (series_.empty()) {
    painter.drawText(r, Qt::AlignCenter, "click a shape to see its signature");
    return;
  }
  std::size_t entry = 0;
  for (const auto& s : series_) {  // the legend, above the axes
    if (s.name.empty()) continue;
    const QRectF e = L.legend[entry];
    painter.setPen(QPen(qcolor(s.color), 2.0));
    painter.drawLine(QPointF(e.left(), e.center().y()),
                     QPointF(e.left() + kSwatch, e.center().y()));
    painter.setPen(ink);
    painter.drawText(e.adjusted(kSwatch + 4.0, 0, 0, 0), Qt::AlignLeft | Qt::AlignVCenter,
                     L.legend_texts[entry]);
    ++entry;
  }
  painter.setClipRect(r.adjusted(-4, -4, 4, 4));
  for (std::size_t k = 0; k < series_.size(); ++k) {
    const auto& s = series_[k];
    QPainterPath path;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      i == 0 ? path.moveTo(to_widget(r, s.x[i], s.y[i]))
             : path.lineTo(to_widget(r, s.x[i], s.y[i]));
    painter.setPen(QPen(qcolor(s.color), 1.5));
    painter.setBrush(Qt::NoBrush);
    painter.drawPath(path);
    for (const std::size_t i : s.events)
      if (i < s.x.size()) painter.drawEllipse(to_widget(r, s.x[i], s.y[i]), 3.0, 3.0);
  }
  if (hovered_.first >= 0) {  // the hovered sample, ringed, and its readout
    const auto& s = series_[static_cast<std::size_t>(hovered_.first)];
    const auto i = static_cast<std::size_t>(hovered_.second);
    painter.setPen(QPen(ink, 1.5));
    painter.drawEllipse(to_widget(r, s.x[i], s.y[i]), 5.0, 5.0);
    painter.setClipping(false);
    const QString text = fm.elidedText(readout_at(hover_), Qt::ElideRight, r.width() - 12.0);
    painter.drawText(QPointF(r.left() + 6, r.bottom() - 6), text);
  }
}

void PlotWidget::mouseMoveEvent(QMouseEvent* event) {
  hover_ = event->position().toPoint();
  setToolTip(readout_at(hover_));
  const auto hit = sample_at(hover_);
  if (hit != hovered_) {
    hovered_ = hit;
    emit sample_hovered(hit.first, hit.second);
  }
  update();
}

void PlotWidget::leaveEvent(QEvent*) {
  hover_ = {-1, -1};
  if (hovered_.first >= 0) {
    hovered_ = {-1, -1};
    emit sample_hovered(-1, -1);
  }
  update();
}

}  // namespace gics::viewer
