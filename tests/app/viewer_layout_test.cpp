// SPDX-License-Identifier: MIT
// The layout as a researcher meets it (issue #31, items 1 and 2): five shapes of 3k to 44k
// vertices, Y-up and Z-up, in a real window under xvfb-run. After every step (load, a click, a
// second click, Ctrl+Z, a wheel out and back, closing a shape, resizes) every shape's projected
// vertices lie inside its cell and fill at least 60% of it in the direction that limits them;
// a pick and its undo leave the cells where they were; exports at 4000x2000, 2000x4000 and 1:1
// clip no shape; the Matches table, N and Shift+N turn the camera to the matches, and hovering
// the plot draws that radius's isocontour (items 3 and 4). Screenshots of every step are left
// beside the test for a look.
#include "main_window.h"
#include "matches_table.h"
#include "plot_widget.h"
#include "session.h"
#include "viewport.h"

#include "gics/render/image.h"
#include "gics/render/layout.h"
#include "gics/render/renderer.h"

#include <QApplication>
#include <QDockWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>

using namespace gics;
using namespace gics::viewer;

namespace {

constexpr double kMinFill = 0.6;

struct Fit {
  bool inside = true;
  double fill = 0.0;  // the projection's share of its cell in the limiting direction
  std::string worst;  // the first vertex outside, for the message
};

// Projects every vertex of shape `i` into its cell of a width×height frame (as the renderer
// draws it: Renderer::model_view and projection) and measures how it sits there.
Fit fit_of(const render::Scene& scene, std::size_t i, int width, int height, float scale) {
  const render::FrameLayout layout = render::layout_frame(scene, width, height, scale);
  const render::CellRect cell = layout.cells[i];
  const glm::mat4 m =
      render::Renderer::projection(scene, i, cell) * render::Renderer::model_view(scene, i);
  const auto& p = scene.shapes[i]->positions();
  Fit fit;
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    const glm::vec4 c = m * glm::vec4(p(v, 0), p(v, 1), p(v, 2), 1.0f);
    const double x = c.x / c.w, y = c.y / c.w;
    if (c.w <= 0.0f || std::abs(x) > 1.0 || std::abs(y) > 1.0) {
      if (fit.inside)
        fit.worst = "vertex " + std::to_string(v) + " at ndc (" + std::to_string(x) + ", " +
                    std::to_string(y) + ")";
      fit.inside = false;
    }
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  fit.fill = std::max(x1 - x0, y1 - y0) / 2.0;
  return fit;
}

}  // namespace

class ViewerLayoutTest : public QObject {
  Q_OBJECT

  std::filesystem::path data_ = std::filesystem::path(GICS_SOURCE_DIR) / ".." / "shared" / "data";
  QTemporaryDir cache_;
  std::unique_ptr<MainWindow> window_;
  int step_ = 0;

  Session& session() { return window_->session(); }

  std::vector<render::CellRect> cells() {
    Viewport& v = window_->viewport();
    return render::layout_frame(session().scene(), v.frame_width(), v.frame_height(),
                                static_cast<float>(v.devicePixelRatioF()))
        .cells;
  }

