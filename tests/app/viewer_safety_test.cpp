// SPDX-License-Identifier: MIT
// No work lost, and the small things (issue #31, items 5 and 6), in the real window under
// xvfb-run with real keys: an autosaved session survives a SIGKILL of the real gics-viewer,
// Ctrl+W is undone by Ctrl+Z, quitting with unsaved work asks, exports go to the quick-save
// folder (made if missing) and say where, the mode indicator, three shape rows, one-line
// progress, and load errors without the command line's --max-faces.
#include "export_dialog.h"
#include "main_window.h"
#include "viewport.h"

#include <QAbstractButton>
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QProcess>
#include <QProgressBar>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <memory>

using namespace gics;
using namespace gics::viewer;

namespace {

const QString kMeshes = QString(GICS_RESOURCES) + "/meshes";

// The autosave's JSON, or an empty object while there is none.
QJsonObject read_json(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

// Clicks `button` of the first visible message box named `name` once it shows.
void answer_later(const QString& name, QMessageBox::StandardButton button) {
  QTimer::singleShot(100, [name, button] {
    for (QWidget* w : QApplication::topLevelWidgets())
      if (auto* box = qobject_cast<QMessageBox*>(w); box && box->objectName() == name)
        return box->button(button)->click();
    answer_later(name, button);  // not up yet
  });
}

}  // namespace

class ViewerSafetyTest : public QObject {
  Q_OBJECT

  QTemporaryDir dir_;
  std::unique_ptr<MainWindow> window_;
  Session& session() { return window_->session(); }
  void activate() {  // shortcuts go to the active window
    window_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
  }
  void shot(const QString& name) {
    QApplication::processEvents();
    QVERIFY(window_->grab().save(QString(GICS_TEST_OUTPUT) + "/" + name));
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    window_ = std::make_unique<MainWindow>(false);
    window_->set_dialogs(false);
    session().set_cache_dir((QString(GICS_TEST_OUTPUT) + "/viewer_cache").toStdString());
    window_->resize(1280, 800);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    QTRY_VERIFY(window_->viewport().ready());
    QCOMPARE(
        window_->open_files({kMeshes + "/spot.obj", kMeshes + "/bob.obj", kMeshes + "/spot.obj"}),
        3);
    activate();
  }

  // Item 5: the real binary, killed, gives its shapes, source and pin back on the next launch.
  void autosave_survives_a_kill() {
    QTemporaryDir config;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("XDG_CONFIG_HOME", config.path());
    env.insert("GICS_CACHE_DIR", QString(GICS_TEST_OUTPUT) + "/viewer_cache");
    const QString autosave = config.path() + "/gics/gics-viewer/autosave.gics.json";
    QProcess viewer;
    viewer.setProcessEnvironment(env);
    viewer.start(GICS_VIEWER_EXE, {kMeshes + "/spot.obj", kMeshes + "/bob.obj", "--pick",
                                   "spot:v:1000", "--pin", "--log"});
    QVERIFY(viewer.waitForStarted());
    QTRY_VERIFY_WITH_TIMEOUT(
        read_json(autosave).contains("source") && read_json(autosave)["pins"].toArray().size() == 1,
        20000);
    viewer.kill();  // SIGKILL: no clean quit
    QVERIFY(viewer.waitForFinished());
    QVERIFY(QFileInfo::exists(autosave));

    QProcess again;  // no meshes: the autosave comes back, and --log says what
    again.setProcessEnvironment(env);
    const QString png = QString(GICS_TEST_OUTPUT) + "/viewer_restored_window.png";
    again.start(GICS_VIEWER_EXE, {"--log", "--window-screenshot", png, "--quit"});
    QVERIFY(again.waitForFinished(30000));
    const QString log = QString::fromLocal8Bit(again.readAllStandardError());
    QVERIFY2(again.exitCode() == 0, qPrintable(log));
    QVERIFY2(log.contains("restored the session autosaved"), qPrintable(log));
    QVERIFY2(log.contains(": spot, bob; source spot v:1000; 1 pinned signature"), qPrintable(log));
    QVERIFY(QFileInfo::exists(png));
  }

  // Item 5: written after a change, atomically, and removed on a clean quit (in-process).
  void clean_quit_removes_the_autosave() {
    const QString path = dir_.filePath("autosave/autosave.gics.json");
    MainWindow w(false);
    w.set_dialogs(false);
    w.set_autosave(path);
    QCOMPARE(w.open_files({kMeshes + "/spot.obj"}), 1);
    QTRY_VERIFY_WITH_TIMEOUT(read_json(path)["shapes"].toArray().size() == 1, 10000);
    QVERIFY(w.close());
    QVERIFY(!QFileInfo::exists(path));
  }

  // Item 5: Ctrl+W closes the selected shape, Ctrl+Z brings it back in its place, still hidden.
  void close_is_undone() {
    session().set_visible(1, false);
    window_->shape_list().setCurrentRow(1);
    const std::uint64_t id = session().state().shapes[1].id();
    QTest::keyClick(window_.get(), Qt::Key_W, Qt::ControlModifier);
    QCOMPARE(session().state().shapes.size(), std::size_t(2));
    QVERIFY(window_->statusBar()->currentMessage().contains("closed bob (Ctrl+Z"));
    QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(session().state().shapes.size(), std::size_t(3));
    QCOMPARE(session().state().shapes[1].id(), id);
    QCOMPARE(session().state().shapes[1].name(), std::string("bob"));
    QVERIFY(!session().state().shapes[1].view->visible);
    QCOMPARE(window_->shape_list().count(), 3);
    session().set_visible(1, true);
  }

