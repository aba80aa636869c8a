// SPDX-License-Identifier: MIT
// File → Export image: path, size (its aspect kept unless unlocked), supersampling, background,
// overlays. Text, lines and markers scale with the exported width over the window's, so the
// image looks like the window at any size.
#pragma once

#include "gics/render/renderer.h"

#include <QDialog>
#include <QSize>
#include <QString>

class QCheckBox;
class QComboBox;
class QLineEdit;
class QSpinBox;

namespace gics::viewer {

class ExportDialog : public QDialog {
 public:
  /// `window` is the viewport's size in logical pixels: the default export size and the
  /// reference of the overlay scale.
  ExportDialog(QWidget* parent, const QString& path, QSize window);
  QString path() const;
  render::ExportOptions options() const;

 private:
  void width_changed(int width);
  void height_changed(int height);

  QSize window_;
  QLineEdit* path_;
  QSpinBox* width_;
  QSpinBox* height_;
  QCheckBox* keep_aspect_;
  QComboBox* supersample_;
  QCheckBox* transparent_;
  QCheckBox* overlays_;
};

}  // namespace gics::viewer
