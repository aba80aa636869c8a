// SPDX-License-Identifier: MIT
#include "shape_row.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QToolButton>
#include <QVBoxLayout>

#include <cmath>

namespace gics::viewer {

QString descriptor_summary(const ViewerShape& s, Method method) {
  const QString m =
      QString::fromUtf8(to_string(method).data(), static_cast<int>(to_string(method).size()));
  switch (s.descriptor_status) {
    case DescriptorStatus::computing: {
      QString text =
          QString("%1 descriptors %2%").arg(m).arg(std::lround(100.0 * s.descriptor_fraction));
      if (s.descriptor_seconds_left >= 0.0)
        text += QString(" · about %1 left")
                    .arg(QString::fromStdString(format_duration(s.descriptor_seconds_left)));
      return text;
    }
    case DescriptorStatus::awaiting:
      return s.descriptor_seconds_left >= 0.0
                 ? QString("%1 descriptors would take about %2: awaiting your go")
                       .arg(m, QString::fromStdString(format_duration(s.descriptor_seconds_left)))
                 : QString("%1 descriptors: measuring how long they would take").arg(m);
    case DescriptorStatus::failed:
      return QString("%1 descriptors failed: %2")
          .arg(m, QString::fromStdString(s.descriptor_error));
    default: {
      QString text = QString("%1 descriptors %2").arg(m, to_string(s.descriptor_status));
      // what its heatmap is: the row never says "ready" while the map is still refined
      if (s.heatmap.size() > 0 && s.sampled && !s.heatmap_refined)
        text += s.heatmap_refining ? QString(" · heatmap refining")
                                   : QString(" · heatmap interpolated, not refined");
      return text;
    }
  }
}

ShapeRow::ShapeRow(const ViewerShape& s, Method method, QWidget* parent) : QWidget(parent) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(2, 2, 2, 2);
  visible_ = new QCheckBox;
  visible_->setObjectName("visible");
  visible_->setToolTip("show this shape");
  visible_->setChecked(s.view->visible);
  connect(visible_, &QCheckBox::toggled, this, &ShapeRow::visibility_toggled);
  row->addWidget(visible_);
  auto* text = new QVBoxLayout;
  auto* name = new QLabel(QString("<b>%1</b>  %2 vertices, %3 faces")
                              .arg(QString::fromStdString(s.name()).toHtmlEscaped())
                              .arg(s.mesh->n_vertices())
                              .arg(s.mesh->n_faces()));
  name->setObjectName("name");
  text->addWidget(name);
  info_ = new QLabel;
  info_->setObjectName("info");
  text->addWidget(info_);
  progress_ = new QProgressBar;
  progress_->setObjectName("progress");
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);  // the percentage is in the line above: nothing clipped
  progress_->setMaximumHeight(6);
  text->addWidget(progress_);
  row->addLayout(text, 1);
  cancel_ = new QToolButton;
  cancel_->setObjectName("cancel");
  cancel_->setText("Cancel");
  cancel_->setToolTip("stop computing this shape's descriptors");
  connect(cancel_, &QToolButton::clicked, this, &ShapeRow::cancel_clicked);
  row->addWidget(cancel_);
  update(s, method);
}

void ShapeRow::update(const ViewerShape& s, Method method) {
  info_->setText(descriptor_summary(s, method));
  const bool busy = s.descriptor_status == DescriptorStatus::computing ||
                    s.descriptor_status == DescriptorStatus::queued ||
                    s.descriptor_status == DescriptorStatus::awaiting;
  progress_->setVisible(s.descriptor_status == DescriptorStatus::computing);
  progress_->setValue(static_cast<int>(std::lround(1000.0 * s.descriptor_fraction)));
  cancel_->setVisible(busy);
}

}  // namespace gics::viewer
