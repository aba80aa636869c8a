// SPDX-License-Identifier: MIT
// The main window's docks: the Shapes list with its rows, the Parameters, the Signature plot
// and the Matches table.
#include "main_window.h"

#include "matches_table.h"
#include "parameters_dock.h"
#include "plot_widget.h"
#include "shape_row.h"
#include "viewport.h"

#include "gics/app/source_view.h"

#include <QColorDialog>
#include <QDockWidget>
#include <QHBoxLayout>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QScrollArea>
#include <QStatusBar>
#include <QToolButton>
#include <QVBoxLayout>

#include <cmath>

namespace gics::viewer {

void MainWindow::build_docks() {
  // shapes
  auto* shapes = new QWidget;
  auto* sl = new QVBoxLayout(shapes);
  shape_list_ = new QListWidget;
  shape_list_->setObjectName("shape_list");
  sl->addWidget(shape_list_);
  auto* buttons = new QHBoxLayout;
  const auto button = [&](const QString& text, const QString& tip, auto slot) {
    auto* b = new QToolButton;
    b->setText(text);
    b->setToolTip(tip);
    connect(b, &QToolButton::clicked, this, slot);
    buttons->addWidget(b);
  };
  button("↑", "move the shape up (earlier in the grid)", [this] {
    const int r = shape_list_->currentRow();
    if (r > 0) {
      session_.move_shape(static_cast<std::size_t>(r), static_cast<std::size_t>(r - 1));
      shape_list_->setCurrentRow(r - 1);
    }
  });
  button("↓", "move the shape down", [this] {
    const int r = shape_list_->currentRow();
    if (r >= 0 && r + 1 < shape_list_->count()) {
      session_.move_shape(static_cast<std::size_t>(r), static_cast<std::size_t>(r + 1));
      shape_list_->setCurrentRow(r + 1);
    }
  });
  button("Close", "close the selected shape", [this] { close_selected_shape(); });
  button("Descriptors", "compute the descriptors that are missing or were cancelled",
         [this] { session_.compute_missing_descriptors(); });
  buttons->addStretch(1);
  sl->addLayout(buttons);
  // Right-click a shape: its colour and opacity, its values in and out.
  shape_list_->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(shape_list_, &QListWidget::customContextMenuRequested, this, [this](const QPoint& at) {
    const int row = shape_list_->indexAt(at).row();
    if (row < 0) return;
    shape_list_->setCurrentRow(row);
    const auto index = static_cast<std::size_t>(row);
    const render::ShapeView& view = *session_.state().shapes[index].view;
    QMenu menu(this);
    menu.addAction("Colour…", this, [this, index] {
      const render::Rgb was = session_.state().shapes[index].view->base_color;
      const QColor c =
          QColorDialog::getColor(QColor::fromRgbF(was[0], was[1], was[2]), this, "Shape colour");
      // the dialog ran its own event loop: the shape may have gone meanwhile
      if (!c.isValid() || index >= session_.state().shapes.size()) return;
      session_.set_shape_look(index,
                              {static_cast<float>(c.redF()), static_cast<float>(c.greenF()),
                               static_cast<float>(c.blueF())},
                              session_.state().shapes[index].view->opacity);
    });
    QMenu* opacity = menu.addMenu("Opacity");
    for (const int percent : {100, 75, 50, 25}) {
      QAction* a = opacity->addAction(QString("%1%").arg(percent), this, [this, index, percent] {
        session_.set_shape_look(index, session_.state().shapes[index].view->base_color,
                                static_cast<float>(percent) / 100.0f);
      });
      a->setCheckable(true);
      a->setChecked(std::abs(view.opacity * 100.0f - static_cast<float>(percent)) < 0.5f);
    }
    menu.addSeparator();
    menu.addAction("Import vertex values…", this, [this] { on_import_values(); });
    menu.addAction("Export as coloured PLY…", this, [this] { on_export_colored_ply(); });
    menu.exec(shape_list_->viewport()->mapToGlobal(at));
  });
  auto* shape_dock = new QDockWidget("Shapes", this);
  shape_dock->setObjectName("shapes_dock");
  shape_dock->setWidget(shapes);
  addDockWidget(Qt::LeftDockWidgetArea, shape_dock);

  // parameters
  parameters_ = new ParametersWidget;
  auto* scroll = new QScrollArea;
  scroll->setWidget(parameters_);
  scroll->setWidgetResizable(true);
  auto* param_dock = new QDockWidget("Parameters", this);
  param_dock->setObjectName("parameters_dock");
  param_dock->setWidget(scroll);
  addDockWidget(Qt::LeftDockWidgetArea, param_dock);
  connect(parameters_, &ParametersWidget::params_changed, &session_, &Session::set_params);

  // signature plot
  auto* plot_box = new QWidget;
  auto* pl = new QVBoxLayout(plot_box);
  plot_ = new PlotWidget;
  plot_->setObjectName("signature_plot");
  pl->addWidget(plot_, 1);
  connect(plot_, &PlotWidget::sample_hovered, &session_, &Session::set_plot_hover);
  auto* pb = new QHBoxLayout;
  const auto plot_button = [&](const QString& text, auto slot) {
    auto* b = new QPushButton(text);
    connect(b, &QPushButton::clicked, this, slot);
    pb->addWidget(b);
  };
  plot_button("Pin", [this] { session_.pin_source(); });
  plot_button("Clear pins", [this] { session_.clear_pins(); });
  plot_button("CSV…", [this] { on_export_plot("csv"); });
  plot_button("SVG…", [this] { on_export_plot("svg"); });
  pl->addLayout(pb);
  auto* plot_dock = new QDockWidget("Signature", this);
  plot_dock->setObjectName("signature_dock");
  plot_dock->setWidget(plot_box);
  addDockWidget(Qt::BottomDockWidgetArea, plot_dock);  // cells stay about square
  resizeDocks({plot_dock}, {230}, Qt::Vertical);

  // matches: a tab beside the plot
  matches_ = new MatchesTable;
  auto* matches_dock = new QDockWidget("Matches", this);
  matches_dock->setObjectName("matches_dock");
  matches_dock->setWidget(matches_);
  addDockWidget(Qt::BottomDockWidgetArea, matches_dock);
  tabifyDockWidget(plot_dock, matches_dock);
  plot_dock->raise();
  connect(matches_, &MatchesTable::match_chosen, this, [this](const Session::MatchRow& r) {
    if (r.shape >= session_.state().shapes.size()) return;
    session_.turn_to_vertex(r.shape, r.vertex);
    statusBar()->showMessage(
        QString("match %1 on %2: vertex %3, D_GICS %4")
            .arg(r.rank)
            .arg(QString::fromStdString(session_.state().shapes[r.shape].name()))
            .arg(r.vertex)
            .arg(r.distance, 0, 'g', 4),
        5000);
  });
  resizeDocks({shape_dock}, {150}, Qt::Vertical);
  resizeDocks({shape_dock}, {310}, Qt::Horizontal);
}

void MainWindow::refresh_shape_list() {
  const int row = shape_list_->currentRow();
  shape_list_->clear();
  const auto& shapes = session_.state().shapes;
  const Method method = session_.state().params.method;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const ViewerShape& s = shapes[i];
    auto* item = new QListWidgetItem(QString::fromStdString(s.name()));
    item->setToolTip(QString::fromStdString(s.path));
    auto* widget = new ShapeRow(s, method);
    const std::uint64_t id = s.id();
    connect(widget, &ShapeRow::visibility_toggled, this, [this, id](bool on) {
      if (const auto index = session_.state().index_of(id)) session_.set_visible(*index, on);
      viewport_->update();
    });
    connect(widget, &ShapeRow::cancel_clicked, this,
            [this, id] { session_.cancel_descriptors(id); });
    item->setSizeHint(widget->sizeHint());
    item->setText({});  // the row widget shows it
    item->setData(Qt::UserRole, QString::fromStdString(s.name()));
    shape_list_->addItem(item);
    shape_list_->setItemWidget(item, widget);
  }
  if (row >= 0 && row < shape_list_->count()) shape_list_->setCurrentRow(row);
  // At least three whole rows show, whatever the window's height (the plot dock gives way).
  if (shape_list_->count() > 0)
    shape_list_->setMinimumHeight(3 * shape_list_->sizeHintForRow(0) +
                                  2 * shape_list_->frameWidth() + 2);
}

