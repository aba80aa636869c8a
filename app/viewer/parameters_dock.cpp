// SPDX-License-Identifier: MIT
#include "parameters_dock.h"

#include "histogram_widget.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QGroupBox>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <cmath>

namespace gics::viewer {
namespace {

// The sampling combo: the paper's three functions, then a free exponent.
constexpr std::array<double, 3> kExponents = {1.0, 2.0, 4.0};

QDoubleSpinBox* spin(double lo, double hi, double step, int decimals) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi);
  s->setSingleStep(step);
  s->setDecimals(decimals);
  return s;
}

QComboBox* colormap_combo() {
  auto* c = new QComboBox;
  for (const render::Colormap m : render::kColormaps)
    c->addItem(QString::fromUtf8(render::colormap_name(m).data(),
                                 static_cast<int>(render::colormap_name(m).size())));
  return c;
}

// Wheel events over a spin box or combo box that does not have the focus go on to the scroll
// area: one notch while scrolling the dock must not turn n = 100 into 99 and restart every
// descriptor. Once clicked (focused), the wheel edits as usual.
class WheelGuard : public QObject {
 public:
  using QObject::QObject;
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() == QEvent::Wheel)
      if (const auto* w = qobject_cast<QWidget*>(watched); w && !w->hasFocus()) {
        event->ignore();  // propagates to the parent: the dock scrolls
        return true;
      }
    return QObject::eventFilter(watched, event);
  }
};

}  // namespace

