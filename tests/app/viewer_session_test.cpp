// SPDX-License-Identifier: MIT
// A real session, timed (label slow: minutes): spot, bob, TOSCA's wolf0, CGAL's man_6890 and
// refined_elephant (3k to 44k vertices) in one window, heat descriptors, a click, a parameter
// typed and taken back, exact descriptors declined after their estimate, and a cancel. It prints
// the figures the README's viewer section quotes and checks that no work is lost on the way.
#include "main_window.h"
#include "session.h"
#include "viewport.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <filesystem>

using namespace gics;
using namespace gics::viewer;

class ViewerSessionTest : public QObject {
  Q_OBJECT

 private slots:
  void four_meshes_heat_then_exact_then_cancel() {
    const std::filesystem::path data =
        std::filesystem::path(GICS_SOURCE_DIR) / ".." / "shared" / "data";
    if (!std::filesystem::exists(data / "single" / "cgal" / "refined_elephant.off"))
      QSKIP("the shared data folder is absent");
    QTemporaryDir cache;
    MainWindow window(false);
    window.set_dialogs(false);
    window.session().set_cache_dir(cache.path().toStdString());  // cold: nothing cached
    window.resize(1280, 800);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY(window.viewport().ready());
    const QStringList meshes = {
        QString::fromStdString(
            (data / "single" / "keenan_crane" / "spot_triangulated.obj").string()),
        QString::fromStdString((data / "single" / "keenan_crane" / "bob_tri.obj").string()),
        QString::fromStdString((data / "tosca_hires" / "wolf0.off").string()),
        QString::fromStdString((data / "single" / "cgal" / "man_6890.off").string()),
        QString::fromStdString((data / "single" / "cgal" / "refined_elephant.off").string())};
    QElapsedTimer clock;
    clock.start();
    QCOMPARE(window.open_files(meshes), 5);
    Session& session = window.session();
    const auto& shapes = session.state().shapes;
    QVERIFY(session.scale_normalized());  // the wolf is 100 times the others
    // each shape's heatmap, timed from the load (smallest first, concurrently)
    std::vector<double> ready(shapes.size(), -1.0);
    session.set_source(0, Source::vertex(1000), "spot v:1000");
    while (std::any_of(ready.begin(), ready.end(), [](double t) { return t < 0.0; })) {
      QTest::qWait(50);
      for (std::size_t i = 0; i < shapes.size(); ++i)
        if (ready[i] < 0.0 && shapes[i].descriptor_status == DescriptorStatus::ready)
          ready[i] = static_cast<double>(clock.elapsed()) / 1000.0;
      QVERIFY2(clock.elapsed() < 1500000, "descriptors take more than 25 minutes");
    }
    for (std::size_t i = 0; i < shapes.size(); ++i)
      qInfo("heat descriptors of %s (%d vertices) ready after %.1f s", shapes[i].name().c_str(),
            shapes[i].mesh->n_vertices(), ready[i]);
    // a click on spot: the distance maps on every shape
    QElapsedTimer click;
    click.start();
    session.set_source(0, Source::vertex(500), "spot v:500");
    session.wait_for_source();
    window.viewport().repaint();
    qInfo("click to every heatmap painted: %.0f ms",
          static_cast<double>(click.nsecsElapsed()) * 1e-6);
    for (const ViewerShape& s : shapes)
      QCOMPARE(s.heatmap.size(), Eigen::Index{s.mesh->n_vertices()});
    // n = 99 and back: the first set comes back from memory at once
    ViewerParams p = session.state().params;
    p.samples = 99;
    session.set_params(p);
    p.samples = 100;
    QElapsedTimer back;
    back.start();
    session.set_params(p);
    for (const ViewerShape& s : shapes) QCOMPARE(s.descriptor_status, DescriptorStatus::ready);
    qInfo("back to n = 100: every heatmap in %.0f ms",
          static_cast<double>(back.nsecsElapsed()) * 1e-6);
    // exact: asks first with an estimate, nothing runs meanwhile; declined, heat stays cached
    QSignalSpy asked(&session, &Session::exact_estimate_ready);
    p.method = Method::exact;
    session.set_params(p);
    // the n = 99 jobs, cancelled by going back, finish their source in hand; then nothing runs
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 10000);
    for (const ViewerShape& s : shapes) QCOMPARE(s.descriptor_status, DescriptorStatus::awaiting);
    QTRY_COMPARE_WITH_TIMEOUT(asked.count(), 1, 120000);
    qInfo("%s", qPrintable(asked[0][0].toString()));
    session.confirm_exact_descriptors();
    QTest::qWait(1000);
    QElapsedTimer cancel;
    cancel.start();
    session.cancel_descriptors();
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 10000);
    qInfo("exact descriptors of all shapes stopped %.0f ms after Cancel",
          static_cast<double>(cancel.nsecsElapsed()) * 1e-6);
    QVERIFY(cancel.elapsed() < 5000);
  }
};

int main(int argc, char** argv) {
  Viewport::request_gl_format();
  QApplication app(argc, argv);
  ViewerSessionTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "viewer_session_test.moc"