  // Every visible shape whole in its cell and filling it; a screenshot for the eye.
  void check(const char* what) {
    QApplication::processEvents();
    Viewport& v = window_->viewport();
    v.repaint();
    const QString shot = QString("%1/viewer_layout_%2.png").arg(GICS_TEST_OUTPUT).arg(++step_);
    v.grabFramebuffer().save(shot);
    const render::Scene& scene = session().scene();
    double least = 1.0;
    for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
      if (!scene.shapes[i]->visible) continue;
      const Fit f = fit_of(scene, i, v.frame_width(), v.frame_height(),
                           static_cast<float>(v.devicePixelRatioF()));
      least = std::min(least, f.fill);
      const QString where = QString("%1: %2 (%3)").arg(what, scene.shapes[i]->name().c_str(), shot);
      QVERIFY2(f.inside, qPrintable(where + " is clipped: " + f.worst.c_str()));
      QVERIFY2(f.fill >= kMinFill,
               qPrintable(where + QString(" fills %1 of its cell").arg(f.fill)));
    }
    qInfo("%s: every shape inside its cell, the least filled at %.2f", what, least);
  }

  // A real click on shape `i`: at the first of its vertices from `v` on that shows (the pick
  // there hits the shape), as a user clicks what they see.
  void click_shape(std::size_t i, Eigen::Index v) {
    Viewport& viewport = window_->viewport();
    const auto& p = session().scene().shapes[i]->positions();
    std::optional<QPoint> at;
    for (Eigen::Index k = v; k < p.rows() && !at; k += 37) {
      const auto q = viewport.project(i, p.row(k).transpose());
      if (!q) continue;
      const auto hit = viewport.pick_at(*q);
      if (hit && hit->shape == i) at = q;
    }
    QVERIFY2(at, "no vertex of the shape shows");
    QTest::mouseClick(&viewport, Qt::LeftButton, {}, *at);
    session().wait_for_source();
    QTRY_VERIFY_WITH_TIMEOUT(session().state().source.has_value(), 30000);
    QTRY_COMPARE(session().state().source->shape_id, session().state().shapes[i].id());
  }

  void wheel(QPoint at, int delta) {
    Viewport& v = window_->viewport();
    QWheelEvent e(QPointF(at), v.mapToGlobal(QPointF(at)), QPoint(), QPoint(0, delta), Qt::NoButton,
                  Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&v, &e);
  }

 private slots:
  void initTestCase() {
    if (!std::filesystem::exists(data_ / "single" / "cgal" / "refined_elephant.off"))
      QSKIP("the shared data folder is absent");
    window_ = std::make_unique<MainWindow>(false);
    window_->set_dialogs(false);
    session().set_cache_dir(cache_.path().toStdString());
    window_->resize(1280, 800);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    QTRY_VERIFY(window_->viewport().ready());
    // 2.9k (Y-up), 5.3k (Y-up), 25k (Z-up, lying), 19k (Z-up) and 44k vertices
    const QStringList meshes = {
        QString::fromStdString(
            (data_ / "single" / "keenan_crane" / "spot_triangulated.obj").string()),
        QString::fromStdString((data_ / "single" / "keenan_crane" / "bob_tri.obj").string()),
        QString::fromStdString((data_ / "tosca_hires" / "dog0.off").string()),
        QString::fromStdString((data_ / "tosca_hires" / "horse0.off").string()),
        QString::fromStdString((data_ / "single" / "cgal" / "refined_elephant.off").string())};
    QCOMPARE(window_->open_files(meshes), 5);
    window_->activateWindow();  // the shortcuts (Ctrl+Z) go to the active window
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
  }

  void every_step_keeps_every_shape_whole_in_a_cell_that_does_not_move() {
    if (!window_) QSKIP("no data");
    check("loaded");
    const auto before = cells();
    click_shape(0, 1000);
    check("first click");
    const auto picked = cells();
    for (std::size_t i = 0; i < before.size(); ++i) {  // the grid stays; nothing moved
      QCOMPARE(picked[i].x, before[i].x);
      QCOMPARE(picked[i].y, before[i].y);
      QCOMPARE(picked[i].width, before[i].width);
      QCOMPARE(picked[i].height, before[i].height);
    }
    click_shape(3, 500);
    check("second click, on the horse");
    QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
    QTRY_COMPARE(session().state().source->shape_id, session().state().shapes[0].id());
    check("Ctrl+Z");
    const auto undone = cells();
    for (std::size_t i = 0; i < before.size(); ++i) QCOMPARE(undone[i].y, before[i].y);
    // the wheel out and back over the dog: the user's zoom, kept, and nothing clipped
    const render::CellRect dog = cells()[2];
    const double dpr = window_->viewport().devicePixelRatioF();
    const QPoint over(static_cast<int>((dog.x + dog.width / 2) / dpr),
                      static_cast<int>((dog.y + dog.height / 2) / dpr));
    wheel(over, -240);
    wheel(over, 240);
    check("wheel out and back in");
    // a real drag turns every shape a quarter round: framed for the new view, all stay whole
    {
      QTest::mousePress(&window_->viewport(), Qt::LeftButton, {}, over);
      for (int step = 1; step <= 6; ++step)
        QTest::mouseMove(&window_->viewport(), over + QPoint(30 * step, 4 * step));
      QTest::mouseRelease(&window_->viewport(), Qt::LeftButton, {}, over + QPoint(180, 24));
      check("dragged a quarter round");
      const auto turned = cells();  // a turn moves no cell
      for (std::size_t i = 0; i < before.size(); ++i) {
        QCOMPARE(turned[i].x, before[i].x);
        QCOMPARE(turned[i].y, before[i].y);
        QCOMPARE(turned[i].height, before[i].height);
      }
    }
    session().close_shape(1);  // bob
    check("bob closed");
    QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
    QTRY_COMPARE(session().scene().shapes.size(), std::size_t{5});
    check("bob back");
    for (const QSize size : {QSize(1024, 768), QSize(1800, 700), QSize(1100, 1000)}) {
      window_->resize(size);
      QTest::qWait(50);
      check(qPrintable(QString("resized to %1x%2").arg(size.width()).arg(size.height())));
    }
    window_->resize(1280, 800);
  }

  void exports_clip_no_shape_at_any_aspect() {
    if (!window_) QSKIP("no data");
    for (const QSize size : {QSize(4000, 2000), QSize(2000, 4000), QSize(2000, 2000)}) {
      render::ExportOptions o;
      o.width = size.width();
      o.height = size.height();
      o.supersample = 1;
      // the export dialog's scale: the window enlarged
      o.scale = static_cast<float>(std::min(static_cast<double>(o.width) / window_->width(),
                                            static_cast<double>(o.height) / window_->height()));
      // what the export draws: the window's scene without the reserved empty panels
      render::Scene scene = session().scene();
      scene.overlays.reserve_panels = false;
      double least = 1.0;
      for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
        const Fit f = fit_of(scene, i, o.width, o.height, o.scale);
        const QString where = QString("%1x%2 export: %3")
                                  .arg(o.width)
                                  .arg(o.height)
                                  .arg(scene.shapes[i]->name().c_str());
        QVERIFY2(f.inside, qPrintable(where + " is clipped: " + f.worst.c_str()));
        QVERIFY2(f.fill >= kMinFill, qPrintable(where + QString(" fills %1").arg(f.fill)));
        least = std::min(least, f.fill);
      }
      qInfo("%dx%d export: every shape inside its cell, the least filled at %.2f", o.width,
            o.height, least);
      const render::Image image = window_->viewport().render_image(o);
      QCOMPARE(image.width, o.width);
      const std::string path = std::string(GICS_TEST_OUTPUT) + "/viewer_layout_export_" +
                               std::to_string(o.width) + "x" + std::to_string(o.height) + ".png";
      render::write_png(image, path);
    }
  }

  // Item 3 and 4: the Matches table and N turn the camera to the matches; hovering the plot
  // draws that radius's isocontour on the source shape.
  void matches_and_plot_are_linked_to_the_shapes() {
    if (!window_) QSKIP("no data");
    click_shape(0, 1000);
    QTRY_VERIFY_WITH_TIMEOUT(session().matches().size() >= 10, 120000);  // spot's and bob's
    auto* table = window_->findChild<MatchesTable*>("matches_table");
    QVERIFY(table);
    table->parentWidget()->show();
    if (auto* dock = qobject_cast<QDockWidget*>(table->parentWidget())) dock->raise();
    QTRY_COMPARE(table->rowCount(), static_cast<int>(session().matches().size()));
    QTest::qWait(50);
    const auto orientation = [&] { return session().scene().camera.pose().orientation; };
    const glm::quat before = orientation();
    const QRect row = table->visualItemRect(table->item(2, 0));
    QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, row.center());
    QCOMPARE(table->currentRow(), 2);
    QVERIFY(glm::length(glm::vec4(orientation().x - before.x, orientation().y - before.y,
                                  orientation().z - before.z, orientation().w - before.w)) > 1e-4f);
    check("turned to match 3 of spot");
    window_->activateWindow();
    QTest::keyClick(window_.get(), Qt::Key_N);
    QCOMPARE(table->currentRow(), 3);
    QTest::keyClick(window_.get(), Qt::Key_N, Qt::ShiftModifier);
    QCOMPARE(table->currentRow(), 2);
    check("N, then Shift+N");
    // the plot: hover the current source's sample 40
    PlotWidget& plot = window_->plot();
    if (auto* dock = qobject_cast<QDockWidget*>(plot.parentWidget()->parentWidget())) dock->raise();
    QTest::qWait(50);
    const int last = static_cast<int>(plot.series().size()) - 1;
    const auto at = plot.sample_position(last, 40);
    QVERIFY(at);
    QTest::mouseMove(&plot, at->toPoint());
    QTRY_VERIFY(session().hover_radius().has_value());
    const SourceState& source = *session().state().source;
    QVERIFY(std::abs(*session().hover_radius() - source.signature.radii[40]) <= 1e-12);
    const auto& curves = session().state().shapes[0].view->curves();
    const bool highlighted = std::any_of(curves.begin(), curves.end(), [](const render::Curve& c) {
      return c.color[0] == 1.0f && c.color[1] == 0.0f && c.color[2] == 0.85f && c.points.size() > 2;
    });
    QVERIFY2(highlighted, "no highlighted isocontour on the source shape");
    check("plot sample 40 hovered");
    QEvent leave(QEvent::Leave);
    QApplication::sendEvent(&plot, &leave);
    QTRY_VERIFY(!session().hover_radius().has_value());
  }

  void cleanupTestCase() { window_.reset(); }
};

QTEST_MAIN(ViewerLayoutTest)
#include "viewer_layout_test.moc"
