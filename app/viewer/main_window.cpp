// SPDX-License-Identifier: MIT
#include "main_window.h"

#include "export_dialog.h"
#include "gics/app/plot_export.h"
#include "parameters_dock.h"
#include "params_io.h"
#include "plot_widget.h"
#include "shape_row.h"
#include "viewport.h"

#include "gics/app/source_view.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"
#include "gics/render/image.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QBuffer>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace gics::viewer {
namespace {

const char* kMeshFilter = "Meshes (*.obj *.off *.ply *.stl);;All files (*)";

// A shape named on the command line by its index or its name.
std::optional<std::size_t> find_shape(const std::vector<ViewerShape>& shapes,
                                      const QString& shape) {
  bool numeric = false;
  const int n = shape.toInt(&numeric);
  if (numeric && n >= 0 && static_cast<std::size_t>(n) < shapes.size())
    return static_cast<std::size_t>(n);
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (QString::fromStdString(shapes[i].name()) == shape) return i;
  return std::nullopt;
}

// Help → Keyboard and mouse.
const char* const kShortcutHelp =
    "Mouse\n"
    "  left click: pick the source (the nearest vertex unless unticked)\n"
    "  left drag: rotate (turntable; View → trackball)   right or middle drag: pan\n"
    "  wheel: zoom   Shift+click: add a sketch point\n"
    "  hover: vertex readout in the status bar\n"
    "\n"
    "Keys\n"
    "  F: fit every shape   P: pin the signature   S: sketch mode\n"
    "  Enter: finish the sketch   Backspace: remove its last point   Esc: cancel it\n"
    "  Ctrl+Z: undo the source (pick, sketch or clear)\n"
    "  Ctrl+O: open   Ctrl+S: quick save image   Ctrl+W: close shape   Ctrl+Q: quit\n"
    "  F1: this help\n"
    "\n"
    "Spin boxes change with the wheel only once clicked; typed values apply on Enter.";

}  // namespace

