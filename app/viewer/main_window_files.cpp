// SPDX-License-Identifier: MIT
// The main window's files: opening meshes (File → Open, recent files, drag and drop) and
// saving and opening sessions.
#include "main_window.h"

#include "parameters_dock.h"
#include "viewport.h"

#include "gics/core/support/atomic_file.h"

#include <QAction>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QListWidget>
#include <QMenu>
#include <QMimeData>
#include <QStatusBar>

namespace gics::viewer {
namespace {

const char* kMeshFilter = "Meshes (*.obj *.off *.ply *.stl);;All files (*)";

}  // namespace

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
  session_path_ = path;
  saved_work_ = work();
  statusBar()->showMessage("saved the session to " + QFileInfo(path).absoluteFilePath(), 8000);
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
  session_path_ = path;
  saved_work_ = work();
  if (!problems.isEmpty())
    show_error(QString("%1: %2").arg(path, problems.join("; ")));
  else
    statusBar()->showMessage("opened the session " + path, 5000);
  return problems.isEmpty();
}

void MainWindow::close_selected_shape() {
  const int r = shape_list_->currentRow();
  if (r < 0) {
    statusBar()->showMessage("select a shape in the Shapes list to close it", 4000);
    return;
  }
  const QString name =
      QString::fromStdString(session_.state().shapes[static_cast<std::size_t>(r)].name());
  session_.close_shape(static_cast<std::size_t>(r));
  statusBar()->showMessage(QString("closed %1 (Ctrl+Z brings it back)").arg(name), 8000);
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

}  // namespace gics::viewer