ParametersWidget::ParametersWidget(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* computation = new QGroupBox("Signature");
  auto* cf = new QFormLayout(computation);
  samples_ = new QSpinBox;
  samples_->setRange(2, 1000);
  samples_->setToolTip("n, the number of radii of a signature");
  cf->addRow("samples n", samples_);
  sampling_ = new QComboBox;
  sampling_->addItems({"x", "x²", "x⁴", "x^p"});
  cf->addRow("sampling f", sampling_);
  exponent_ = spin(0.1, 16.0, 0.5, 2);
  cf->addRow("exponent p", exponent_);
  ls_ = spin(0.01, 100.0, 0.25, 2);
  ls_->setToolTip("l_s: radii r_i = f(i·l_s/n)·d_max/f(l_s)");
  cf->addRow("l_s", ls_);
  method_ = new QComboBox;
  for (const Method m : {Method::heat, Method::exact, Method::fmm, Method::dijkstra})
    method_->addItem(QString::fromUtf8(to_string(m).data(), static_cast<int>(to_string(m).size())),
                     static_cast<int>(m));
  cf->addRow("geodesics", method_);
  normalized_ = new QCheckBox("normalized by d_max");
  cf->addRow(normalized_);
  cone_radius_ = spin(0.0, 16.0, 0.25, 2);
  cone_radius_->setSpecialValueText("off");
  cone_radius_->setSuffix(" mean edges");
  cone_radius_->setToolTip(
      "Below this radius the isocurve length is θ·r, θ the source's cone angle, instead of the "
      "level-set polygon of the triangulation (issue 19; 1 is chosen for independently "
      "remeshed shapes, docs/RESULTS.md §8). Off: the paper's GICS.");
  cf->addRow("cone model below", cone_radius_);
  snap_ = new QCheckBox("click picks the nearest vertex");
  cf->addRow(snap_);
  snap_sketch_ = new QCheckBox("sketch snaps to geodesics");
  snap_sketch_->setObjectName("snap_sketch");
  snap_sketch_->setToolTip(
      "Join the sketched points by exact geodesics (an exact solve from each point, off the UI "
      "thread) instead of shortest edge paths");
  cf->addRow(snap_sketch_);
  matches_ = new QSpinBox;
  matches_->setRange(0, 100);
  cf->addRow("best matches", matches_);
  layout->addWidget(computation);

  auto* style = new QGroupBox("Style");
  auto* sf = new QFormLayout(style);
  colormap_ = colormap_combo();
  sf->addRow("colormap", colormap_);
  auto_range_ = new QCheckBox("automatic range");
  auto_range_->setObjectName("auto_range");
  sf->addRow(auto_range_);
  range_min_ = spin(-1e9, 1e9, 0.1, 4);
  range_max_ = spin(-1e9, 1e9, 0.1, 4);
  sf->addRow("range min", range_min_);
  sf->addRow("range max", range_max_);
  histogram_ = new HistogramWidget;
  sf->addRow(histogram_);
  // Dragging a handle sets the range by hand, as typing it does.
  connect(histogram_, &HistogramWidget::range_dragged, this, [this](double lo, double hi) {
    {
      const QSignalBlocker a(auto_range_), b(range_min_), c(range_max_);
      auto_range_->setChecked(false);
      range_min_->setValue(lo);
      range_max_->setValue(hi);
    }
    on_edit();
  });
  contours_ = new QSpinBox;
  contours_->setRange(0, 1000);
  contours_->setToolTip("geometric isocontours drawn on the source shape");
  sf->addRow("isocontours", contours_);
  curve_colormap_ = colormap_combo();
  sf->addRow("isocontour colors", curve_colormap_);
  curve_width_ = spin(0.5, 20.0, 0.5, 1);
  sf->addRow("isocontour width", curve_width_);
  isoline_width_ = spin(0.5, 20.0, 0.5, 1);
  sf->addRow("isoline width", isoline_width_);
  layout->addWidget(style);

  auto* layers = new QGroupBox("Layers");
  auto* lf = new QVBoxLayout(layers);
  heatmap_ = new QCheckBox("D_GICS heatmap (else distance field)");
  isolines_ = new QCheckBox("isolines at the signature radii");
  curves_ = new QCheckBox("isocontours");
  markers_ = new QCheckBox("source and best matches");
  overlays_ = new QCheckBox("colorbar and labels");
  plot_overlay_ = new QCheckBox("signature plot in the viewport");
  wireframe_ = new QCheckBox("wireframe");
  for (QCheckBox* c :
       {heatmap_, isolines_, curves_, markers_, overlays_, plot_overlay_, wireframe_})
    lf->addWidget(c);
  layout->addWidget(layers);

  auto* crest = new QGroupBox("Crest lines");
  auto* crf = new QFormLayout(crest);
  crest_lines_ = new QCheckBox("show (click one to match it)");
  crf->addRow(crest_lines_);
  crest_threshold_ = spin(0.0, 1e6, 0.5, 2);
  crest_threshold_->setToolTip("minimum strength of a line: ∫|k| ds along it (dimensionless)");
  crf->addRow("threshold", crest_threshold_);
  crest_min_length_ = spin(0.0, 1e6, 0.01, 4);
  crest_min_length_->setToolTip("minimum length in mesh units; 0: five mean edge lengths");
  crf->addRow("min length", crest_min_length_);
  crest_types_ = new QComboBox;
  crest_types_->addItems({"ridges and valleys", "ridges", "valleys"});
  crf->addRow("type", crest_types_);
  layout->addWidget(crest);
  layout->addStretch(1);

  auto* guard = new WheelGuard(this);
  for (QWidget* w : findChildren<QWidget*>())
    if (qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QComboBox*>(w)) {
      w->setFocusPolicy(Qt::StrongFocus);  // the wheel does not take the focus
      w->installEventFilter(guard);
    }
  // Typed values apply on Enter or when the box loses the focus, not at every keystroke: typing
  // "100" must not compute descriptors for n = 1 and n = 10 on the way.
  for (QAbstractSpinBox* s : findChildren<QAbstractSpinBox*>()) s->setKeyboardTracking(false);
  debounce_.setSingleShot(true);
  debounce_.setInterval(200);
  connect(&debounce_, &QTimer::timeout, this, [this] { emit params_changed(params()); });
  for (QSpinBox* s : {samples_, matches_, contours_})
    connect(s, &QSpinBox::valueChanged, this, &ParametersWidget::on_edit);
  for (QDoubleSpinBox* s : {exponent_, ls_, cone_radius_, range_min_, range_max_, isoline_width_,
                            curve_width_, crest_threshold_, crest_min_length_})
    connect(s, &QDoubleSpinBox::valueChanged, this, &ParametersWidget::on_edit);
  for (QComboBox* c : {sampling_, method_, colormap_, curve_colormap_, crest_types_})
    connect(c, &QComboBox::currentIndexChanged, this, &ParametersWidget::on_edit);
  connect(auto_range_, &QCheckBox::toggled, this, [this](bool automatic) {
    if (automatic || !(current_max_ > current_min_)) return;
    // Manual from the range on screen, not from 0–1 (which turned a heatmap all one colour).
    const QSignalBlocker a(range_min_), b(range_max_);
    range_min_->setValue(current_min_);
    range_max_->setValue(current_max_);
  });
  for (QCheckBox* c : {normalized_, snap_, snap_sketch_, auto_range_, heatmap_, isolines_, curves_,
                       markers_, overlays_, plot_overlay_, wireframe_, crest_lines_})
    connect(c, &QCheckBox::toggled, this, &ParametersWidget::on_edit);
  set_params(ViewerParams{});
}

void ParametersWidget::set_current_range(double min, double max) {
  current_min_ = min;
  current_max_ = max;
}

void ParametersWidget::on_edit() {
  update_enabled();
  debounce_.start();
}

void ParametersWidget::update_enabled() {
  exponent_->setEnabled(sampling_->currentIndex() == 3);
  range_min_->setEnabled(!auto_range_->isChecked());
  range_max_->setEnabled(!auto_range_->isChecked());
}

