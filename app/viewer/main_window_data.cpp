// SPDX-License-Identifier: MIT
// The main window's data for other tools, as MeshLab and Polyscope users expect: per-vertex
// values imported onto a shape (.npy, .csv, .txt), the shape exported coloured as drawn (PLY)
// and the source's isocontours exported as polylines (OBJ, PLY).
#include "main_window.h"

#include "gics/app/mesh_export.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QListWidget>
#include <QStatusBar>

namespace gics::viewer {

std::size_t MainWindow::selected_shape() const {
  const int row = shape_list_->currentRow();
  return row > 0 ? static_cast<std::size_t>(row) : 0;
}

bool MainWindow::import_values_file(const QString& path, std::size_t shape) {
  try {
    Eigen::VectorXd values = read_vector(path.toStdString());
    session_.import_values(shape, std::move(values),
                           QFileInfo(path).completeBaseName().toStdString());
  } catch (const std::exception& e) {
    show_error(QString("importing %1 failed: %2").arg(QFileInfo(path).fileName(), e.what()));
    return false;
  }
  statusBar()->showMessage(QString("%1 shown on %2 (View → Show imported values turns them off)")
                               .arg(QFileInfo(path).fileName(),
                                    QString::fromStdString(session_.state().shapes[shape].name())),
                           8000);
  return true;
}

bool MainWindow::export_colored_ply(const QString& path, std::size_t shape) {
  try {
    const auto& shapes = session_.state().shapes;
    if (shape >= shapes.size()) throw InvalidArgument("no shape to export");
    const ViewerShape& s = shapes[shape];
    if (!s.view->has_scalar())
      throw InvalidArgument(s.name() +
                            " shows no values yet: pick a source or import values first");
    const std::string ply = app::colored_mesh_ply(
        *s.mesh, s.view->scalar(), session_.scene().scalar, s.view->base_color,
        "gics-viewer: " + s.name() + ", " + session_.scene().overlays.colorbar_label +
            " as drawn (colours) and as values (property value)");
    write_file_atomically(path.toStdString(), [&](std::ostream& out) { out << ply; });
  } catch (const std::exception& e) {
    show_error(QString("exporting %1 failed: %2").arg(path, e.what()));
    return false;
  }
  statusBar()->showMessage(QString("wrote %1").arg(QFileInfo(path).absoluteFilePath()), 8000);
  return true;
}

bool MainWindow::export_isocontours(const QString& path) {
  try {
    const QString ext = QFileInfo(path).suffix().toLower();
    if (ext != "obj" && ext != "ply")
      throw InvalidArgument("isocontours are written as .obj or .ply");
    const auto& state = session_.state();
    if (!state.source) throw InvalidArgument("no isocontours: pick a source first");
    const SourceState& source = *state.source;
    std::vector<app::Polyline> curves;
    for (std::size_t i = 0; i < source.contour_curves && i < source.curves.size(); ++i) {
      app::Polyline line;
      line.closed = source.curves[i].closed;
      for (const Eigen::Vector3f& p : source.curves[i].points)
        line.points.push_back(p.cast<double>());
      curves.push_back(std::move(line));
    }
    std::string radii;
    for (const double r : source.contour_radii) {
      if (!radii.empty()) radii += ' ';
      radii += std::to_string(r);
    }
    const std::string comment = "gics-viewer isocontours of " + source.label + " at radii " + radii;
    write_file_atomically(path.toStdString(), [&](std::ostream& out) {
      out << (ext == "obj" ? app::polylines_obj(curves, comment)
                           : app::polylines_ply(curves, comment));
    });
  } catch (const std::exception& e) {
    show_error(QString("exporting %1 failed: %2").arg(path, e.what()));
    return false;
  }
  statusBar()->showMessage(QString("wrote %1").arg(QFileInfo(path).absoluteFilePath()), 8000);
  return true;
}

void MainWindow::on_import_values() {
  if (session_.state().shapes.empty()) {
    show_error("open a shape first: the values go onto the shape selected in the Shapes list");
    return;
  }
  const std::size_t shape = selected_shape();
  const QString path = QFileDialog::getOpenFileName(
      this,
      QString("Import vertex values onto %1")
          .arg(QString::fromStdString(session_.state().shapes[shape].name())),
      QString(), "Per-vertex values (*.npy *.csv *.txt)");
  if (!path.isEmpty()) import_values_file(path, shape);
}

void MainWindow::on_export_colored_ply() {
  if (session_.state().shapes.empty()) return;
  const std::size_t shape = selected_shape();
  const QString name =
      QString::fromStdString(session_.state().shapes[shape].name()) + "-colored.ply";
  const QString path = QFileDialog::getSaveFileName(
      this, "Export shape as coloured PLY", QDir(export_dir()).filePath(name), "PLY (*.ply)");
  if (!path.isEmpty()) export_colored_ply(path, shape);
}

void MainWindow::on_export_isocontours() {
  const QString path = QFileDialog::getSaveFileName(this, "Export isocontours",
                                                    QDir(export_dir()).filePath("isocontours.obj"),
                                                    "Polylines (*.obj *.ply)");
  if (!path.isEmpty()) export_isocontours(path);
}

}  // namespace gics::viewer
