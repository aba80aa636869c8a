// SPDX-License-Identifier: MIT
// A real session, timed (label slow: minutes): spot, bob, TOSCA's wolf0, CGAL's man_6890 and
// refined_elephant (3k to 44k vertices; its heatmap from 2000 samples) in one window, heat
// descriptors, a click and the sampled heatmap's refinement, a parameter
// typed and taken back, exact descriptors declined after their estimate, and a cancel. It prints
// the figures the README's viewer section quotes and checks that no work is lost on the way.
#include "main_window.h"
#include "session.h"
#include "viewport.h"

#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/subdivision.h"
#include "gics/core/signature/sampled_map.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <filesystem>
#include <fstream>
#include <string>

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
    // refined_elephant's map is sampled: interpolated at once, refined in the background
    QVERIFY(shapes.back().sampled && !shapes.back().heatmap_refined);
    QTRY_VERIFY_WITH_TIMEOUT(!session.heatmaps_busy(), 120000);
    QVERIFY(shapes.back().heatmap_refined);
    qInfo("click to the refined heatmap of refined_elephant: %.0f ms",
          static_cast<double>(click.nsecsElapsed()) * 1e-6);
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

  // A scan-sized mesh, made not shipped: refined_elephant Loop-subdivided twice (711,420
  // vertices, 1.42M faces). It loads, renders, a mouse click picks its vertex, the heatmap shows
  // from the first samples and then from all 2000, refined; memory stays within 4 GB.
  void a_711k_vertex_mesh_loads_renders_picks_and_maps() {
    const std::filesystem::path data =
        std::filesystem::path(GICS_SOURCE_DIR) / ".." / "shared" / "data";
    if (!std::filesystem::exists(data / "single" / "cgal" / "refined_elephant.off"))
      QSKIP("the shared data folder is absent");
    Mesh big = loop_subdivide(
        load_mesh((data / "single" / "cgal" / "refined_elephant.off").string()).mesh, 2);
    QCOMPARE(big.n_vertices(), 711420);
    QTemporaryDir cache;
    MainWindow window(false);
    window.set_dialogs(false);
    window.session().set_cache_dir(cache.path().toStdString());
    window.resize(1280, 800);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY(window.viewport().ready());
    Session& session = window.session();
    QElapsedTimer clock;
    clock.start();
    session.add_mesh(std::move(big), "elephant711k");
    const double added = seconds(clock);
    const ViewerShape& shape = session.state().shapes[0];
    QCOMPARE(session.map_samples_of(shape), kSampledMapSamples);
    // Frames: the first paints upload the mesh; then a repaint alone.
    window.viewport().repaint();
    QElapsedTimer frame;
    frame.start();
    window.viewport().repaint();
    const double frame_ms = static_cast<double>(frame.nsecsElapsed()) * 1e-6;
    // A click at the middle of the cell picks the vertex under it (through the pick buffer).
    const QPoint middle(window.viewport().width() / 2, window.viewport().height() / 2);
    QElapsedTimer pick;
    pick.start();
    const auto hit = window.viewport().pick_at(middle);
    const double pick_ms = static_cast<double>(pick.nsecsElapsed()) * 1e-6;
    QVERIFY(hit.has_value());
    QTest::mouseClick(&window.viewport(), Qt::LeftButton, {}, middle);
    session.wait_for_source();  // its field waits for the heat precompute the first job began
    const double source = seconds(clock);
    QVERIFY(session.state().source && session.state().source->vertex);
    QCOMPARE(*session.state().source->vertex, static_cast<int>(hit->nearest_vertex));
    QTRY_VERIFY_WITH_TIMEOUT(shape.heatmap.size() > 0, 300000);
    const double first = seconds(clock);
    QVERIFY(shape.sampled && !shape.sampled_final);  // the coarse samples' map
    QTRY_VERIFY_WITH_TIMEOUT(shape.has_descriptors(), 600000);
    const double all = seconds(clock);
    QTRY_VERIFY_WITH_TIMEOUT(shape.heatmap_refined && !session.heatmaps_busy(), 600000);
    const double refined = seconds(clock);
    QCOMPARE(shape.heatmap[*session.state().source->vertex], 0.0);
    const double peak_gb = peak_rss_gb();
    qInfo(
        "711k vertices: added %.1f s, frame %.0f ms, pick %.0f ms; source shown %.1f s, first "
        "heatmap %.1f s, from 2000 samples %.1f s, refined %.1f s after the load; peak RSS "
        "%.2f GB",
        added, frame_ms, pick_ms, source, first, all, refined, peak_gb);
    QVERIFY(peak_gb < 4.0);
  }

 private:
  static double seconds(const QElapsedTimer& t) { return static_cast<double>(t.elapsed()) / 1e3; }
  // The process's peak resident set (VmHWM), in GB.
  static double peak_rss_gb() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
      if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1e6;  // kB
    return 0.0;
  }
};

int main(int argc, char** argv) {
  Viewport::request_gl_format();
  QApplication app(argc, argv);
  ViewerSessionTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "viewer_session_test.moc"