void ParametersWidget::set_params(const ViewerParams& p) {
  const QSignalBlocker blockers[] = {
      QSignalBlocker(samples_),         QSignalBlocker(sampling_),
      QSignalBlocker(exponent_),        QSignalBlocker(ls_),
      QSignalBlocker(method_),          QSignalBlocker(normalized_),
      QSignalBlocker(cone_radius_),     QSignalBlocker(snap_),
      QSignalBlocker(snap_sketch_),     QSignalBlocker(matches_),
      QSignalBlocker(colormap_),        QSignalBlocker(curve_colormap_),
      QSignalBlocker(auto_range_),      QSignalBlocker(range_min_),
      QSignalBlocker(range_max_),       QSignalBlocker(contours_),
      QSignalBlocker(isoline_width_),   QSignalBlocker(curve_width_),
      QSignalBlocker(heatmap_),         QSignalBlocker(isolines_),
      QSignalBlocker(curves_),          QSignalBlocker(markers_),
      QSignalBlocker(overlays_),        QSignalBlocker(plot_overlay_),
      QSignalBlocker(wireframe_),       QSignalBlocker(crest_lines_),
      QSignalBlocker(crest_threshold_), QSignalBlocker(crest_min_length_),
      QSignalBlocker(crest_types_)};
  samples_->setValue(p.samples);
  int sampling = 3;
  for (int i = 0; i < 3; ++i)
    if (p.sampling_exponent == kExponents[static_cast<std::size_t>(i)]) sampling = i;
  sampling_->setCurrentIndex(sampling);
  exponent_->setValue(p.sampling_exponent);
  ls_->setValue(p.ls);
  method_->setCurrentIndex(method_->findData(static_cast<int>(p.method)));
  normalized_->setChecked(p.normalized);
  cone_radius_->setValue(p.cone_radius);
  snap_->setChecked(p.snap_to_vertex);
  snap_sketch_->setChecked(p.snap_sketch);
  matches_->setValue(p.best_matches);
  colormap_->setCurrentIndex(static_cast<int>(p.colormap));
  curve_colormap_->setCurrentIndex(static_cast<int>(p.curve_colormap));
  auto_range_->setChecked(p.auto_range);
  range_min_->setValue(p.range_min);
  range_max_->setValue(p.range_max);
  contours_->setValue(p.isocontour_count);
  isoline_width_->setValue(p.isoline_width_px);
  curve_width_->setValue(p.curve_width_px);
  heatmap_->setChecked(p.show_heatmap);
  isolines_->setChecked(p.show_isolines);
  curves_->setChecked(p.show_curves);
  markers_->setChecked(p.show_markers);
  overlays_->setChecked(p.show_overlays);
  plot_overlay_->setChecked(p.show_plot_overlay);
  wireframe_->setChecked(p.wireframe);
  crest_lines_->setChecked(p.show_crest_lines);
  crest_threshold_->setValue(p.crest_threshold);
  crest_min_length_->setValue(p.crest_min_length);
  crest_types_->setCurrentIndex(std::clamp(p.crest_types, 0, 2));
  update_enabled();
}

ViewerParams ParametersWidget::params() const {
  ViewerParams p;
  p.samples = samples_->value();
  const int sampling = sampling_->currentIndex();
  p.sampling_exponent =
      sampling < 3 ? kExponents[static_cast<std::size_t>(sampling)] : exponent_->value();
  p.ls = ls_->value();
  p.method = static_cast<Method>(method_->currentData().toInt());
  p.normalized = normalized_->isChecked();
  p.cone_radius = cone_radius_->value();
  p.snap_to_vertex = snap_->isChecked();
  p.snap_sketch = snap_sketch_->isChecked();
  p.best_matches = matches_->value();
  p.colormap = render::kColormaps[static_cast<std::size_t>(std::max(0, colormap_->currentIndex()))];
  p.curve_colormap =
      render::kColormaps[static_cast<std::size_t>(std::max(0, curve_colormap_->currentIndex()))];
  p.auto_range = auto_range_->isChecked();
  p.range_min = static_cast<float>(range_min_->value());
  p.range_max = static_cast<float>(range_max_->value());
  p.isocontour_count = contours_->value();
  p.isoline_width_px = static_cast<float>(isoline_width_->value());
  p.curve_width_px = static_cast<float>(curve_width_->value());
  p.show_heatmap = heatmap_->isChecked();
  p.show_isolines = isolines_->isChecked();
  p.show_curves = curves_->isChecked();
  p.show_markers = markers_->isChecked();
  p.show_overlays = overlays_->isChecked();
  p.show_plot_overlay = plot_overlay_->isChecked();
  p.wireframe = wireframe_->isChecked();
  p.show_crest_lines = crest_lines_->isChecked();
  p.crest_threshold = crest_threshold_->value();
  p.crest_min_length = crest_min_length_->value();
  p.crest_types = crest_types_->currentIndex();
  return p;
}

}  // namespace gics::viewer
