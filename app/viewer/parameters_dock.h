// SPDX-License-Identifier: MIT
// The parameters dock: signature options (n, sampling f, l_s, method, normalized), picking,
// style (colormap, range, isocontours, isoline width) and layers. Edits are debounced and
// handed on as a whole ViewerParams; the Session recomputes only what depends on them. Typed
// values apply on Enter or focus-out, and the wheel edits only a focused box.
#pragma once

#include "viewer_state.h"

#include <QTimer>
#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QSpinBox;

namespace gics::viewer {

class HistogramWidget;

class ParametersWidget : public QWidget {
  Q_OBJECT

 public:
  explicit ParametersWidget(QWidget* parent = nullptr);

  /// Shows `params` without emitting params_changed().
  void set_params(const ViewerParams& params);
  ViewerParams params() const;
  /// The colour range on screen: where the range boxes start when automatic range is unticked.
  void set_current_range(double min, double max);
  /// The colormap editor's histogram of the values on screen.
  HistogramWidget& histogram() { return *histogram_; }

 signals:
  void params_changed(const ViewerParams& params);

 private:
  void on_edit();
  void update_enabled();

  QSpinBox* samples_;
  QComboBox* sampling_;
  QDoubleSpinBox* exponent_;
  QDoubleSpinBox* ls_;
  QComboBox* method_;
  QCheckBox* normalized_;
  QDoubleSpinBox* cone_radius_;
  QCheckBox* snap_;
  QCheckBox* snap_sketch_;
  QSpinBox* matches_;
  QComboBox* colormap_;
  QComboBox* curve_colormap_;
  QCheckBox* auto_range_;
  QDoubleSpinBox* range_min_;
  QDoubleSpinBox* range_max_;
  HistogramWidget* histogram_;
  QSpinBox* contours_;
  QDoubleSpinBox* isoline_width_;
  QDoubleSpinBox* curve_width_;
  QCheckBox* heatmap_;
  QCheckBox* isolines_;
  QCheckBox* curves_;
  QCheckBox* markers_;
  QCheckBox* overlays_;
  QCheckBox* plot_overlay_;
  QCheckBox* wireframe_;
  QCheckBox* crest_lines_;
  QDoubleSpinBox* crest_threshold_;
  QDoubleSpinBox* crest_min_length_;
  QComboBox* crest_types_;
  QTimer debounce_;
  double current_min_ = 0.0, current_max_ = 1.0;
};

}  // namespace gics::viewer
