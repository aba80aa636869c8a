// SPDX-License-Identifier: MIT
#include "export_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>

#include <algorithm>
#include <cmath>

namespace gics::viewer {

ExportDialog::ExportDialog(QWidget* parent, const QString& path, QSize window)
    : QDialog(parent), window_(window.expandedTo(QSize(1, 1))) {
  setWindowTitle("Export image");
  setObjectName("export_dialog");
  auto* form = new QFormLayout(this);
  path_ = new QLineEdit(path);
  path_->setObjectName("path");
  auto* browse = new QPushButton("…");
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, "Export image", path_->text(), "PNG (*.png)");
    if (!p.isEmpty()) path_->setText(p);
  });
  auto* row = new QHBoxLayout;
  row->addWidget(path_);
  row->addWidget(browse);
  form->addRow("file", row);
  width_ = new QSpinBox;
  height_ = new QSpinBox;
  for (QSpinBox* s : {width_, height_}) s->setRange(16, 16384);
  width_->setObjectName("width");
  height_->setObjectName("height");
  width_->setValue(window_.width());
  height_->setValue(window_.height());
  form->addRow("width", width_);
  form->addRow("height", height_);
  keep_aspect_ = new QCheckBox("keep the window's aspect ratio");
  keep_aspect_->setObjectName("keep_aspect");
  keep_aspect_->setChecked(true);
  form->addRow(keep_aspect_);
  connect(width_, &QSpinBox::valueChanged, this, &ExportDialog::width_changed);
  connect(height_, &QSpinBox::valueChanged, this, &ExportDialog::height_changed);
  supersample_ = new QComboBox;
  supersample_->addItems({"1×", "2×", "3×", "4×"});
  supersample_->setCurrentIndex(1);
  form->addRow("supersampling", supersample_);
  transparent_ = new QCheckBox("transparent background");
  overlays_ = new QCheckBox("overlays (colorbar, labels, plot)");
  overlays_->setChecked(true);
  form->addRow(transparent_);
  form->addRow(overlays_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
}

void ExportDialog::width_changed(int width) {
  if (!keep_aspect_->isChecked()) return;
  const QSignalBlocker block(height_);
  height_->setValue(static_cast<int>(
      std::lround(static_cast<double>(width) * window_.height() / window_.width())));
}

void ExportDialog::height_changed(int height) {
  if (!keep_aspect_->isChecked()) return;
  const QSignalBlocker block(width_);
  width_->setValue(static_cast<int>(
      std::lround(static_cast<double>(height) * window_.width() / window_.height())));
}

QString ExportDialog::path() const {
  return path_->text();
}

render::ExportOptions ExportDialog::options() const {
  render::ExportOptions o;
  o.width = width_->value();
  o.height = height_->value();
  o.supersample = supersample_->currentIndex() + 1;
  o.transparent = transparent_->isChecked();
  o.overlays = overlays_->isChecked();
  // The image is the window enlarged: overlays grow with the smaller of the two ratios, so an
  // unlocked, stretched size never makes text overflow its panel.
  o.scale = static_cast<float>(std::min(static_cast<double>(o.width) / window_.width(),
                                        static_cast<double>(o.height) / window_.height()));
  return o;
}

}  // namespace gics::viewer