void MainWindow::refresh_shape_progress() {
  const auto& shapes = session_.state().shapes;
  const Method method = session_.state().params.method;
  for (int i = 0; i < shape_list_->count() && i < static_cast<int>(shapes.size()); ++i)
    if (auto* row = qobject_cast<ShapeRow*>(shape_list_->itemWidget(shape_list_->item(i))))
      row->update(shapes[static_cast<std::size_t>(i)], method);
}

ShapeRow* MainWindow::shape_row(int index) const {
  if (index < 0 || index >= shape_list_->count()) return nullptr;
  return qobject_cast<ShapeRow*>(shape_list_->itemWidget(shape_list_->item(index)));
}

void MainWindow::refresh_matches() {
  matches_->set_rows(session_, session_.matches());
}

void MainWindow::step_match(int step) {
  if (matches_->rows().empty()) {
    statusBar()->showMessage("no matches yet: click a shape to pick a source", 5000);
    return;
  }
  const int current = matches_->currentRow();
  matches_->choose(current < 0 ? (step > 0 ? 0 : -1) : current + step);
}

void MainWindow::refresh_plot() {
  std::vector<render::PlotSeries> series;
  for (const PlottedSignature& s : session_.plotted())
    series.push_back(app::signature_series(s.signature, s.label, s.color));
  const bool normalized = session_.plot_normalized();
  plot_->set_series(std::move(series), QString::fromStdString(app::radius_axis_label(normalized)),
                    QString::fromStdString(app::length_axis_label(normalized)));
}

}  // namespace gics::viewer