  // Item 5: Export image proposes the quick-save folder, made if missing; saves say where.
  void exports_go_to_the_quick_save_folder() {
    const QString folder = dir_.filePath("not/yet/there");
    window_->set_quick_save_dir(folder);
    QString proposed;
    QTimer::singleShot(200, [&] {
      for (QWidget* w : QApplication::topLevelWidgets())
        if (auto* d = dynamic_cast<ExportDialog*>(w)) {
          proposed = d->path();
          d->accept();
        }
    });
    window_->export_action()->trigger();
    QCOMPARE(QFileInfo(proposed).absolutePath(), QFileInfo(folder).absoluteFilePath());
    QVERIFY(QFileInfo::exists(proposed));
    QVERIFY(
        window_->statusBar()->currentMessage().contains(QFileInfo(proposed).absoluteFilePath()));
    activate();
    QTest::keyClick(window_.get(), Qt::Key_S, Qt::ControlModifier);  // quick save
    QVERIFY(window_->statusBar()->currentMessage().startsWith("saved " + folder + "/gics-"));
    QCOMPARE(QDir(folder).entryList({"*.png"}).size() >= 1, true);
  }

  // Item 6: the sketch and measure modes say so in the status bar while on.
  void mode_indicator_shows_while_a_mode_is_on() {
    auto* label = window_->findChild<QLabel*>("mode_indicator");
    QVERIFY(label);
    QVERIFY(!label->isVisible());
    activate();
    QTest::keyClick(window_.get(), Qt::Key_S);
    QVERIFY(label->isVisible());
    QVERIFY(label->text().startsWith("Sketch mode"));
    QCOMPARE(window_->viewport().cursor().shape(), Qt::CrossCursor);
    QTest::keyClick(window_.get(), Qt::Key_M);
    QVERIFY(label->text().startsWith("Measure mode"));
    shot("viewer_safety_measure_mode.png");
    QTest::keyClick(window_.get(), Qt::Key_M);
    QVERIFY(!label->isVisible());
  }

  // Item 6: at 1280×800 the Shapes list shows three whole rows; the progress text is one line.
  void three_rows_and_one_line_progress() {
    const QListWidget& list = window_->shape_list();
    QVERIFY(list.sizeHintForRow(0) > 0);
    QVERIFY2(list.viewport()->height() >= 3 * list.sizeHintForRow(0),
             qPrintable(QString("%1 px for rows of %2 px")
                            .arg(list.viewport()->height())
                            .arg(list.sizeHintForRow(0))));
    emit session().descriptor_progress(0.42, "refined_elephant", 3);
    auto* bar = window_->findChild<QProgressBar*>("descriptor_progress");
    QVERIFY(bar && bar->isVisible());
    QApplication::processEvents();
    QVERIFY(bar->fontMetrics().horizontalAdvance(bar->text()) < bar->width());
    QVERIFY(bar->height() < 2 * bar->fontMetrics().height());
    shot("viewer_safety_progress.png");
    emit session().descriptors_idle();
  }

  // Item 6: errors say what a viewer user can do, never the command line's --max-faces.
  void load_errors_do_not_name_max_faces() {
    const QString ply = dir_.filePath("huge.ply");
    QFile f(ply);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\n"
        "end_header\n");
    f.close();
    QCOMPARE(window_->open_files({ply}), 0);
    QVERIFY(!window_->last_error().contains("--max-faces"));
    QVERIFY2(window_->last_error().contains("simplify the mesh"),
             qPrintable(window_->last_error()));
    const QString old_wording = MainWindow::viewer_wording(
        "big.ply: more than 10 faces, the limit of 10 (see --max-faces)");
    QVERIFY(!old_wording.contains("--max-faces"));
    QVERIFY(old_wording.contains("simplify the mesh"));
    QCOMPARE(MainWindow::viewer_wording("spot.obj: cannot be read"), "spot.obj: cannot be read");
  }

  // Item 5: with unsaved work, quitting asks: Cancel keeps the window, Discard quits.
  void quit_asks_with_unsaved_work() {
    window_->mark_saved();
    QVERIFY(!window_->unsaved());
    const auto& spot = *session().state().shapes[0].mesh;
    QVERIFY(session().set_source(0, parse_source("v:1000", spot), "spot v:1000"));
    session().wait_for_source();
    QVERIFY(window_->unsaved());
    window_->set_dialogs(true);
    answer_later("save_question", QMessageBox::Cancel);
    QVERIFY(!window_->close());
    QVERIFY(window_->isVisible());
    answer_later("save_question", QMessageBox::Discard);
    QVERIFY(window_->close());
    window_->set_dialogs(false);
  }

  void cleanupTestCase() { window_.reset(); }
};

int main(int argc, char** argv) {
  Viewport::request_gl_format();
  QApplication app(argc, argv);
  ViewerSafetyTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "viewer_safety_test.moc"
