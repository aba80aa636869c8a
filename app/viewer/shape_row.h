// SPDX-License-Identifier: MIT
// One row of the Shapes list: a visibility box, the shape's name and size, what its
// descriptors are doing (method; ready, queued, or running with a progress bar and an
// estimate) and a Cancel button for that shape alone.
#pragma once

#include "viewer_state.h"

#include <QWidget>

class QCheckBox;
class QLabel;
class QProgressBar;
class QToolButton;

namespace gics::viewer {

/// "heat descriptors ready", "exact descriptors 42% · about 3 min left", ...
QString descriptor_summary(const ViewerShape& shape, Method method);

class ShapeRow : public QWidget {
  Q_OBJECT

 public:
  ShapeRow(const ViewerShape& shape, Method method, QWidget* parent = nullptr);
  /// Updates the status text and progress bar (not the name or visibility).
  void update(const ViewerShape& shape, Method method);

 signals:
  void visibility_toggled(bool visible);
  void cancel_clicked();

 private:
  QCheckBox* visible_;
  QLabel* info_;
  QProgressBar* progress_;
  QToolButton* cancel_;
};

}  // namespace gics::viewer
