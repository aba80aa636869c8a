// SPDX-License-Identifier: MIT
// The main window's wiring: the constructor, the status bar with the descriptor progress, error
// reporting, the settings, closing, and the scripted steps of the command line.
#include "main_window.h"

#include "histogram_widget.h"
#include "parameters_dock.h"
#include "params_io.h"
#include "viewport.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QFileInfo>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>

#include <algorithm>
#include <cstdio>

namespace gics::viewer {
namespace {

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
      parameters_->set_params(session_.state().params);  // the method it went back to
    });
    box->open();  // the window stays live meanwhile
  });
  connect(&session_, &Session::changed, this, &MainWindow::refresh_plot);
  connect(&session_, &Session::changed, this, &MainWindow::refresh_matches);
  connect(&session_, &Session::changed, this, [this] {
    const render::ScalarStyle& style = session_.state().scene.scalar;
    parameters_->set_current_range(style.min, style.max);
    std::vector<std::span<const float>> shown;  // the colormap editor's histogram
    for (const auto& view : session_.state().scene.shapes)
      if (view->visible && view->has_scalar()) shown.emplace_back(view->scalar());
    parameters_->histogram().set_values(shown, style.colormap, style.min, style.max);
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

void MainWindow::build_status_bar() {
  hover_label_ = new QLabel;
  hover_label_->setObjectName("hover_readout");
  statusBar()->addPermanentWidget(hover_label_, 1);
  mode_label_ = new QLabel;
  mode_label_->setObjectName("mode_indicator");
  mode_label_->setStyleSheet(
      "QLabel { background: #ffd54f; color: black; padding: 1px 6px; "
      "border-radius: 3px; font-weight: bold; }");
  mode_label_->hide();
  statusBar()->addPermanentWidget(mode_label_);
  progress_ = new QProgressBar;
  progress_->setObjectName("descriptor_progress");
  progress_->setRange(0, 1000);
  // One line: wide enough for "descriptors NAME: 100% (N more)" (names elided to fit).
  progress_->setFixedWidth(fontMetrics().horizontalAdvance("descriptors refined_elephant: "
                                                           "100% (99 more)") +
                           24);
  progress_->setSizePolicy(QSizePolicy::Fixed, QSizePolicy::Fixed);
  progress_->setTextVisible(true);
  progress_->hide();
  statusBar()->addPermanentWidget(progress_);
  cancel_button_ = new QPushButton("Cancel");
  cancel_button_->setObjectName("cancel_descriptors");
  cancel_button_->hide();
  connect(cancel_button_, &QPushButton::clicked, this, [this] { session_.cancel_descriptors(); });
  statusBar()->addPermanentWidget(cancel_button_);
}

QString MainWindow::viewer_wording(const QString& error) {
  static const QRegularExpression cli_hint(R"(\s*\((see|raise it with) --max-faces\))");
  QString message = error;
  const bool limit = message.contains(cli_hint);
  message.remove(cli_hint);
  if (limit || message.contains("faces can take") || message.contains(", the limit") ||
      message.contains("more than the limit"))
    message +=
        " — the viewer opens meshes up to this size: simplify the mesh first (e.g. "
        "MeshLab's quadric edge collapse decimation), then open the smaller file";
  return message;
}

void MainWindow::show_error(const QString& error) {
  const QString message = viewer_wording(error);
  last_error_ = message;
  ++error_count_;
  statusBar()->showMessage("error: " + message, 10000);
  std::fprintf(stderr, "gics-viewer: %s\n", message.toLocal8Bit().constData());
  if (!dialogs_) return;
  auto* box = new QMessageBox(QMessageBox::Warning, "GICS Studio", message, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();  // not modal to the event loop: work in the background goes on
}

void MainWindow::update_mode_indicator() {
  const bool sketch = sketch_action_ && sketch_action_->isChecked();
  const bool measure = measure_action_ && measure_action_->isChecked();
  mode_label_->setText(sketch    ? "Sketch mode (S): clicks add points, Enter finishes"
                       : measure ? "Measure mode (M): click A, then B"
                                 : QString());
  mode_label_->setVisible(sketch || measure);
  if (sketch || measure)
    viewport_->setCursor(Qt::CrossCursor);
  else
    viewport_->unsetCursor();
}

void MainWindow::on_progress(double fraction, const QString& shape, int queued) {
  progress_->show();
  cancel_button_->show();
  progress_->setValue(static_cast<int>(fraction * 1000.0));
  const QString name = fontMetrics().elidedText(
      shape, Qt::ElideMiddle, fontMetrics().horizontalAdvance("refined_elephant"));
  progress_->setFormat(queued > 0 ? QString("descriptors %1: %p% (%2 more)").arg(name).arg(queued)
                                  : QString("descriptors %1: %p%").arg(name));
  progress_->setToolTip(QString("descriptors of %1, %2 more shapes queued").arg(shape).arg(queued));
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
    if (script_->pin) session_.pin_source();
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
