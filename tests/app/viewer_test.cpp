// SPDX-License-Identifier: MIT
// gics-viewer end to end, with GL (run under xvfb-run): the main window, loading through the
// menu's code, clicking a vertex, the heatmap on every shape, sketching, export, bad files,
// cancelling descriptors, measuring geodesics and sketches snapped to them.
#include "histogram_widget.h"
#include "main_window.h"
#include "parameters_dock.h"
#include "plot_widget.h"
#include "shape_row.h"
#include "sketch.h"
#include "viewport.h"

#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/geodesic_path.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/render/image.h"
#include "gics/render/renderer.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QDialog>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMimeData>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUrl>
#include <QWheelEvent>

#include <cmath>

using namespace gics;
using namespace gics::viewer;

namespace {

const QString kMeshes = QStringLiteral(GICS_RESOURCES "/meshes");
constexpr int kSamples = 48;
// A cancel takes effect at once: within half a second, or two under AddressSanitizer, which
// runs this code several times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr qint64 kCancelBoundMs = 2000;
#else
constexpr qint64 kCancelBoundMs = 500;
#endif

}  // namespace

class ViewerTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir cache_;
  std::unique_ptr<MainWindow> window_;

  Session& session() { return window_->session(); }
  // A visible vertex of shape `shape`: the one under its cell's centre.
  int visible_vertex(std::size_t shape, QPoint offset = {}) {
    const auto r = render::Renderer::cell_rect(session().scene(), window_->viewport().width(),
                                               window_->viewport().height(), shape);
    const auto hit =
        window_->viewport().pick_at(QPoint(r.x + r.width / 2, r.y + r.height / 2) + offset);
    return hit ? static_cast<int>(hit->nearest_vertex) : -1;
  }
  QPoint vertex_position(std::size_t shape, int v) {
    const Eigen::Vector3f p = session().state().shapes[shape].view->positions().row(v).transpose();
    const auto q = window_->viewport().project(shape, p);
    return q ? *q : QPoint(-1, -1);
  }
  QString statusBar_text() { return window_->statusBar()->currentMessage(); }
  // The centre of shape `shape`'s cell, moved by `offset` (widget pixels).
  QPoint cell_point(std::size_t shape, QPoint offset = {}) {
    const auto r = render::Renderer::cell_rect(session().scene(), window_->viewport().width(),
                                               window_->viewport().height(), shape);
    return QPoint(r.x + r.width / 2, r.y + r.height / 2) + offset;
  }
  // The surface point of shape `shape` under widget position `at`, as a click there picks it.
  std::optional<SurfacePoint> surface_point_at(QPoint at, std::size_t shape) {
    const auto hit = window_->viewport().pick_at(at);
    if (!hit || hit->shape != shape) return std::nullopt;
    const Eigen::Vector3d b = hit->barycentric.cast<double>();
    return SurfacePoint{static_cast<int>(hit->face), b / b.sum()};
  }
  // A click on shape `shape` at `offset` from its cell's centre; the point it picks.
  // A click near `offset` from the cell's centre: there, or the nearest point of a small ring
  // around it that shows the shape (a framing may put a hole, e.g. bob's, under the offset).
  std::optional<SurfacePoint> click_on(std::size_t shape, QPoint offset) {
    for (const int r : {0, 8, 16, 24})
      for (int k = 0; k < (r == 0 ? 1 : 8); ++k) {
        const double a = 2.0 * M_PI * k / 8.0;
        const QPoint at = cell_point(shape, offset + QPoint(static_cast<int>(r * std::cos(a)),
                                                            static_cast<int>(r * std::sin(a))));
        if (const std::optional<SurfacePoint> p = surface_point_at(at, shape)) {
          QTest::mouseClick(&window_->viewport(), Qt::LeftButton, {}, at);
          return p;
        }
      }
    return std::nullopt;
  }
  // The exact geodesic distance between two surface points: an exact solve from a.
  static double exact_distance(const Mesh& mesh, const SurfacePoint& a, const SurfacePoint& b) {
    return ExactSolver(mesh).solve_field(Source::point(a)).distance_at(b);
  }
  static double relative_error(double x, double expected) {
    return std::abs(x - expected) / std::max(std::abs(expected), 1e-300);
  }
  void activate() {
    window_->activateWindow();  // shortcuts go to the active window
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
  }
  void wait_for_descriptors() { QTRY_VERIFY_WITH_TIMEOUT(!session().descriptors_busy(), 120000); }

 private slots:
  void initTestCase() {
    QVERIFY(cache_.isValid());
    window_ = std::make_unique<MainWindow>(false);
    window_->set_dialogs(false);
    session().set_cache_dir(cache_.path().toStdString());
    ViewerParams p;
    p.samples = kSamples;
    session().set_params(p);
    window_->resize(1000, 700);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    QTRY_VERIFY(window_->viewport().ready());
    QCOMPARE(window_->open_files({kMeshes + "/spot.obj", kMeshes + "/bob.obj"}), 2);
    QCOMPARE(window_->shape_list().count(), 2);
    wait_for_descriptors();
    for (const ViewerShape& s : session().state().shapes)
      QCOMPARE(s.descriptor_status, DescriptorStatus::ready);
  }

  void click_picks_the_vertex_under_the_mouse() {
    const int v = visible_vertex(0);
    QVERIFY(v >= 0);
    const QPoint at = vertex_position(0, v);
    QElapsedTimer timer;
    timer.start();
    QTest::mouseClick(&window_->viewport(), Qt::LeftButton, {}, at);
    session().wait_for_source();  // computed off the UI thread
    window_->viewport().repaint();
    const double click_ms = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    timer.restart();
    window_->viewport().repaint();
    qInfo("click to painted heatmap: %.1f ms (session %.1f ms; a repaint alone %.1f ms)", click_ms,
          session().last_source_ms(), static_cast<double>(timer.nsecsElapsed()) * 1e-6);
    const AppState& state = session().state();
    QVERIFY(state.source.has_value());
    QVERIFY(state.source->vertex.has_value());
    QCOMPARE(*state.source->vertex, v);
    QCOMPARE(state.source->shape_id, state.shapes[0].id());
    // the signature plot: one series of n points
    QCOMPARE(window_->plot().series().size(), std::size_t{1});
    QCOMPARE(window_->plot().series()[0].x.size(), std::size_t{kSamples});
    // the heatmap on every shape, one range, the source at distance 0
    for (const ViewerShape& s : state.shapes) {
      QCOMPARE(s.heatmap.size(), Eigen::Index{s.mesh->n_vertices()});
      QVERIFY(s.view->has_scalar());
      QVERIFY(!s.view->markers().empty());  // best matches
    }
    QCOMPARE(state.shapes[0].heatmap[v], 0.0);
    QCOMPARE(state.scene.scalar.min, 0.0f);
    QVERIFY(state.scene.scalar.max >= static_cast<float>(state.shapes[1].heatmap.maxCoeff()));
    QVERIFY(!state.shapes[0].view->curves().empty());  // isocontours on the source shape
    // repainting, hovering and restyling upload nothing: only changed quantities go to the GPU
    window_->viewport().repaint();
    const std::uint64_t uploads = window_->viewport().render_stats().buffer_uploads;
    ViewerParams style = state.params;
    style.colormap = render::Colormap::magma;
    session().set_params(style);
    window_->viewport().repaint();
    QCOMPARE(window_->viewport().render_stats().buffer_uploads, uploads);
    // hovering reads the vertex out
    QTest::mouseMove(&window_->viewport(), at);
    QTRY_VERIFY(window_->findChild<QLabel*>("hover_readout")->text().contains("D_GICS"));
    window_->viewport().repaint();
    QCOMPARE(window_->viewport().render_stats().buffer_uploads, uploads);
  }

  void sketched_polyline_becomes_the_source() {
    std::vector<int> vertices;
    for (const QPoint offset : {QPoint(-30, -10), QPoint(0, 10), QPoint(30, -5)}) {
      vertices.push_back(visible_vertex(0, offset));
      QVERIFY(vertices.back() >= 0);
      QTest::mouseClick(&window_->viewport(), Qt::LeftButton, Qt::ShiftModifier,
                        vertex_position(0, vertices.back()));
    }
    QVERIFY(session().state().sketch.has_value());
    const std::vector<SurfacePoint> clicks = session().state().sketch->clicks;
    QCOMPARE(clicks.size(), std::size_t{3});
    QTest::keyClick(&window_->viewport(), Qt::Key_Return);
    session().wait_for_source();
    const AppState& state = session().state();
    QVERIFY(!state.sketch.has_value());
    QVERIFY(state.source.has_value());
    QVERIFY(!state.source->vertex.has_value());
    // its signature is core's signature of the same polyline
    const ViewerShape& s = state.shapes[0];
    const Source line = Source::polyline(sketch_polyline(*s.mesh, clicks));
    const Signature expected = signature(*s.solver, line, state.params.signature_options());
    QCOMPARE(state.source->signature.lengths.size(), Eigen::Index{kSamples});
    QVERIFY((state.source->signature.lengths - expected.lengths).norm() <=
            1e-9 * expected.lengths.norm());
    QVERIFY(state.source->signature.dmax > 0.0);
    for (const ViewerShape& shape : state.shapes)
      QCOMPARE(shape.heatmap.size(), Eigen::Index{shape.mesh->n_vertices()});
  }

  void export_action_writes_the_png() {
    const QString path = cache_.filePath("export.png");
    QTimer::singleShot(100, this, [path] {
      auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
      QVERIFY(dialog);
      dialog->findChild<QLineEdit*>("path")->setText(path);
      dialog->findChild<QCheckBox*>("keep_aspect")->setChecked(false);  // a size of its own
      dialog->findChild<QSpinBox*>("width")->setValue(320);
      dialog->findChild<QSpinBox*>("height")->setValue(200);
      dialog->accept();
    });
    window_->export_action()->trigger();
    QVERIFY(QFile::exists(path));
    const render::Image image = render::read_png(path.toStdString());
    QCOMPARE(image.width, 320);
    QCOMPARE(image.height, 200);
  }

  void plot_exports_csv_with_every_sample() {
    const QString path = cache_.filePath("signature.csv");
    QVERIFY(window_->export_plot(path));
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const auto lines = f.readAll().trimmed().split('\n');
    QCOMPARE(lines.size(), qsizetype{kSamples + 1});  // header + one row per sample
    QVERIFY(window_->export_plot(cache_.filePath("signature.svg")));
  }

  void bad_file_is_reported_and_shapes_survive() {
    const QString bad = cache_.filePath("broken.off");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n");  // truncated
    f.close();
    const int errors = window_->error_count();
    QCOMPARE(window_->open_files({bad}), 0);
    QCOMPARE(window_->error_count(), errors + 1);
    QVERIFY2(window_->last_error().contains("broken.off"), qPrintable(window_->last_error()));
    QCOMPARE(session().state().shapes.size(), std::size_t{2});
    QCOMPARE(window_->shape_list().count(), 2);
    QVERIFY(session().state().source.has_value());
  }

  void cancelled_descriptors_show_nothing_partial() {
    // Exact descriptors (a minute of work on spot and bob) ask first, with an estimate measured
    // from their first sources; after the go, Cancel stops them within half a second.
    ViewerParams p = session().state().params;
    p.samples = kSamples + 1;  // new options: new descriptors
    p.method = Method::exact;
    QSignalSpy asked(&session(), &Session::exact_estimate_ready);
    session().set_params(p);
    for (const ViewerShape& s : session().state().shapes)
      QCOMPARE(s.descriptor_status, DescriptorStatus::awaiting);
    QVERIFY(!session().descriptors_busy());  // nothing runs before the go
    QTRY_COMPARE_WITH_TIMEOUT(asked.count(), 1, 30000);
    QVERIFY2(asked[0][0].toString().contains("spot about"), qPrintable(asked[0][0].toString()));
    for (const ViewerShape& s : session().state().shapes) QVERIFY(s.descriptor_seconds_left > 0.0);
    session().confirm_exact_descriptors();
    QVERIFY(session().descriptors_busy());
    // Both run, and the window stays live meanwhile: 300 ms of events take about 300 ms (they
    // took until a job finished while the jobs held Qt's global pool, which paints).
    QElapsedTimer live;
    live.start();
    QTest::qWait(300);
    QVERIFY2(live.elapsed() < 1500, qPrintable(QString::number(live.elapsed())));
    QElapsedTimer timer;
    timer.start();
    window_->findChild<QPushButton*>("cancel_descriptors")->click();
    for (const ViewerShape& s : session().state().shapes)  // marked at once
      QCOMPARE(s.descriptor_status, DescriptorStatus::cancelled);
    QTRY_VERIFY_WITH_TIMEOUT(!session().descriptors_busy(), 5000);
    const qint64 stopped_ms = timer.elapsed();
    qInfo("exact descriptors stopped %lld ms after Cancel", static_cast<long long>(stopped_ms));
    QVERIFY2(stopped_ms < kCancelBoundMs, qPrintable(QString::number(stopped_ms)));
    for (const ViewerShape& s : session().state().shapes) {
      QCOMPARE(s.descriptor_status, DescriptorStatus::cancelled);
      QVERIFY(!s.descriptors);
      QCOMPARE(s.heatmap.size(), Eigen::Index{0});
      QVERIFY(!std::filesystem::exists(
          descriptor_cache_path(session().cache_dir(), *s.mesh, p.signature_options(), p.method)));
    }
    // the source still shows its distance field and signature of the new n
    QVERIFY(session().state().source.has_value());
    QCOMPARE(session().state().source->signature.radii.size(), Eigen::Index{kSamples + 1});
    QCOMPARE(session().state().scene.overlays.colorbar_label, std::string("geodesic distance"));
    // back to the first options: their descriptors come back from memory, at once
    p.samples = kSamples;
    p.method = Method::heat;
    session().set_params(p);
    for (const ViewerShape& s : session().state().shapes) {
      QCOMPARE(s.descriptor_status, DescriptorStatus::ready);
      QVERIFY(s.descriptors);
    }
    QVERIFY(!session().descriptors_busy());
  }

  void dropped_files_are_opened() {
    QMimeData data;
    data.setUrls({QUrl::fromLocalFile(kMeshes + "/knot1.off")});
    QCOMPARE(window_->open_dropped(data), 1);
    QCOMPARE(session().state().shapes.size(), std::size_t{3});
    QCOMPARE(window_->shape_list().count(), 3);
    QCOMPARE(session().state().shapes[2].name(), std::string("knot1"));
  }

  void mouse_turns_pans_and_zooms_the_camera() {
    Viewport& v = window_->viewport();
    const QPoint c(v.width() / 4, v.height() / 2);
    const glm::vec3 eye = session().scene().camera.eye();
    QTest::mousePress(&v, Qt::LeftButton, {}, c);
    QTest::mouseMove(&v, c + QPoint(20, 0));
    QTest::mouseMove(&v, c + QPoint(60, 10));
    QTest::mouseRelease(&v, Qt::LeftButton, {}, c + QPoint(60, 10));
    const glm::vec3 turned = session().scene().camera.eye();
    QVERIFY(glm::length(turned - eye) > 1e-3f);
    QCOMPARE(session().scene().camera.distance(),
             glm::length(eye - session().scene().camera.target()));
    const float distance = session().scene().camera.distance();
    QWheelEvent wheel(QPointF(c), v.mapToGlobal(QPointF(c)), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&v, &wheel);
    QVERIFY(session().scene().camera.distance() < distance);
    const glm::vec3 target = session().scene().camera.target();
    QTest::mousePress(&v, Qt::RightButton, {}, c);
    QTest::mouseMove(&v, c + QPoint(30, 30));
    QTest::mouseRelease(&v, Qt::RightButton, {}, c + QPoint(30, 30));
    QVERIFY(glm::length(session().scene().camera.target() - target) > 1e-4f);
  }

  void per_cell_cameras_turn_alone() {
    session().set_layout(0, false);
    Viewport& v = window_->viewport();
    const auto r = render::Renderer::cell_rect(session().scene(), v.width(), v.height(), 1);
    const QPoint c(r.x + r.width / 2, r.y + r.height / 2);
    const glm::vec3 eye0 = session().scene().camera_for(0).eye();
    const glm::vec3 eye1 = session().scene().camera_for(1).eye();
    QTest::mousePress(&v, Qt::LeftButton, {}, c);
    QTest::mouseMove(&v, c + QPoint(20, 0));
    QTest::mouseMove(&v, c + QPoint(50, 0));
    QTest::mouseRelease(&v, Qt::LeftButton, {}, c + QPoint(50, 0));
    QVERIFY(glm::length(session().scene().camera_for(1).eye() - eye1) > 1e-3f);
    QVERIFY(glm::length(session().scene().camera_for(0).eye() - eye0) < 1e-6f);
    session().set_layout(0, true);
  }

  void clicking_a_crest_line_matches_curves() {
    window_->crest_action()->trigger();  // View → Crest lines (C)
    QVERIFY(session().state().params.show_crest_lines);
    QVERIFY(session().crest_lines_busy());
    QTRY_VERIFY_WITH_TIMEOUT(!session().crest_lines_busy(), 120000);
    const AppState& state = session().state();
    const ViewerShape& spot = state.shapes[0];
    QVERIFY(spot.crest_lines && !spot.crest_lines->lines.empty());
    QVERIFY(!spot.view->curves().empty());
    window_->viewport().repaint();
    // a crest point in view: its projection picks the surface back within an edge length
    const double h = spot.mesh->mean_edge_length();
    std::optional<QPoint> click;
    int expected = -1;
    for (std::size_t i = 0; i < spot.crest_lines->lines.size() && !click; ++i) {
      const CrestLine& l = spot.crest_lines->lines[i];
      const Eigen::Vector3d p = l.positions[l.positions.size() / 2];
      const auto q = window_->viewport().project(0, p.cast<float>());
      if (!q) continue;
      const auto hit = window_->viewport().pick_at(*q);
      if (!hit || hit->shape != 0 || (hit->position.cast<double>() - p).norm() > h) continue;
      const Eigen::Vector3d at = position(
          *spot.mesh, SurfacePoint{static_cast<int>(hit->face), hit->barycentric.cast<double>()});
      expected = session().crest_line_near(0, at);
      if (expected >= 0) click = *q;
    }
    QVERIFY2(click.has_value(), "a crest line of spot is in view");
    QTest::mouseClick(&window_->viewport(), Qt::LeftButton, {}, *click);
    session().wait_for_source();
    QVERIFY(state.curve_query && state.curve_query->line == expected);
    for (const ViewerShape& s : state.shapes)
      QCOMPARE(s.crest_distances.size(),
               static_cast<Eigen::Index>(s.crest_lines ? s.crest_lines->lines.size() : 0));
    QVERIFY(state.shapes[1].crest_best >= 0);  // bob's best match
    QVERIFY(statusBar_text().contains("best curve matches"));
    // ... and in the viewport's text lines, which a hover does not replace
    QTest::mouseMove(&window_->viewport(), vertex_position(0, visible_vertex(0)));
    QTest::qWait(100);
    bool shown = false;
    for (const std::string& line : state.scene.overlays.text)
      shown = shown || line.find("best curve matches") != std::string::npos;
    QVERIFY(shown);
    window_->viewport().repaint();
    window_->crest_action()->trigger();  // off again
    QVERIFY(!state.params.show_crest_lines);
  }

  void quick_save_never_writes_into_a_mesh_folder() {
    // The meshes came from kMeshes: Ctrl+S used to write there silently.
    const auto pngs_in = [](const QString& dir) {
      return QDir(dir).entryList({"gics-*.png"}, QDir::Files).size();
    };
    const qsizetype before = pngs_in(kMeshes);
    const QString folder = cache_.filePath("shots");
    window_->set_quick_save_dir(folder);
    window_->activateWindow();  // shortcuts go to the active window
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    QTest::keyClick(window_.get(), Qt::Key_S, Qt::ControlModifier);  // the real shortcut
    QTRY_COMPARE(pngs_in(folder), 1);
    QCOMPARE(pngs_in(kMeshes), before);
    QVERIFY2(statusBar_text().contains(folder), qPrintable(statusBar_text()));
  }

  void ctrl_z_undoes_source_picks() {
    session().set_source(0, Source::vertex(10), "spot v:10");
    session().wait_for_source();
    session().set_source(0, Source::vertex(20), "spot v:20");
    session().wait_for_source();
    session().clear_source();
    QVERIFY(!session().state().source);
    window_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
    session().wait_for_source();
    QTRY_VERIFY(session().state().source.has_value());
    QCOMPARE(session().state().source->label, std::string("spot v:20"));
    QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
    session().wait_for_source();
    QTRY_COMPARE(session().state().source->label, std::string("spot v:10"));
    QCOMPARE(*session().state().source->vertex, 10);
  }

  void a_sketch_click_that_misses_says_so() {
    window_->findChild<QAction*>("sketch_mode")->setChecked(true);
    QTest::mouseClick(&window_->viewport(), Qt::LeftButton, {}, QPoint(2, 2));  // a corner
    QVERIFY2(statusBar_text().contains("missed"), qPrintable(statusBar_text()));
    QVERIFY(!session().state().sketch);
    window_->findChild<QAction*>("sketch_mode")->setChecked(false);
  }

  void help_lists_the_shortcuts_and_background_turns_dark() {
    QAction* help = nullptr;
    for (QAction* a : window_->menuBar()->actions())
      if (a->text() == "&Help") help = a;
    QVERIFY(help && help->menu() && help->menu()->actions().size() >= 2);
    window_->findChild<QAction*>("background_black")->trigger();
    QCOMPARE(session().scene().background[0], 0.0f);
    const render::Image image = window_->viewport().render_image({200, 150, 1, false, true});
    QCOMPARE(static_cast<int>(image.pixel(1, 1)[0]), 0);  // the background, at a corner
    window_->findChild<QAction*>("background_white")->trigger();
  }

  void shapes_of_very_different_sizes_are_all_visible() {
    // spot and bob (about 1 unit) beside a copy of spot 100 times larger: with one shared camera
    // the small ones were a few pixels; normalized to unit area all fill their cells, and F
    // keeps it so.
    const Mesh& spot = *session().state().shapes[0].mesh;
    session().add_mesh(make_mesh(100.0 * spot.V(), spot.F()), "spot x100");
    const std::size_t n = session().state().shapes.size(), copy = n - 1;
    QVERIFY(session().scale_normalized());
    const auto fills = [&](std::size_t shape) {
      Viewport& v = window_->viewport();
      const double dpr = v.devicePixelRatioF();
      const render::CellRect c = render::Renderer::cell_rect(
          session().scene(), v.frame_width(), v.frame_height(), shape, static_cast<float>(dpr));
      int x0 = 1 << 30, x1 = -(1 << 30), y0 = x0, y1 = x1;
      const auto& p = session().state().shapes[shape].view->positions();
      for (Eigen::Index i = 0; i < p.rows(); i += 7)
        if (const auto q = v.project(shape, p.row(i).transpose())) {
          x0 = std::min(x0, q->x());
          x1 = std::max(x1, q->x());
          y0 = std::min(y0, q->y());
          y1 = std::max(y1, q->y());
        }
      return std::max((x1 - x0) * dpr / c.width, (y1 - y0) * dpr / c.height);
    };
    window_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    for (int round = 0; round < 2; ++round) {
      for (std::size_t i = 0; i < n; ++i)
        QVERIFY2(fills(i) > 0.4, qPrintable(QString("shape %1: %2").arg(i).arg(fills(i))));
      QTest::keyClick(window_.get(), Qt::Key_F);  // fit all: still every shape
    }
    // off: true sizes, so spot shrinks to a hundredth of its copy
    session().set_scale_mode(Session::ScaleMode::off);
    QVERIFY(!session().scale_normalized());
    QVERIFY2(fills(0) < 0.05, qPrintable(QString::number(fills(0))));
    session().set_scale_mode(Session::ScaleMode::automatic);
    session().close_shape(copy);
    QVERIFY(!session().scale_normalized());  // the others alone compare at true size
  }

  void a_shape_hidden_from_its_row_gives_its_cell_away_and_recent_files_list_it() {
    ShapeRow* row = window_->shape_row(1);
    QVERIFY(row);
    auto* visible = row->findChild<QCheckBox*>("visible");
    QVERIFY(visible && visible->isChecked());
    const Viewport& v = window_->viewport();
    const auto cell = [&](std::size_t i) {
      return render::Renderer::cell_rect(session().scene(), v.frame_width(), v.frame_height(), i,
                                         static_cast<float>(v.devicePixelRatioF()));
    };
    const int wide_before = cell(0).width;
    QTest::mouseClick(visible, Qt::LeftButton, {}, QPoint(4, visible->height() / 2));
    QVERIFY(!session().state().shapes[1].view->visible);
    QVERIFY(cell(1).empty());               // no cell of its own
    QVERIFY(cell(0).width >= wide_before);  // the others take the room
    window_->shape_row(1)->findChild<QCheckBox*>("visible")->click();
    QVERIFY(session().state().shapes[1].view->visible);
    // the files opened are in File → Open recent, newest first
    const QStringList& recent = window_->recent_files();
    QVERIFY(recent.size() >= 2);
    QVERIFY(recent.contains(QFileInfo(kMeshes + "/spot.obj").absoluteFilePath()));
  }

  void a_saved_session_comes_back() {
    session().set_source(0, Source::vertex(33), "spot v:33");
    session().wait_for_source();
    session().pin_source();
    session().set_visible(1, false);
    session().set_up_axis(render::UpAxis::pos_z);
    session().scene().camera.turntable(0.3f, 0.1f);
    const render::Camera::Pose before = session().scene().camera.pose();
    const std::size_t n = session().state().shapes.size();
    const QString path = cache_.filePath("session.gics.json");
    QVERIFY(window_->save_session(path));
    // everything changed ...
    session().set_source(0, Source::vertex(5), "spot v:5");
    session().wait_for_source();
    session().clear_pins();
    session().set_visible(1, true);
    session().set_up_axis(std::nullopt);
    session().scene().camera.turntable(1.0f, 0.0f);
    // ... and back
    QVERIFY(window_->open_session(path));
    session().wait_for_source();
    const auto& st = session().state();
    QCOMPARE(st.shapes.size(), n);
    QVERIFY(!st.shapes[1].view->visible);
    QCOMPARE(st.shapes[0].view->up, render::UpAxis::pos_z);
    QCOMPARE(st.pinned.size(), std::size_t{1});
    QTRY_VERIFY(st.source.has_value());
    QCOMPARE(st.source->label, std::string("spot v:33"));
    const render::Camera::Pose after = session().scene().camera.pose();
    QVERIFY(std::abs(glm::dot(before.orientation, after.orientation)) > 0.9999f);
    QCOMPARE(after.distance, before.distance);
    // a damaged file is refused with a message and changes nothing
    QFile bad(cache_.filePath("bad.json"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("{\"gics_session\": ");
    bad.close();
    const int errors = window_->error_count();
    QVERIFY(!window_->open_session(bad.fileName()));
    QCOMPARE(window_->error_count(), errors + 1);
    QCOMPARE(st.shapes.size(), n);
    session().set_up_axis(std::nullopt);
    session().set_visible(1, true);
    session().clear_pins();
  }

  void measure_mode_traces_the_exact_geodesic() {
    activate();
    QTest::keyClick(window_.get(), Qt::Key_M);  // the real shortcut
    QVERIFY(window_->measure_action()->isChecked());
    QVERIFY(window_->viewport().measure_mode());
    const AppState& state = session().state();
    const std::optional<std::string> source_before =
        state.source ? std::optional(state.source->label) : std::nullopt;
    const std::optional<SurfacePoint> a = click_on(0, QPoint(-40, -25));
    QVERIFY2(a, "A on spot");
    QVERIFY(state.measure_start && state.measure_start->shape_id == state.shapes[0].id());
    QVERIFY(state.measurements.empty());
    // B: the layout may have moved with the readout line A added, so B is picked after it
    const std::optional<SurfacePoint> b = click_on(0, QPoint(35, 30));
    QVERIFY2(b, "B on spot");
    QVERIFY(!state.measure_start);
    QCOMPARE(state.measurements.size(), std::size_t{1});
    QVERIFY(session().paths_busy() || state.measurements[0].done);  // off the UI thread
    QTRY_VERIFY_WITH_TIMEOUT(!session().paths_busy(), 60000);       // the event loop runs
    const Measurement& m = state.measurements[0];
    QVERIFY(m.done && m.path.reachable() && m.path.exact);
    QCOMPARE(m.a.face, a->face);
    QVERIFY((m.a.bary - a->bary).norm() < 1e-9);
    QCOMPARE(m.b.face, b->face);
    QVERIFY((m.b.bary - b->bary).norm() < 1e-9);
    const Mesh& spot = *state.shapes[0].mesh;
    const double expected = exact_distance(spot, m.a, m.b);
    const double straight = (position(spot, m.a) - position(spot, m.b)).norm();
    qInfo("measured %.12g (exact solve %.12g), straight %.12g, %zu path points", m.path.length,
          expected, straight, m.path.points.size());
    QVERIFY2(
        relative_error(m.path.length, expected) <= 1e-9,
        qPrintable(QString("%1 vs %2").arg(m.path.length, 0, 'g', 17).arg(expected, 0, 'g', 17)));
    QVERIFY(relative_error(m.straight, straight) <= 1e-12);
    QVERIFY(m.path.length >= straight * (1.0 - 1e-12));
    validate(Source::polyline(SurfacePolyline{m.path.points}), spot);  // on the surface
    // the readout: in the status bar once done, and in the viewport's text lines
    const QString readout = session().measurement_text(0);
    for (const QString& part :
         {QString::number(expected, 'g', 6), QString::number(straight, 'g', 6),
          QString::number(expected / straight, 'f', 4), QString("units of spot.obj")})
      QVERIFY2(readout.contains(part), qPrintable(readout + " lacks " + part));
    QVERIFY2(statusBar_text().contains(QString::number(expected, 'g', 6)),
             qPrintable(statusBar_text()));
    const auto& text = state.scene.overlays.text;
    QVERIFY(std::find(text.begin(), text.end(), readout.toStdString()) != text.end());
    // drawn: the path as a curve on spot, its label at the midpoint, A and B marked
    const render::ShapeView& view = *state.shapes[0].view;
    QVERIFY(std::any_of(view.curves().begin(), view.curves().end(), [&](const render::Curve& c) {
      return c.points.size() == m.positions.size();
    }));
    QCOMPARE(view.labels().size(), std::size_t{1});
    QVERIFY(
        QString::fromStdString(view.labels()[0].text).contains(QString::number(expected, 'g', 6)));
    // a pick as a source is untouched by measuring
    QVERIFY((state.source ? std::optional(state.source->label) : std::nullopt) == source_before);
  }

  void measurements_stay_until_undone_and_a_session_keeps_them() {
    const AppState& state = session().state();
    QCOMPARE(state.measurements.size(), std::size_t{1});
    const std::uint64_t first_id = state.measurements[0].id;
    const double first_length = state.measurements[0].path.length;
    // A on spot, then a click on bob: A starts again there, and says so
    QVERIFY(click_on(0, QPoint(10, -30)));
    QVERIFY(state.measure_start && state.measure_start->shape_id == state.shapes[0].id());
    QVERIFY(click_on(1, QPoint(-30, -20)));
    QVERIFY(state.measure_start && state.measure_start->shape_id == state.shapes[1].id());
    QVERIFY2(statusBar_text().contains("A is now on bob"), qPrintable(statusBar_text()));
    QVERIFY(click_on(1, QPoint(30, 25)));
    QCOMPARE(state.measurements.size(), std::size_t{2});
    session().wait_for_paths();
    QCOMPARE(state.measurements[0].id, first_id);  // the first one stays
    QCOMPARE(state.measurements[0].path.length, first_length);
    const Measurement& second = state.measurements[1];
    QCOMPARE(second.shape_id, state.shapes[1].id());
    QVERIFY(relative_error(second.path.length,
                           exact_distance(*state.shapes[1].mesh, second.a, second.b)) <= 1e-9);
    // What it looks like, in the default colormap: the export path (File → Export image) and
    // the whole window.
    ViewerParams style = state.params;
    style.colormap = render::Colormap::viridis;
    session().set_params(style);
    window_->viewport().repaint();
    const QString shots = QStringLiteral(GICS_TEST_OUTPUT);
    render::ExportOptions o;
    o.width = 960;
    o.height = 540;
    QVERIFY(window_->export_image(shots + "/viewer_measure.png", o));
    QVERIFY(window_->save_window_screenshot(shots + "/viewer_measure_window.png"));
    // Ctrl+Z removes the last measurement (not the source)
    const std::optional<std::string> source =
        state.source ? std::optional(state.source->label) : std::nullopt;
    activate();
    QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(state.measurements.size(), std::size_t{1});
    QCOMPARE(state.measurements[0].id, first_id);
    QVERIFY((state.source ? std::optional(state.source->label) : std::nullopt) == source);
    QVERIFY(state.shapes[1].view->labels().empty());
    // saved with the session and restored (the path computed again: the same length)
    const QString path = cache_.filePath("measure.gics.json");
    QVERIFY(window_->save_session(path));
    window_->findChild<QAction*>("clear_measurements")->trigger();
    QVERIFY(state.measurements.empty());
    QVERIFY(window_->open_session(path));
    session().wait_for_paths();
    session().wait_for_source();
    QCOMPARE(state.measurements.size(), std::size_t{1});
    QCOMPARE(state.measurements[0].shape_id, state.shapes[0].id());
    QVERIFY(state.measurements[0].done);
    QVERIFY(relative_error(state.measurements[0].path.length, first_length) <= 1e-12);
    // a session file from before measurements (no such key) still opens, with none
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QJsonObject root = QJsonDocument::fromJson(f.readAll()).object();
    f.close();
    QVERIFY(root.contains("measurements"));
    root.remove("measurements");
    QVERIFY(session().restore_session(QJsonDocument(root).toJson()).isEmpty());
    session().wait_for_source();
    QVERIFY(state.measurements.empty());
    // Esc drops a waiting A
    QVERIFY(click_on(0, QPoint(0, 0)));
    QVERIFY(state.measure_start);
    QTest::keyClick(&window_->viewport(), Qt::Key_Escape);
    QVERIFY(!state.measure_start);
    // Clear measurements while one computes: cancelled, and nothing comes back
    QVERIFY(click_on(0, QPoint(-30, -20)));
    QVERIFY(click_on(0, QPoint(30, 20)));
    QCOMPARE(state.measurements.size(), std::size_t{1});
    window_->findChild<QAction*>("clear_measurements")->trigger();
    QVERIFY(state.measurements.empty());
    QTRY_VERIFY_WITH_TIMEOUT(!session().paths_busy(), 10000);
    QVERIFY(state.measurements.empty());
  }

  void a_sketch_snapped_to_geodesics_is_the_source() {
    activate();
    QTest::keyClick(window_.get(), Qt::Key_G);  // snap the sketch to geodesics
    const AppState& state = session().state();
    QVERIFY(state.params.snap_sketch);
    QVERIFY(window_->findChild<QCheckBox*>("snap_sketch")->isChecked());
    QTest::keyClick(window_.get(), Qt::Key_S);  // sketch mode: measure mode goes off
    QVERIFY(window_->findChild<QAction*>("sketch_mode")->isChecked());
    QVERIFY(!window_->measure_action()->isChecked());
    QVERIFY(!window_->viewport().measure_mode());
    for (const QPoint offset : {QPoint(-40, -20), QPoint(0, 25), QPoint(40, -15)})
      QVERIFY(click_on(0, offset));
    QVERIFY(state.sketch && state.sketch->clicks.size() == 3);
    const std::vector<SurfacePoint> clicks = state.sketch->clicks;
    QTest::keyClick(&window_->viewport(), Qt::Key_Return);  // finishes once the paths are in
    QVERIFY(!state.sketch || state.sketch->finish_requested);
    session().wait_for_paths();
    session().wait_for_source();
    QVERIFY(!state.sketch);
    QVERIFY(state.source.has_value());
    QVERIFY2(state.source->label.find("geodesic polyline (3 clicks)") != std::string::npos,
             state.source->label.c_str());
    QCOMPARE(state.source->source.elements.size(), std::size_t{1});
    const auto* line = std::get_if<SurfacePolyline>(&state.source->source.elements[0]);
    QVERIFY(line && line->points.size() > clicks.size());
    const Mesh& spot = *state.shapes[0].mesh;
    double length = 0.0;
    for (std::size_t i = 1; i < line->points.size(); ++i)
      length += (position(spot, line->points[i]) - position(spot, line->points[i - 1])).norm();
    const double expected =
        exact_distance(spot, clicks[0], clicks[1]) + exact_distance(spot, clicks[1], clicks[2]);
    qInfo("snapped sketch: %zu points, length %.12g, exact distances' sum %.12g",
          line->points.size(), length, expected);
    QVERIFY2(relative_error(length, expected) <= 1e-9,
             qPrintable(QString("%1 vs %2").arg(length, 0, 'g', 17).arg(expected, 0, 'g', 17)));
    // the source of isocontours, signature and heatmaps, as a sketch is
    QVERIFY(state.curve_query && state.curve_query->line == -1);
    QCOMPARE(state.source->signature.lengths.size(), Eigen::Index{kSamples});
    QVERIFY(!state.shapes[0].view->curves().empty());
    wait_for_descriptors();  // the sessions opened above read them back from the cache
    for (const ViewerShape& shape : state.shapes)
      QCOMPARE(shape.heatmap.size(), Eigen::Index{shape.mesh->n_vertices()});
    render::ExportOptions o;
    o.width = 960;
    o.height = 540;
    QVERIFY(
        window_->export_image(QStringLiteral(GICS_TEST_OUTPUT "/viewer_snapped_sketch.png"), o));
    QTest::keyClick(window_.get(), Qt::Key_S);
    QTest::keyClick(window_.get(), Qt::Key_G);
    QVERIFY(!state.params.snap_sketch);
    QVERIFY(!window_->findChild<QAction*>("sketch_mode")->isChecked());
  }

  // Issue #31 item 7, what peer viewers have: values imported onto a shape, the shape exported
  // coloured as drawn, the isocontours exported, a shape's colour and opacity, the histogram
  // of the colormap editor and its handles.
  void values_in_and_out_colour_opacity_and_the_histogram() {
    const Mesh& spot = *session().state().shapes[0].mesh;
    const int n = spot.n_vertices();
    // a .csv of numpy.savetxt's kind: the vertex ids
    const QString csv = cache_.filePath("ids.csv");
    {
      QFile f(csv);
      QVERIFY(f.open(QIODevice::WriteOnly));
      for (int v = 0; v < n; ++v) f.write(QByteArray::number(v) + "\n");
    }
    QVERIFY(window_->import_values_file(csv, 0));
    const render::ShapeView& view = *session().state().shapes[0].view;
    QCOMPARE(static_cast<int>(view.scalar().size()), n);
    QCOMPARE(view.scalar()[123], 123.0f);
    QVERIFY(!session().state().shapes[1].view->has_scalar());  // bob has none: plain
    QCOMPARE(session().scene().overlays.colorbar_label, std::string("imported ids"));
    QCOMPARE(session().scene().scalar.min, 0.0f);
    QCOMPARE(session().scene().scalar.max, static_cast<float>(n - 1));
    // a count that is not the shape's: refused, nothing changed
    const int errors = window_->error_count();
    QVERIFY(!window_->import_values_file(csv, 1));
    QCOMPARE(window_->error_count(), errors + 1);
    // the histogram: every value counted, and a drag sets the range by hand
    HistogramWidget& histogram = window_->parameters().histogram();
    int counted = 0;
    for (const int c : histogram.counts()) counted += c;
    QCOMPARE(counted, n);
    histogram.resize(260, 90);
    QTest::mousePress(&histogram, Qt::LeftButton, {},
                      QPoint(static_cast<int>(histogram.x_of(n - 1)), 40));
    QTest::mouseMove(&histogram, QPoint(static_cast<int>(histogram.x_of(0.5 * n)), 40));
    QTest::mouseRelease(&histogram, Qt::LeftButton, {},
                        QPoint(static_cast<int>(histogram.x_of(0.5 * n)), 40));
    QTRY_VERIFY(!session().state().params.auto_range);
    QVERIFY(std::abs(session().scene().scalar.max - 0.5f * static_cast<float>(n)) <
            0.02f * static_cast<float>(n));
    // the shape as drawn, as a coloured PLY that MeshLab reads
    const QString ply = cache_.filePath("spot-colored.ply");
    QVERIFY(window_->export_colored_ply(ply, 0));
    QFile in(ply);
    QVERIFY(in.open(QIODevice::ReadOnly));
    const QByteArray bytes = in.readAll();
    QVERIFY(bytes.startsWith("ply\nformat binary_little_endian 1.0\n"));
    QVERIFY(bytes.contains(QByteArray("element vertex ") + QByteArray::number(n)));
    QVERIFY(!window_->export_colored_ply(cache_.filePath("bob.ply"), 1));  // shows no values
    QVERIFY(!QFile::exists(cache_.filePath("bob.ply")));
    session().set_show_imported(false);
    ViewerParams p = session().state().params;
    p.auto_range = true;
    session().set_params(p);
    window_->parameters().set_params(p);
    // the isocontours as drawn, as OBJ polylines
    session().set_source(0, Source::vertex(200), "spot v:200");
    session().wait_for_source();
    const QString obj = cache_.filePath("contours.obj");
    QVERIFY(window_->export_isocontours(obj));
    QFile contours(obj);
    QVERIFY(contours.open(QIODevice::ReadOnly));
    const QByteArray text = contours.readAll();
    QCOMPARE(static_cast<std::size_t>(text.count("\nl ")),
             session().state().source->contour_curves);
    QVERIFY(session().state().source->contour_curves > 0);
    // bob red and half see-through: lighter over the white background than opaque red
    const auto bob_pixel = [&] {
      render::ExportOptions o;
      o.width = 400;
      o.height = 200;
      o.supersample = 1;
      o.overlays = false;
      const render::Image image = window_->viewport().render_image(o);
      render::Scene scene = session().scene();
      scene.overlays.reserve_panels = false;
      const render::CellRect c = render::Renderer::cell_rect(scene, 400, 200, 1, 1.0f);
      double sum = 0.0;
      for (int y = c.y; y < c.y + c.height; ++y)
        for (int x = c.x; x < c.x + c.width; ++x)
          sum +=
              image.rgba[4 * (static_cast<std::size_t>(y) * 400 + static_cast<std::size_t>(x)) + 1];
      return sum;  // green: 0 on opaque red, towards 255 where white shows through
    };
    session().set_shape_look(1, {1.0f, 0.0f, 0.0f}, 1.0f);
    const double opaque = bob_pixel();
    session().set_shape_look(1, {1.0f, 0.0f, 0.0f}, 0.5f);
    const double half = bob_pixel();
    QVERIFY2(half > opaque * 1.05, qPrintable(QString("%1 vs %2").arg(half).arg(opaque)));
    QCOMPARE(session().state().shapes[1].view->opacity, 0.5f);
    session().set_shape_look(1, {0.78f, 0.78f, 0.80f}, 1.0f);
  }

  void cleanupTestCase() { window_.reset(); }
};

int main(int argc, char** argv) {
  Viewport::request_gl_format();
  QApplication app(argc, argv);
  ViewerTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "viewer_test.moc"
