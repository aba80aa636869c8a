// SPDX-License-Identifier: MIT
// The main window's safety net: what counts as unsaved work, the question on quitting with it,
// the autosaved session (written a short while after each change, removed on a clean quit) and
// its restore after a crash or a kill.
#include "main_window.h"

#include "parameters_dock.h"

#include "gics/core/support/atomic_file.h"

#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMessageBox>
#include <QStandardPaths>
#include <QStatusBar>

#include <cstdio>

namespace gics::viewer {
namespace {

constexpr int kAutosaveDelayMs = 2000;  // after the first change of a burst

// What was restored, in words: "spot, bob; source spot v:1000; 1 pinned signature".
QString session_summary(const QByteArray& json) {
  const QJsonObject root = QJsonDocument::fromJson(json).object();
  QStringList names;
  for (const QJsonValue& v : root["shapes"].toArray()) names << v.toObject()["name"].toString();
  QString text = names.isEmpty() ? QString("no shapes") : names.join(", ");
  if (root.contains("source")) text += "; source " + root["source"].toObject()["label"].toString();
  const auto count = [&](const char* key, const char* what) {
    const qsizetype n = root[key].toArray().size();
    if (n > 0) text += QString("; %1 %2%3").arg(n).arg(what).arg(n == 1 ? "" : "s");
  };
  count("pins", "pinned signature");
  count("measurements", "measurement");
  return text;
}

}  // namespace

QString MainWindow::default_autosave_path() {
  return QDir(QStandardPaths::writableLocation(QStandardPaths::AppConfigLocation))
      .filePath("autosave.gics.json");
}

QByteArray MainWindow::work() const {
  // The session less what only moves the eye (cameras): a rotation is not work to lose.
  QJsonObject root = QJsonDocument::fromJson(session_.save_session()).object();
  root.remove("camera");
  root.remove("cell_cameras");
  return QJsonDocument(root).toJson(QJsonDocument::Compact);
}

void MainWindow::set_autosave(const QString& path) {
  autosave_path_ = path;
  autosave_timer_.setSingleShot(true);
  autosave_timer_.setInterval(kAutosaveDelayMs);
  if (autosave_connected_) return;
  autosave_connected_ = true;
  connect(&autosave_timer_, &QTimer::timeout, this, &MainWindow::write_autosave);
  // Not restarted by later changes: a busy session (progress, refinements) is still saved.
  const auto schedule = [this] {
    if (!autosave_path_.isEmpty() && !autosave_timer_.isActive()) autosave_timer_.start();
  };
  connect(&session_, &Session::changed, this, schedule);
  connect(&session_, &Session::shapes_changed, this, schedule);
}

void MainWindow::write_autosave() {
  if (autosave_path_.isEmpty()) return;
  if (session_.state().shapes.empty()) {  // nothing to bring back
    QFile::remove(autosave_path_);
    autosaved_.clear();
    return;
  }
  const QByteArray json = session_.save_session();
  if (json == autosaved_) return;
  try {
    QDir().mkpath(QFileInfo(autosave_path_).absolutePath());
    write_file_atomically(autosave_path_.toStdString(),
                          [&](std::ostream& out) { out.write(json.constData(), json.size()); });
    autosaved_ = json;
    if (log_)
      std::fprintf(stderr, "gics-viewer [%.1f s]: autosaved the session to %s\n",
                   static_cast<double>(started_.elapsed()) / 1000.0,
                   autosave_path_.toLocal8Bit().constData());
  } catch (const std::exception& e) {  // once: the next change tries again
    statusBar()->showMessage(QString("autosave failed: %1").arg(e.what()), 5000);
  }
}

bool MainWindow::restore_autosave(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return false;
  const QByteArray json = f.readAll();
  const QString when = QFileInfo(path).lastModified().toString("yyyy-MM-dd HH:mm");
  if (dialogs_) {
    const auto answer = QMessageBox::question(
        this, "Restore session?",
        QString("GICS Studio did not quit cleanly. Restore the session autosaved at %1 (%2)?")
            .arg(when, session_summary(json)),
        QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
    if (answer != QMessageBox::Yes) return false;
  }
  const QStringList problems = session_.restore_session(json);
  parameters_->set_params(session_.state().params);
  saved_work_.clear();  // never saved as a session: quitting asks
  if (!problems.isEmpty()) show_error(QString("%1: %2").arg(path, problems.join("; ")));
  emit session_.message(QString("restored the session autosaved at %1 (the last run did not quit "
                                "cleanly): %2")
                            .arg(when, session_summary(json)));
  return true;
}

bool MainWindow::ask_to_save() {
  QMessageBox box(QMessageBox::Question, "Quit GICS Studio",
                  "The session has changes that are not saved (shapes, source, pins, "
                  "measurements or parameters). Save the session before quitting?",
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setObjectName("save_question");
  box.setDefaultButton(QMessageBox::Save);
  const int answer = box.exec();
  if (answer == QMessageBox::Discard) return true;
  if (answer != QMessageBox::Save) return false;
  const QString path = session_path_.isEmpty() ? QFileDialog::getSaveFileName(
                                                     this, "Save session",
                                                     QDir(last_dir()).filePath("session.gics.json"),
                                                     "GICS Studio sessions (*.json)")
                                               : session_path_;
  return !path.isEmpty() && save_session(path);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (dialogs_ && unsaved() && !ask_to_save()) {
    event->ignore();
    return;
  }
  if (use_settings_) save_settings();
  autosave_timer_.stop();
  if (!autosave_path_.isEmpty()) QFile::remove(autosave_path_);  // a clean quit
  QMainWindow::closeEvent(event);
}

}  // namespace gics::viewer
