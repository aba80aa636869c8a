// SPDX-License-Identifier: MIT
// The main window's exports: images (the Export dialog and Ctrl+S's quick save), the window
// screenshot and the signature plot as CSV or SVG.
#include "main_window.h"

#include "export_dialog.h"
#include "plot_widget.h"
#include "viewport.h"

#include "gics/app/plot_export.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"
#include "gics/render/image.h"

#include <QApplication>
#include <QBuffer>
#include <QDateTime>
#include <QDialog>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QStandardPaths>
#include <QStatusBar>

namespace gics::viewer {

bool MainWindow::export_image(const QString& path, const render::ExportOptions& options) {
  try {
    const render::Image image = viewport_->render_image(options);
    render::write_png(image, path.toStdString());
  } catch (const std::exception& e) {
    show_error(QString("exporting %1 failed: %2").arg(path, e.what()));
    return false;
  }
  statusBar()->showMessage(QString("wrote %1 (%2×%3)")
                               .arg(QFileInfo(path).absoluteFilePath())
                               .arg(options.width)
                               .arg(options.height),
                           8000);
  return true;
}

void MainWindow::on_export_image() {
  const QString dir = export_dir();
  const QString name = "gics-" + QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss") + ".png";
  ExportDialog dialog(this, QDir(dir).filePath(name), viewport_->size());
  if (dialog.exec() != QDialog::Accepted) return;
  if (!QDir().mkpath(QFileInfo(dialog.path()).absolutePath())) {
    show_error(QString("cannot create the folder %1").arg(QFileInfo(dialog.path()).absolutePath()));
    return;
  }
  export_image(dialog.path(), dialog.options());
}

QString MainWindow::export_dir() const {
  // Never a mesh's folder (a dataset's, the repository's): the quick-save folder, made if missing.
  const QString dir = screenshot_dir_.isEmpty() ? default_screenshot_dir() : screenshot_dir_;
  QDir().mkpath(dir);
  return dir;
}

bool MainWindow::choose_quick_save_dir() {
  const QString start = screenshot_dir_.isEmpty() ? default_screenshot_dir() : screenshot_dir_;
  QDir().mkpath(start);  // the dialog cannot open a folder that does not exist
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
  statusBar()->showMessage("wrote " + QFileInfo(path).absoluteFilePath(), 8000);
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
  statusBar()->showMessage("wrote " + QFileInfo(path).absoluteFilePath(), 8000);
  return true;
}

void MainWindow::on_export_plot(const QString& extension) {
  const QString path = QFileDialog::getSaveFileName(
      this, "Export signature plot", QDir(export_dir()).filePath("signature." + extension),
      extension == "svg" ? "SVG (*.svg)" : "CSV (*.csv)");
  if (!path.isEmpty()) export_plot(path);
}

}  // namespace gics::viewer
