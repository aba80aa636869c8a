// SPDX-License-Identifier: MIT
// The main window's menu bar: File, View, Source and Help, and the actions they hold (the
// measure and sketch tools: main_window_tools.cpp).
#include "main_window.h"

#include "parameters_dock.h"
#include "viewport.h"

#include <QAction>
#include <QActionGroup>
#include <QDir>
#include <QFileDialog>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QStatusBar>

namespace gics::viewer {
namespace {

// Help → Keyboard and mouse.
const char* const kShortcutHelp =
    "Mouse\n"
    "  left click: pick the source (the nearest vertex unless unticked)\n"
    "  left drag: rotate (turntable; View → trackball)   right or middle drag: pan\n"
    "  wheel: zoom   Shift+click: add a sketch point\n"
    "  measure mode: click A, then B on the same shape (the exact geodesic, its length)\n"
    "  hover: vertex readout in the status bar\n"
    "\n"
    "Keys\n"
    "  F: fit every shape   P: pin the signature   S: sketch mode   M: measure mode\n"
    "  G: snap the sketch to geodesics (points joined by exact shortest paths)\n"
    "  Enter: finish the sketch   Backspace: remove its last point   Esc: cancel it (or A)\n"
    "  Ctrl+Z: undo the last measurement, closed shape or source (pick, sketch or clear)\n"
    "  Ctrl+O: open   Ctrl+S: quick save image   Ctrl+W: close shape   Ctrl+Q: quit\n"
    "  F1: this help\n"
    "\n"
    "Spin boxes change with the wheel only once clicked; typed values apply on Enter.";

}  // namespace

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  open_action_ = file->addAction("&Open…", QKeySequence::Open, this, &MainWindow::on_open);
  recent_menu_ = file->addMenu("Open &recent");
  recent_menu_->setObjectName("recent_menu");
  connect(recent_menu_, &QMenu::aboutToShow, this, &MainWindow::fill_recent_menu);
  file->addAction("Open &session…", this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, "Open session", last_dir(),
                                                   "GICS Studio sessions (*.json)");
    if (!p.isEmpty()) open_session(p);
  });
  file->addAction("Save session &as…", this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, "Save session",
                                                   QDir(last_dir()).filePath("session.gics.json"),
                                                   "GICS Studio sessions (*.json)");
    if (!p.isEmpty()) save_session(p);
  });
  file->addSeparator();
  export_action_ = file->addAction("&Export image…", this, &MainWindow::on_export_image);
  quick_save_action_ =
      file->addAction("&Quick save image", QKeySequence::Save, this, &MainWindow::on_quick_save);
  file->addAction("Quick-save &folder…", this, [this] { choose_quick_save_dir(); });
  file->addAction("Save &window screenshot…", this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, "Save window screenshot",
                                     QDir(export_dir()).filePath("gics-window.png"), "PNG (*.png)");
    if (!p.isEmpty()) save_window_screenshot(p);
  });
  file->addAction("Export signature plot as &CSV…", this, [this] { on_export_plot("csv"); });
  file->addAction("Export signature plot as S&VG…", this, [this] { on_export_plot("svg"); });
  file->addAction("Export shape as coloured &PLY…", this, [this] { on_export_colored_ply(); });
  file->addAction("Export &isocontours (OBJ, PLY)…", this, [this] { on_export_isocontours(); });
  file->addAction("Import &vertex values…", this, [this] { on_import_values(); });
  file->addSeparator();
  file->addAction("&Close shape", QKeySequence::Close, this, [this] { close_selected_shape(); });
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* view = menuBar()->addMenu("&View");
  view->addAction("&Fit all", QKeySequence(Qt::Key_F), this, [this] {
    session_.fit_all();
    viewport_->update();
  });
  QAction* imported = view->addAction("Show &imported values");
  imported->setCheckable(true);
  imported->setObjectName("show_imported");
  connect(imported, &QAction::toggled, &session_, &Session::set_show_imported);
  connect(&session_, &Session::changed, this, [this, imported] {
    const QSignalBlocker block(imported);
    imported->setChecked(session_.show_imported());
  });
  view->addAction("Clear imported values", this, [this] { session_.clear_imported_values(); });
  view->addAction("&Next match", QKeySequence(Qt::Key_N), this, [this] { step_match(1); });
  view->addAction("&Previous match", QKeySequence(Qt::SHIFT | Qt::Key_N), this,
                  [this] { step_match(-1); });
  QMenu* standard = view->addMenu("&Standard view");
  for (const char* name : {"front", "back", "left", "right", "top", "bottom"})
    standard->addAction(name, this, [this, name] {
      const auto v = render::parse_standard_view(name);
      session_.scene().camera.set_view(v);
      for (auto& c : session_.scene().cell_cameras) c.set_view(v);
      session_.camera_turned(std::nullopt);  // a view from another side frames differently
      viewport_->update();
    });
  QMenu* up = view->addMenu("&Up axis");
  auto* up_group = new QActionGroup(this);
  for (const char* name : {"automatic", "+y", "+z", "+x", "-y", "-z", "-x"}) {
    QAction* a = up->addAction(name, this, [this, name] {
      const std::string n = name;
      session_.set_up_axis(n == "automatic" ? std::nullopt
                                            : std::optional(render::parse_up_axis(n)));
      viewport_->update();
    });
    a->setObjectName(QString("up_") + name);
    a->setCheckable(true);
    a->setChecked(std::string(name) == "automatic");
    up_group->addAction(a);
  }
  QMenu* scale = view->addMenu("&Normalize scale");
  auto* scale_group = new QActionGroup(this);
  const std::pair<const char*, Session::ScaleMode> scales[] = {
      {"automatic (when sizes differ by more than 3×)", Session::ScaleMode::automatic},
      {"on: every shape at unit area", Session::ScaleMode::on},
      {"off: true sizes", Session::ScaleMode::off}};
  for (const auto& [name, mode] : scales) {
    QAction* a = scale->addAction(name, this, [this, m = mode] {
      session_.set_scale_mode(m);
      viewport_->update();
    });
    a->setObjectName(QString("scale_%1").arg(static_cast<int>(mode)));
    a->setCheckable(true);
    a->setChecked(mode == Session::ScaleMode::automatic);
    scale_group->addAction(a);
  }
  QMenu* layout = view->addMenu("&Layout");
  auto* group = new QActionGroup(this);
  const std::pair<const char*, int> layouts[] = {{"automatic", 0}, {"1 column", 1},
                                                 {"1×2", 2},       {"2×2", 2},
                                                 {"3 columns", 3}, {"4 columns", 4}};
  for (const auto& [name, cols] : layouts) {
    QAction* a = layout->addAction(name, this, [this, c = cols] { set_columns(c); });
    a->setCheckable(true);
    a->setChecked(cols == 0 && std::string(name) == "automatic");
    group->addAction(a);
  }
  shared_camera_action_ = view->addAction("Shared &camera");
  shared_camera_action_->setCheckable(true);
  shared_camera_action_->setChecked(true);
  connect(shared_camera_action_, &QAction::toggled, this,
          [this](bool on) { session_.set_layout(session_.scene().columns, on); });
  trackball_action_ = view->addAction("&Trackball rotation");
  trackball_action_->setCheckable(true);
  connect(trackball_action_, &QAction::toggled, this,
          [this](bool on) { viewport_->set_trackball(on); });
  view->addSeparator();
  crest_action_ = view->addAction("C&rest lines (click one to match it)");
  crest_action_->setCheckable(true);
  crest_action_->setShortcut(QKeySequence(Qt::Key_C));
  connect(crest_action_, &QAction::toggled, this, [this](bool on) {
    ViewerParams p = session_.state().params;
    if (p.show_crest_lines == on) return;
    p.show_crest_lines = on;
    session_.set_params(p);
    parameters_->set_params(p);
  });
  view->addAction("Cancel crest &lines", this, [this] { session_.cancel_crest_lines(); });
  connect(&session_, &Session::changed, this, [this] {
    const QSignalBlocker block(crest_action_);
    crest_action_->setChecked(session_.state().params.show_crest_lines);
  });
  QAction* ortho = view->addAction("&Orthographic");
  ortho->setCheckable(true);
  connect(ortho, &QAction::toggled, this, [this](bool on) {
    session_.scene().camera.set_orthographic(on);
    for (auto& c : session_.scene().cell_cameras) c.set_orthographic(on);
    viewport_->update();
  });

  QAction* flat = view->addAction("F&lat shading");
  flat->setObjectName("flat_shading");
  flat->setCheckable(true);
  connect(flat, &QAction::toggled, this, [this](bool on) {
    session_.scene().flat_shading = on;
    viewport_->update();
  });
  QMenu* background = view->addMenu("&Background");
  auto* background_group = new QActionGroup(this);
  const std::pair<const char*, render::Rgba> backgrounds[] = {
      {"white", {1.0f, 1.0f, 1.0f, 1.0f}},
      {"light grey", {0.85f, 0.85f, 0.87f, 1.0f}},
      {"dark grey", {0.2f, 0.2f, 0.22f, 1.0f}},
      {"black", {0.0f, 0.0f, 0.0f, 1.0f}}};
  for (const auto& [name, colour] : backgrounds) {
    QAction* a = background->addAction(name, this, [this, c = colour] {
      session_.scene().background = c;  // labels switch to light text on dark backgrounds
      viewport_->update();
    });
    a->setObjectName(QString("background_") + QString(name).replace(' ', '_'));
    a->setCheckable(true);
    a->setChecked(std::string(name) == "white");
    background_group->addAction(a);
  }

  QMenu* source = menuBar()->addMenu("&Source");
  QAction* undo =
      source->addAction("&Undo (measurement, close or source)", QKeySequence::Undo, this, [this] {
        if (!session_.undo()) statusBar()->showMessage("nothing to undo", 3000);
      });
  undo->setObjectName("undo_source");
  source->addAction("&Pin signature", QKeySequence(Qt::Key_P), this,
                    [this] { session_.pin_source(); });
  source->addAction("C&lear pinned signatures", this, [this] { session_.clear_pins(); });
  source->addAction("Clear &source", this, [this] { session_.clear_source(); });
  source->addSeparator();
  QAction* sketch = source->addAction("S&ketch mode (clicks add polyline points)");
  sketch->setObjectName("sketch_mode");
  sketch->setCheckable(true);
  sketch->setShortcut(QKeySequence(Qt::Key_S));
  sketch_action_ = sketch;
  connect(sketch, &QAction::toggled, this, [this](bool on) {
    viewport_->set_sketch_mode(on);
    update_mode_indicator();
    if (on || !measure_action_->isChecked())  // else measure mode took over and says so
      statusBar()->showMessage(
          on ? "sketch mode: click points, Enter or double-click to finish" : "sketch mode off",
          5000);
  });
  source->addAction("&Finish sketch (Enter)", this, [this] { session_.sketch_finish(); });
  source->addAction("&Undo sketch point (Backspace)", this, [this] { session_.sketch_undo(); });
  source->addSeparator();
  build_tools(source, sketch);
  source->addSeparator();
  source->addAction("Compute &descriptors", this,
                    [this] { session_.compute_missing_descriptors(); });
  cancel_action_ =
      source->addAction("&Cancel descriptors", this, [this] { session_.cancel_descriptors(); });
  source->addSeparator();
  soft_map_action_ = source->addAction("Soft &map: selected shape → next shape", this, [this] {
    const std::size_t n = session_.state().shapes.size();
    const int row = shape_list_ ? shape_list_->currentRow() : -1;
    const std::size_t from = row >= 0 ? static_cast<std::size_t>(row) : 0;
    if (n >= 2)
      session_.compute_soft_map(from, (from + 1) % n);
    else
      show_error("a soft map needs two shapes: open a source and a target");
  });
  source->addAction("Cancel soft map", this, [this] { session_.cancel_soft_map(); });
  source->addAction("Clear soft map", this, [this] { session_.clear_soft_map(); });

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&Keyboard and mouse", QKeySequence::HelpContents, this,
                  [this] { QMessageBox::information(this, "Keyboard and mouse", kShortcutHelp); });
  help->addAction("&About GICS Studio", this, [this] {
    QMessageBox::about(
        this, "About GICS Studio",
        "<b>GICS Studio</b><p>The Geodesic Iso-Curve Signature (Gehre, Bommes, Kobbelt, VMV "
        "2016): exact and heat geodesics, isocontours, signatures and descriptor-distance maps "
        "on several shapes side by side.</p><p>MIT licence. Meshes keep their own licences "
        "(see the data's README).</p>");
  });
}

void MainWindow::set_columns(int columns) {
  session_.set_layout(columns, shared_camera_action_->isChecked());
}

}  // namespace gics::viewer