MainWindow::MainWindow(bool use_settings, QWidget* parent)
    : QMainWindow(parent), use_settings_(use_settings) {
  started_.start();
  setWindowTitle("GICS Studio");
  setAcceptDrops(true);
  viewport_ = new Viewport(session_, this);
  setCentralWidget(viewport_);
  build_docks();
  build_menus();
  build_status_bar();
  connect(&session_, &Session::error, this, &MainWindow::show_error);
  connect(&session_, &Session::message, this, [this](const QString& m) {
    statusBar()->showMessage(m, 5000);
    if (log_)
      std::fprintf(stderr, "gics-viewer [%.1f s]: %s\n",
                   static_cast<double>(started_.elapsed()) / 1000.0, m.toLocal8Bit().constData());
  });
  connect(&session_, &Session::shapes_changed, this, &MainWindow::refresh_shape_list);
  connect(&session_, &Session::shape_progress, this, &MainWindow::refresh_shape_progress);
  session_.set_repair_question([this](const QString& path, const QString& problems) {
    if (!dialogs_) return repair_without_asking_;
    const auto answer = QMessageBox::question(
        this, "Repair mesh?",
        QString("%1: %2.\n\nThe geodesic solvers need every vertex on a face, so as it is this "
                "mesh gets no heatmap. Repair it as 'gics info --repair' does: drop unused "
                "vertices and weld duplicates (this renumbers its vertices)?")
            .arg(QFileInfo(path).fileName(), problems),
        QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
    return answer == QMessageBox::Yes;
  });
  connect(&session_, &Session::exact_estimate_ready, this, [this](const QString& question) {
    statusBar()->showMessage(question, 15000);
    if (!dialogs_) return;  // scripted sessions and tests answer through the Session
    auto* box = new QMessageBox(QMessageBox::Question, "Exact descriptors", question,
                                QMessageBox::Yes | QMessageBox::No, this);
    box->setObjectName("exact_question");
    box->setAttribute(Qt::WA_DeleteOnClose);
    connect(box, &QMessageBox::finished, this, [this](int answer) {
      if (answer == QMessageBox::Yes)
        session_.confirm_exact_descriptors();
      else
        session_.decline_exact_descriptors();
    });
    box->open();  // the window stays live meanwhile
  });
  connect(&session_, &Session::changed, this, &MainWindow::refresh_plot);
  connect(&session_, &Session::changed, this, [this] {
    const render::ScalarStyle& style = session_.state().scene.scalar;
    parameters_->set_current_range(style.min, style.max);
  });
  connect(&session_, &Session::descriptor_progress, this, &MainWindow::on_progress);
  connect(&session_, &Session::descriptors_idle, this, [this] {
    progress_->hide();
    cancel_button_->hide();
  });
  connect(viewport_, &Viewport::hovered, hover_label_, &QLabel::setText);
  connect(viewport_, &Viewport::status, this,
          [this](const QString& text) { statusBar()->showMessage(text, 4000); });
  connect(viewport_, &Viewport::gl_failed, this, &MainWindow::show_error);
  resize(1280, 800);
  if (use_settings_) load_settings();
}

MainWindow::~MainWindow() = default;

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
  button("Close", "close the selected shape", [this] {
    const int r = shape_list_->currentRow();
    if (r >= 0) session_.close_shape(static_cast<std::size_t>(r));
  });
  button("Descriptors", "compute the descriptors that are missing or were cancelled",
         [this] { session_.compute_missing_descriptors(); });
  buttons->addStretch(1);
  sl->addLayout(buttons);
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
  resizeDocks({shape_dock}, {150}, Qt::Vertical);
  resizeDocks({shape_dock}, {310}, Qt::Horizontal);
}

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
                                     QDir(last_dir()).filePath("gics-window.png"), "PNG (*.png)");
    if (!p.isEmpty()) save_window_screenshot(p);
  });
  file->addAction("Export signature plot as &CSV…", this, [this] { on_export_plot("csv"); });
  file->addAction("Export signature plot as S&VG…", this, [this] { on_export_plot("svg"); });
  file->addSeparator();
  file->addAction("&Close shape", QKeySequence::Close, this, [this] {
    const int r = shape_list_->currentRow();
    if (r >= 0) session_.close_shape(static_cast<std::size_t>(r));
  });
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* view = menuBar()->addMenu("&View");
  view->addAction("&Fit all", QKeySequence(Qt::Key_F), this, [this] {
    session_.fit_all();
    viewport_->update();
  });
  QMenu* standard = view->addMenu("&Standard view");
  for (const char* name : {"front", "back", "left", "right", "top", "bottom"})
    standard->addAction(name, this, [this, name] {
      const auto v = render::parse_standard_view(name);
      session_.scene().camera.set_view(v);
      for (auto& c : session_.scene().cell_cameras) c.set_view(v);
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
  QAction* undo = source->addAction("&Undo source", QKeySequence::Undo, this, [this] {
    if (!session_.undo_source()) statusBar()->showMessage("nothing to undo", 3000);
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
  connect(sketch, &QAction::toggled, this, [this](bool on) {
    viewport_->set_sketch_mode(on);
    statusBar()->showMessage(
        on ? "sketch mode: click points, Enter or double-click to finish" : "sketch mode off",
        5000);
  });
  source->addAction("&Finish sketch (Enter)", this, [this] { session_.sketch_finish(); });
  source->addAction("&Undo sketch point (Backspace)", this, [this] { session_.sketch_undo(); });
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

void MainWindow::build_status_bar() {
  hover_label_ = new QLabel;
  hover_label_->setObjectName("hover_readout");
  statusBar()->addPermanentWidget(hover_label_, 1);
  progress_ = new QProgressBar;
  progress_->setRange(0, 1000);
  progress_->setMaximumWidth(220);
  progress_->setTextVisible(true);
  progress_->hide();
  statusBar()->addPermanentWidget(progress_);
  cancel_button_ = new QPushButton("Cancel");
  cancel_button_->setObjectName("cancel_descriptors");
  cancel_button_->hide();
  connect(cancel_button_, &QPushButton::clicked, this, [this] { session_.cancel_descriptors(); });
  statusBar()->addPermanentWidget(cancel_button_);
}

void MainWindow::show_error(const QString& message) {
  last_error_ = message;
  ++error_count_;
  statusBar()->showMessage("error: " + message, 10000);
  std::fprintf(stderr, "gics-viewer: %s\n", message.toLocal8Bit().constData());
  if (!dialogs_) return;
  auto* box = new QMessageBox(QMessageBox::Warning, "GICS Studio", message, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();  // not modal to the event loop: work in the background goes on
}

void MainWindow::on_progress(double fraction, const QString& shape, int queued) {
  progress_->show();
  cancel_button_->show();
  progress_->setValue(static_cast<int>(fraction * 1000.0));
  progress_->setFormat(queued > 0 ? QString("descriptors %1: %p% (%2 more)").arg(shape).arg(queued)
                                  : QString("descriptors %1: %p%").arg(shape));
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

void MainWindow::refresh_plot() {
  std::vector<render::PlotSeries> series;
  for (const PlottedSignature& s : session_.plotted())
    series.push_back(app::signature_series(s.signature, s.label, s.color));
  const bool normalized = session_.state().params.normalized;
  plot_->set_series(std::move(series), QString::fromStdString(app::radius_axis_label(normalized)),
                    QString::fromStdString(app::length_axis_label(normalized)));
}

QString MainWindow::last_dir() const {
  return last_dir_.isEmpty() ? QDir::currentPath() : last_dir_;
}

int MainWindow::open_files(const QStringList& paths) {
  if (!paths.isEmpty()) last_dir_ = QFileInfo(paths.back()).absolutePath();
  const std::size_t before = session_.state().shapes.size();
  const int loaded = session_.load_files(paths);
  // The recent list: the files that opened, newest first.
  const auto& shapes = session_.state().shapes;
  for (std::size_t i = before; i < shapes.size(); ++i) {
    const QString path = QFileInfo(QString::fromStdString(shapes[i].path)).absoluteFilePath();
    recent_files_.removeAll(path);
    recent_files_.prepend(path);
  }
  while (recent_files_.size() > kRecentFiles) recent_files_.removeLast();
  return loaded;
}

void MainWindow::fill_recent_menu() {
  recent_menu_->clear();
  if (recent_files_.isEmpty()) recent_menu_->addAction("(none yet)")->setEnabled(false);
  for (const QString& path : recent_files_)
    recent_menu_->addAction(QFileInfo(path).fileName() + "  —  " + QFileInfo(path).absolutePath(),
                            this, [this, path] { open_files({path}); });
}

bool MainWindow::save_session(const QString& path) {
  try {
    const QByteArray json = session_.save_session();
    write_file_atomically(path.toStdString(),
                          [&](std::ostream& out) { out.write(json.constData(), json.size()); });
  } catch (const std::exception& e) {
    show_error(QString("saving the session failed: %1").arg(e.what()));
    return false;
  }
  statusBar()->showMessage("saved the session to " + path, 5000);
  return true;
}

bool MainWindow::open_session(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) {
    show_error(QString("%1: cannot be read").arg(path));
    return false;
  }
  const QStringList problems = session_.restore_session(f.readAll());
  parameters_->set_params(session_.state().params);
  viewport_->update();
  if (!problems.isEmpty())
    show_error(QString("%1: %2").arg(path, problems.join("; ")));
  else
    statusBar()->showMessage("opened the session " + path, 5000);
  return problems.isEmpty();
}

void MainWindow::on_open() {
  const QStringList paths =
      QFileDialog::getOpenFileNames(this, "Open meshes", last_dir(), kMeshFilter);
  if (!paths.isEmpty()) open_files(paths);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  open_dropped(*event->mimeData());
  event->acceptProposedAction();
}

int MainWindow::open_dropped(const QMimeData& mime) {
  QStringList paths;
  for (const QUrl& url : mime.urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  return paths.isEmpty() ? 0 : open_files(paths);
}

bool MainWindow::export_image(const QString& path, const render::ExportOptions& options) {
  try {
    const render::Image image = viewport_->render_image(options);
    render::write_png(image, path.toStdString());
  } catch (const std::exception& e) {
    show_error(QString("exporting %1 failed: %2").arg(path, e.what()));
    return false;
  }
  statusBar()->showMessage(
      QString("wrote %1 (%2×%3)").arg(path).arg(options.width).arg(options.height), 5000);
  return true;
}

void MainWindow::on_export_image() {
  ExportDialog dialog(this, QDir(last_dir()).filePath("gics.png"), viewport_->size());
  if (dialog.exec() != QDialog::Accepted) return;
  last_dir_ = QFileInfo(dialog.path()).absolutePath();
  export_image(dialog.path(), dialog.options());
}

bool MainWindow::choose_quick_save_dir() {
  const QString start = screenshot_dir_.isEmpty() ? default_screenshot_dir() : screenshot_dir_;
  const QString dir =
      QFileDialog::getExistingDirectory(this, "Folder for quick saves (Ctrl+S)", start);
  if (dir.isEmpty()) return false;
  screenshot_dir_ = dir;
  return true;
}

QString MainWindow::default_screenshot_dir() {
  const QString pictures = QStandardPaths::writableLocation(QStandardPaths::PicturesLocation);
  return QDir(pictures.isEmpty() ? QDir::homePath() : pictures).filePath("GICS Studio");
}

void MainWindow::on_quick_save() {
  // Never silently into a mesh's folder (it may be the repository's or a dataset's): the first
  // Ctrl+S asks where; later ones go there and say so.
  if (screenshot_dir_.isEmpty()) {
    if (dialogs_) {
      if (!choose_quick_save_dir()) return;
    } else {
      screenshot_dir_ = default_screenshot_dir();
    }
  }
  if (!QDir().mkpath(screenshot_dir_)) {
    show_error(QString("cannot create the quick-save folder %1").arg(screenshot_dir_));
    return;
  }
  const QString name = "gics-" + QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss") + ".png";
  render::ExportOptions o;
  o.width = viewport_->frame_width();
  o.height = viewport_->frame_height();
  o.supersample = 2;
  o.scale = static_cast<float>(viewport_->devicePixelRatioF());  // as the window shows it
  const QString path = QDir(screenshot_dir_).filePath(name);
  if (export_image(path, o))
    statusBar()->showMessage(
        QString("saved %1 (File → Quick-save folder… changes where)").arg(path), 8000);
}

bool MainWindow::save_window_screenshot(const QString& path) {
  refresh_plot();
  QApplication::processEvents();
  const QImage image = grab().toImage();
  try {
    write_file_atomically(path.toStdString(), [&](std::ostream& out) {
      QByteArray bytes;
      QBuffer buffer(&bytes);
      buffer.open(QIODevice::WriteOnly);
      if (!image.save(&buffer, "PNG")) throw IoError(path.toStdString() + ": PNG encoding failed");
      out.write(bytes.constData(), bytes.size());
    });
  } catch (const std::exception& e) {
    show_error(QString("saving the window failed: %1").arg(e.what()));
    return false;
  }
  statusBar()->showMessage("wrote " + path, 5000);
  return true;
}

bool MainWindow::export_plot(const QString& path) {
  std::vector<render::PlotSeries> series = plot_->series();
  app::PlotSvgOptions svg;
  svg.title = "GICS signature";
  svg.x_label = plot_->x_label().toStdString();
  svg.y_label = plot_->y_label().toStdString();
  const std::string text = path.endsWith(".svg", Qt::CaseInsensitive) ? app::plot_svg(series, svg)
                                                                      : app::plot_csv(series);
  try {
    write_file_atomically(path.toStdString(), [&](std::ostream& out) { out << text; });
  } catch (const std::exception& e) {
    show_error(QString("exporting the plot failed: %1").arg(e.what()));
    return false;
  }
  statusBar()->showMessage("wrote " + path, 5000);
  return true;
}

void MainWindow::on_export_plot(const QString& extension) {
  const QString path = QFileDialog::getSaveFileName(
      this, "Export signature plot", QDir(last_dir()).filePath("signature." + extension),
      extension == "svg" ? "SVG (*.svg)" : "CSV (*.csv)");
  if (!path.isEmpty()) export_plot(path);
}

void MainWindow::set_columns(int columns) {
  session_.set_layout(columns, shared_camera_action_->isChecked());
}

void MainWindow::load_settings() {
  QSettings s;
  last_dir_ = s.value("last_dir").toString();
  screenshot_dir_ = s.value("screenshot_dir").toString();
  recent_files_ = s.value("recent_files").toStringList();
  if (s.contains("geometry")) restoreGeometry(s.value("geometry").toByteArray());
  if (s.contains("window_state")) restoreState(s.value("window_state").toByteArray());
  shared_camera_action_->setChecked(s.value("shared_camera", true).toBool());
  trackball_action_->setChecked(s.value("trackball", false).toBool());
  session_.set_layout(s.value("columns", 0).toInt(), shared_camera_action_->isChecked());
  s.beginGroup("params");
  QVariantMap stored;
  for (const QString& key : s.childKeys()) stored.insert(key, s.value(key));
  s.endGroup();
  const ViewerParams p = params_from_map(stored);
  session_.set_params(p);
  parameters_->set_params(p);
}

void MainWindow::save_settings() const {
  QSettings s;
  s.setValue("last_dir", last_dir_);
  s.setValue("screenshot_dir", screenshot_dir_);
  s.setValue("recent_files", recent_files_);
  s.setValue("geometry", saveGeometry());
  s.setValue("window_state", saveState());
  s.setValue("shared_camera", session_.scene().shared_camera);
  s.setValue("trackball", trackball_action_->isChecked());
  s.setValue("columns", session_.scene().columns);
  s.beginGroup("params");
  const QVariantMap params = params_to_map(session_.state().params);
  for (auto it = params.begin(); it != params.end(); ++it) s.setValue(it.key(), it.value());
  s.endGroup();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (use_settings_) save_settings();
  QMainWindow::closeEvent(event);
}

// --- scripted use ------------------------------------------------------------------------

void MainWindow::set_log(bool on) {
  log_ = on;
  viewport_->set_frame_timing(on);
}

void MainWindow::run_script(const Script& script) {
  script_ = script;
  script_picked_ = false;
  script_soft_map_started_ = false;
  script_steps_done_ = false;
  QTimer::singleShot(0, this, &MainWindow::script_step);
}

void MainWindow::script_step() {
  if (!script_) return;
  // wait for GL and for the descriptors (the heatmap needs them)
  if (!viewport_->ready() || session_.descriptors_busy() || session_.crest_lines_busy() ||
      session_.soft_map_busy()) {
    if (!viewport_->gl_error().isEmpty()) {  // no OpenGL 3.3: nothing to pick or shoot
      const bool quit = script_->quit;
      script_.reset();
      emit script_finished(1);
      if (quit) QApplication::exit(1);
      return;
    }
    QTimer::singleShot(50, this, &MainWindow::script_step);
    return;
  }
  if (!script_steps_done_) {
    int status = error_count_ > 0 ? 1 : 0;
    if (!script_->pick.isEmpty() && !script_picked_) {
      script_picked_ = true;
      const QString spec = script_->pick;
      const auto colon = spec.indexOf(':');
      const QString shape = spec.left(colon);
      const auto& shapes = session_.state().shapes;
      const std::optional<std::size_t> index = find_shape(shapes, shape);
      if (colon < 0 || !index) {
        show_error(
            QString("--pick %1: expected SHAPE:SOURCE with SHAPE a loaded shape's index or name")
                .arg(spec));
        status = 1;
      } else {
        try {
          const std::string source = spec.mid(colon + 1).toStdString();
          const Source s = parse_source(source, *shapes[*index].mesh);
          if (!session_.set_source(*index, s, shapes[*index].name() + " " + source)) status = 1;
        } catch (const std::exception& e) {
          show_error(QString("--pick %1: %2").arg(spec, e.what()));
          status = 1;
        }
      }
    }
    if (!script_->soft_map.isEmpty()) {
      const QStringList parts = script_->soft_map.split(':');
      bool ok = parts.size() == 3;
      int from = 0, to = 0, v = 0;
      if (ok) from = parts[0].toInt(&ok);
      if (ok) to = parts[1].toInt(&ok);
      if (ok) v = parts[2].toInt(&ok);
      const int n = static_cast<int>(session_.state().shapes.size());
      ok = ok && from >= 0 && from < n && to >= 0 && to < n && from != to;
      if (!ok) {
        show_error(QString("--soft-map %1: expected SOURCE:TARGET:V, two loaded shapes' indices "
                           "and a vertex of the source")
                       .arg(script_->soft_map));
        status = 1;
      } else if (!script_soft_map_started_) {
        script_soft_map_started_ = true;
        if (session_.compute_soft_map(static_cast<std::size_t>(from),
                                      static_cast<std::size_t>(to))) {
          QTimer::singleShot(50, this, &MainWindow::script_step);  // once it is done
          return;
        }
        status = 1;
      } else if (!session_.state().soft_map || !session_.state().soft_map->map) {
        status = 1;  // cancelled or failed (reported)
      } else {
        session_.show_soft_map_row(v);
        if (session_.state().soft_map->vertex != v) {
          show_error(
              QString("--soft-map %1: no vertex %2 on the source").arg(script_->soft_map).arg(v));
          status = 1;
        }
      }
    }
    if (!script_->match_curve.isEmpty()) {
      const QString spec = script_->match_curve;
      const auto colon = spec.lastIndexOf(':');
      const QString shape = spec.left(colon);
      const auto& shapes = session_.state().shapes;
      const std::optional<std::size_t> index = find_shape(shapes, shape);
      bool line_ok = false;
      const int line = spec.mid(colon + 1).toInt(&line_ok);
      if (colon < 0 || !index || !line_ok || !session_.select_curve(*index, line)) {
        show_error(QString("--match-curve %1: expected SHAPE:LINE with SHAPE a loaded shape's "
                           "index or name and LINE one of its crest lines")
                       .arg(spec));
        status = 1;
      }
    }
    // The picked source (or the curve's) is computed off the UI thread: shoot it once shown.
    session_.wait_for_source();
    if (error_count_ > 0) status = 1;
    script_status_ = status;
    script_steps_done_ = true;
  }
  // Sampled heatmaps refine in the background after the source shows: shoot the final picture.
  if (session_.heatmaps_busy()) {
    QTimer::singleShot(50, this, &MainWindow::script_step);
    return;
  }
  int status = error_count_ > 0 ? 1 : script_status_;
  if (!script_->screenshot.isEmpty()) {
    render::ExportOptions o;
    o.width = script_->width > 0 ? script_->width : viewport_->frame_width();
    o.height = script_->height > 0 ? script_->height : viewport_->frame_height();
    if (!export_image(script_->screenshot, o)) status = 1;
  }
  if (!script_->window_shot.isEmpty()) {
    refresh_plot();
    QApplication::processEvents();
    if (!save_window_screenshot(script_->window_shot)) status = 1;
  }
  if (log_ && !viewport_->frame_ms().empty()) {
    std::vector<double> ms = viewport_->frame_ms();
    std::sort(ms.begin(), ms.end());
    std::fprintf(stderr, "gics-viewer [%.1f s]: %zu frames, median %.1f ms, max %.1f ms\n",
                 static_cast<double>(started_.elapsed()) / 1000.0, ms.size(), ms[ms.size() / 2],
                 ms.back());
  }
  const bool quit = script_->quit;
  script_.reset();
  emit script_finished(status);
  if (quit) QApplication::exit(status);
}

}  // namespace gics::viewer
