// SPDX-License-Identifier: MIT
// The viewer's GL-free parts under QT_QPA_PLATFORM=offscreen: the Session (loading, picking,
// heatmaps, errors), sketched polylines, the parameters dock and the plot's CSV and SVG.
#include "export_dialog.h"
#include "gics/app/plot_export.h"
#include "lazy_solver.h"
#include "main_window.h"
#include "parameters_dock.h"
#include "params_io.h"
#include "plot_widget.h"
#include "session.h"
#include "sketch.h"
#include "viewport.h"

#include "gics/app/source_view.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/sampled_map.h"

#include <QApplication>
#include <QCheckBox>
#include <QFile>
#include <QListWidget>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

using namespace gics;
using namespace gics::viewer;

namespace {
const QString kMeshes = QStringLiteral(GICS_RESOURCES "/meshes");

// The elliptic cylinder of tests/core/applications/crest_lines_test.cpp: x = 2 cos θ, y = sin θ, z
// in [0, 4]; its only crests are the two ridges (±2, 0, z).
Mesh elliptic_cylinder(int n_around = 96, int n_along = 48) {
  const Mesh c = procedural::cylinder(1.0, 4.0, n_around, n_along);
  Eigen::MatrixX3d V = c.V();
  V.col(0) *= 2.0;
  return make_mesh(V, c.F());
}

// A session with its own descriptor cache, exact geodesics and one shape.
struct ExactSession {
  QTemporaryDir cache;
  Session session;
  explicit ExactSession(Mesh mesh, int samples = ViewerParams{}.samples) {
    session.set_cache_dir(cache.path().toStdString());
    ViewerParams p;
    p.method = Method::exact;
    p.samples = samples;
    session.set_params(p);
    session.add_mesh(std::move(mesh), "shape");
  }
};

// A session with its own descriptor cache and the given parameters.
struct CachedSession {
  QTemporaryDir cache;
  Session session;
  explicit CachedSession(const ViewerParams& p = {}) {
    session.set_cache_dir(cache.path().toStdString());
    session.set_params(p);
  }
  // A pick of vertex v of shape `shape`, waited for.
  void pick(std::size_t shape, int v) {
    const SurfacePoint at = vertex_point(*session.state().shapes[shape].mesh, v);
    session.pick(shape, at.face, at.bary, v);
    session.wait_for_source();
  }
};

// Waits for the crest job, which must be running (off the UI thread) with nothing shown yet.
void wait_for_crest_lines(Session& session) {
  QVERIFY(session.crest_lines_busy());
  for (const ViewerShape& s : session.state().shapes) QVERIFY(!s.crest_lines);
  QTRY_VERIFY_WITH_TIMEOUT(!session.crest_lines_busy(), 120000);
}
}  // namespace

class ViewerWidgetsTest : public QObject {
  Q_OBJECT

 private slots:
  void session_loads_picks_and_maps() {
    QTemporaryDir cache;
    Session session;
    session.set_cache_dir(cache.path().toStdString());
    ViewerParams p;
    p.samples = 100;  // the paper's n, so the logged latency is the default one
    session.set_params(p);
    QSignalSpy errors(&session, &Session::error);
    QCOMPARE(
        session.load_files({kMeshes + "/spot.obj", kMeshes + "/missing.obj", kMeshes + "/bob.obj"}),
        2);
    QCOMPARE(errors.count(), 1);
    QVERIFY(errors.front().front().toString().contains("missing.obj"));
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    const int v = 1000;
    const Mesh& spot = *session.state().shapes[0].mesh;
    const SurfacePoint at = vertex_point(spot, v);
    session.pick(0, at.face, at.bary, v);
    session.wait_for_source();
    const AppState& s = session.state();
    QVERIFY(s.source && s.source->vertex == v);
    QCOMPARE(s.source->signature.radii.size(), Eigen::Index{100});
    qInfo("pick to heatmaps on spot and bob (n = 100, heat): %.1f ms", session.last_source_ms());
    QCOMPARE(s.shapes[0].heatmap[v], 0.0);
    QCOMPARE(s.shapes[1].heatmap.size(), Eigen::Index{s.shapes[1].mesh->n_vertices()});
    QVERIFY(session.readout(0, v).contains("geodesic distance 0"));
    // without the heatmap layer: the distance field, isolines at the signature radii in mesh
    // units (also when the signature is normalized)
    ViewerParams field = s.params;
    field.show_heatmap = false;
    field.normalized = true;
    session.set_params(field);
    session.wait_for_source();
    QCOMPARE(s.scene.overlays.colorbar_label, std::string("geodesic distance"));
    // isolines at the isocontours' radii: a legible number, spread evenly up to d_max
    QCOMPARE(s.scene.scalar.isoline_levels.size(),
             static_cast<std::size_t>(app::kDefaultIsocontours));
    QCOMPARE(s.scene.scalar.isoline_levels.back(), static_cast<float>(s.source->signature.dmax));
    QCOMPARE(s.source->signature.radii[99], 1.0);
    QVERIFY(s.shapes[0].view->has_scalar() && !s.shapes[1].view->has_scalar());
    field.normalized = false;
    field.show_heatmap = true;
    session.set_params(field);
    session.wait_for_source();
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    QCOMPARE(s.shapes[0].heatmap[v], 0.0);
    // pinning keeps the signature in the plot
    session.pin_source();
    QCOMPARE(session.plotted().size(), std::size_t{2});
    // the pin says its D_GICS to the current signature: 0, the same source
    QVERIFY2(QString::fromStdString(session.plotted()[0].label).contains("(D_GICS to "),
             session.plotted()[0].label.c_str());
    QVERIFY(QString::fromStdString(session.plotted()[0].label).endsWith(": 0)"));
    // the hover readout: vertex, face, position, normal, curvatures, distances
    const QString readout = session.readout(0, v, 3);
    for (const char* part : {"vertex", "face 3", "at (", "normal (", "k1 ", "k2 ", "D_GICS 0"})
      QVERIFY2(readout.contains(part), qPrintable(readout));
    // closing a shape keeps the others and their heatmaps
    session.close_shape(1);
    QCOMPARE(s.shapes.size(), std::size_t{1});
    QCOMPARE(s.scene.shapes.size(), std::size_t{1});
    QCOMPARE(s.shapes[0].heatmap[v], 0.0);
  }

  // The viewer's heat solvers prefactor on first use, i.e. in the first background job (31 s
  // on a 711k-vertex mesh would otherwise freeze the window that loads it), and give the
  // fields a HeatSolver gives, also when two threads ask first at once.
  void heat_solvers_are_built_by_their_first_job() {
    const Mesh mesh = procedural::torus(2.0, 0.7, 30, 12);
    const auto lazy = viewer_solver(mesh, Method::heat);
    QVERIFY(dynamic_cast<const LazySolver*>(lazy.get()));
    QCOMPARE(lazy->method(), Method::heat);
    QVERIFY(!dynamic_cast<const LazySolver*>(viewer_solver(mesh, Method::exact).get()));
    const Eigen::VectorXd truth = HeatSolver(mesh).solve(Source::vertex(5)).values;
    Eigen::VectorXd a, b;
    std::thread first([&] { a = lazy->solve(Source::vertex(5)).values; });
    std::thread second([&] { b = lazy->solve(Source::vertex(5)).values; });
    first.join();
    second.join();
    QVERIFY((a.array() == truth.array()).all());
    QVERIFY((b.array() == truth.array()).all());
  }

  // Big shapes (here: --map-samples 200 on spot's 2930 vertices) get their heatmap from samples:
  // a coarse eighth of them shows first, the final samples' map is interpolated as soon as a
  // source shows, and its refinement runs in the background and then replaces it, exactly the
  // core's sampled map. A newer source drops an older source's refinement.
  void big_shapes_get_sampled_heatmaps_refined_in_the_background() {
    QTemporaryDir cache;
    Session session;
    session.set_cache_dir(cache.path().toStdString());
    session.set_map_samples(200);
    ViewerParams p;
    p.samples = 16;
    session.set_params(p);
    QSignalSpy messages(&session, &Session::message);
    QSignalSpy errors(&session, &Session::error);
    QCOMPARE(session.load_files({kMeshes + "/spot.obj"}), 1);
    const ViewerShape& shape = session.state().shapes[0];
    QCOMPARE(session.map_samples_of(shape), 200);
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    const auto said = [&](const QString& part) {
      return std::any_of(messages.begin(), messages.end(), [&](const QList<QVariant>& m) {
        return m.front().toString().contains(part);
      });
    };
    QVERIFY(said("heatmap from its first 25 of 200 samples"));
    QVERIFY(shape.sampled && shape.sampled_final && !shape.descriptors);
    QCOMPARE(shape.sampled->samples.size(), std::size_t{200});
    QCOMPARE(shape.descriptor_status, DescriptorStatus::ready);
    QVERIFY(std::filesystem::exists(sampled_cache_path(session.cache_dir(), *shape.mesh,
                                                       p.signature_options(), p.method, 200)));

    // Two picks: the first one's refinement is dropped, the second's shows.
    session.set_source(0, Source::vertex(10), "spot v:10");
    session.wait_for_source();
    QVERIFY(!shape.heatmap_refined);
    session.set_source(0, Source::vertex(1000), "spot v:1000");
    session.wait_for_source();
    const Signature& signature = session.state().source->signature;
    // At once: the interpolated map, and a refinement running.
    QVERIFY(!shape.heatmap_refined);
    QVERIFY(session.heatmaps_busy());
    QVERIFY((shape.heatmap.array() ==
             interpolated_distance_map(signature, *shape.sampled, *shape.mesh).array())
                .all());
    QVERIFY(session.readout(0, 5).contains("samples, refining"));
    QTRY_VERIFY_WITH_TIMEOUT(!session.heatmaps_busy(), 60000);
    QVERIFY(shape.heatmap_refined);
    QCOMPARE(errors.count(), 0);
    DescriptorOptions o;
    o.signature = p.signature_options();
    o.signature.components = false;
    const Eigen::VectorXd expected =
        sampled_distance_map(signature, *shape.sampled, *shape.solver, {.samples = 200}, o);
    QVERIFY((shape.heatmap.array() == expected.array()).all());
    QCOMPARE(shape.heatmap[1000], 0.0);  // the source's own vertex, refined
    QVERIFY(said("heatmap of spot refined"));
    QVERIFY(session.readout(0, 5).contains("map from 200 samples"));

    // Another shape's descriptors arriving leave spot's refined map alone (they restarted its
    // refinement, seconds on a big shape, before).
    const std::uint64_t token = shape.heatmap_token;
    session.add_mesh(procedural::icosphere(1.0, 2), "small");  // 162 vertices: all-vertex
    const ViewerShape& spot = session.state().shapes[0];       // the vector grew: `shape` is stale
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 60000);
    QCOMPARE(session.state().shapes[1].heatmap.size(), Eigen::Index{162});
    QCOMPARE(spot.heatmap_token, token);
    QVERIFY(spot.heatmap_refined && !session.heatmaps_busy());
    QVERIFY((spot.heatmap.array() == expected.array()).all());
    session.close_shape(1);

    // Other options and back: the samples come back from memory, the heatmap refines again.
    ViewerParams other = p;
    other.samples = 17;
    session.set_params(other);
    QVERIFY(!spot.sampled);
    session.set_params(p);
    QVERIFY(spot.sampled && spot.sampled_final);
    QCOMPARE(spot.descriptor_status, DescriptorStatus::ready);
    session.wait_for_source();
    QTRY_VERIFY_WITH_TIMEOUT(!session.heatmaps_busy(), 60000);
    QVERIFY(spot.heatmap_refined);
    QVERIFY((spot.heatmap.array() == expected.array()).all());
  }

  // A pick is computed off the UI thread: nothing of it shows until it is done, and picks made
  // meanwhile replace each other, so the last one is what shows. A source that is not one on the
  // shape is refused at once.
  void picks_are_computed_in_the_background() {
    ExactSession exact(procedural::torus(2.0, 0.7, 40, 16));
    Session& session = exact.session;
    session.cancel_descriptors();  // not needed here
    const Mesh& mesh = *session.state().shapes[0].mesh;
    const AppState& s = session.state();
    const auto pick = [&](int v) {
      const SurfacePoint at = vertex_point(mesh, v);
      session.pick(0, at.face, at.bary, v);
    };
    pick(1);
    QVERIFY(session.source_busy());
    QVERIFY(!s.source);
    pick(2);
    pick(3);
    QTRY_VERIFY_WITH_TIMEOUT(!session.source_busy(), 60000);  // through the event loop
    QVERIFY(s.source && s.source->vertex == 3);
    pick(4);
    QVERIFY(s.source && s.source->vertex == 3);  // shown until the new one is done
    session.wait_for_source();
    QVERIFY(s.source && s.source->vertex == 4);
    // New options while a pick is computing: that pick is what is recomputed, with them.
    pick(5);
    ViewerParams more = s.params;
    more.samples = s.params.samples + 7;
    session.set_params(more);
    session.wait_for_source();
    QVERIFY(s.source && s.source->vertex == 5);
    QCOMPARE(s.source->signature.radii.size(), static_cast<Eigen::Index>(more.samples));
    QSignalSpy errors(&session, &Session::error);
    QVERIFY(!session.set_source(0, Source::vertex(mesh.n_vertices()), "out of range"));
    QCOMPARE(errors.count(), 1);
    QVERIFY(!session.source_busy());
  }

  // With exact geodesics the source's isocontours are drawn on the exact level set: on a plane
  // the points of a curve are at one Euclidean distance from the source, but for the few that
  // exact_isocontours leaves on chords where the exact set has another shape than the linear
  // one. The piecewise-linear level set of this coarse grid has almost none on the circle.
  void exact_isocontours_lie_on_circles() {
    ExactSession exact(procedural::plane_patch(2.0, 2.0, 10, 10, 0.3), 20);
    Session& session = exact.session;
    const int v = 5 * 11 + 5;  // the middle vertex
    const Mesh& mesh = *session.state().shapes[0].mesh;
    const SurfacePoint at = vertex_point(mesh, v);
    session.pick(0, at.face, at.bary, v);
    session.wait_for_source();
    const AppState& s = session.state();
    QVERIFY(s.source && !s.source->curves.empty());
    const Eigen::Vector3f centre = mesh.V().row(v).transpose().cast<float>();
    int points = 0, off = 0;
    for (const render::Curve& curve : s.source->curves) {
      // The radius: the median distance of the curve's points.
      std::vector<float> d;
      for (const Eigen::Vector3f& x : curve.points) d.push_back((x - centre).norm());
      std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
      const float r = d[d.size() / 2];
      for (const Eigen::Vector3f& x : curve.points) {
        ++points;
        off += !(std::abs((x - centre).norm() - r) <= 1e-5f * r + 1e-6f);  // float points
      }
    }
    QVERIFY2(off * 20 <= points, qPrintable(QString("%1 of %2 points off").arg(off).arg(points)));
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
  }

  void sketched_polylines_stay_on_the_surface() {
    const Mesh mesh = load_mesh((kMeshes + "/spot.obj").toStdString()).mesh;
    std::vector<SurfacePoint> clicks;
    for (const int f : {10, 500, 2000, 4000}) clicks.push_back({f, Eigen::Vector3d(0.2, 0.3, 0.5)});
    const SurfacePolyline line = sketch_polyline(mesh, clicks);
    QVERIFY(line.points.size() > clicks.size());
    validate(Source::polyline(line), mesh);  // throws if a segment left the surface
    QCOMPARE(line.points.front().face, 10);
    QCOMPARE(line.points.back().face, 4000);
    const std::vector<int> path = edge_path(mesh, 0, 0);
    QCOMPARE(path.size(), std::size_t{1});
  }

  void parameters_round_trip() {
    ParametersWidget widget;
    ViewerParams p;
    p.samples = 37;
    p.sampling_exponent = 2.0;
    p.method = Method::fmm;
    p.colormap = render::Colormap::turbo;
    p.show_isolines = false;
    p.cone_radius = 1.25;
    p.snap_sketch = true;
    widget.set_params(p);
    const ViewerParams q = widget.params();
    QCOMPARE(q.cone_radius, 1.25);
    QCOMPARE(params_from_map(params_to_map(p)).cone_radius, 1.25);
    QVERIFY(q.snap_sketch);  // the dock keeps it (a dock edit would otherwise reset it)
    QVERIFY(params_from_map(params_to_map(p)).snap_sketch);
    ViewerParams unsnapped = p;
    unsnapped.snap_sketch = false;
    QVERIFY(!unsnapped.computation_differs(p));  // a sketch option: no new descriptors
    ViewerParams no_cone = p;
    no_cone.cone_radius = 0.0;
    QVERIFY(no_cone.computation_differs(p));  // new descriptors, not a restyle
    QCOMPARE(q.samples, 37);
    QCOMPARE(q.sampling_exponent, 2.0);
    QCOMPARE(q.method, Method::fmm);
    QCOMPARE(q.colormap, render::Colormap::turbo);
    QVERIFY(!q.show_isolines);
    QVERIFY(!q.computation_differs(p));
  }

  void the_cone_model_reaches_the_signature_and_the_descriptors() {
    QTemporaryDir cache;
    Session session;
    session.set_cache_dir(cache.path().toStdString());
    ViewerParams p;
    p.samples = 40;
    p.cone_radius = 2.0;
    session.set_params(p);
    QCOMPARE(session.load_files({kMeshes + "/spot.obj"}), 1);
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    const int v = 700;
    const Mesh& spot = *session.state().shapes[0].mesh;
    const SurfacePoint at = vertex_point(spot, v);
    QSignalSpy errors(&session, &Session::error);
    session.pick(0, at.face, at.bary, v);
    session.wait_for_source();
    QVERIFY2(errors.isEmpty(),
             errors.isEmpty() ? "" : qPrintable(errors.front().front().toString()));
    QVERIFY(session.state().source && session.state().source->vertex == v);
    const Signature& s = session.state().source->signature;
    const double theta = source_cone_angle(spot, Source::vertex(v));
    const double limit = 2.0 * spot.mean_edge_length();
    QVERIFY(s.radii[0] < limit);
    for (Eigen::Index i = 0; i < s.radii.size() && s.radii[i] < limit; ++i)
      QVERIFY2(std::abs(s.lengths[i] - theta * s.radii[i]) <= 1e-12 * theta * s.radii[i],
               qPrintable(QString("%1 %2 %3 %4 %5 %6")
                              .arg(i)
                              .arg(s.lengths[i])
                              .arg(s.radii[i])
                              .arg(theta)
                              .arg(s.radii.size())
                              .arg(s.lengths.size())));
    // The descriptors were computed with the model too: the source's own row is at 0.
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    QCOMPARE(session.state().shapes[0].heatmap[v], 0.0);
  }

  void the_wheel_over_the_dock_scrolls_instead_of_editing() {
    // The dock as the window has it: the parameters in a scroll area shorter than they are.
    QScrollArea area;
    auto* widget = new ParametersWidget;
    area.setWidget(widget);
    area.setWidgetResizable(true);
    area.resize(300, 200);
    area.show();
    area.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&area));
    QSignalSpy changed(widget, &ParametersWidget::params_changed);
    QSpinBox* samples = nullptr;
    for (QSpinBox* s : widget->findChildren<QSpinBox*>())
      if (s->value() == ViewerParams{}.samples) samples = s;
    QVERIFY(samples);
    const int scrolled = area.verticalScrollBar()->value();
    // a wheel notch downwards with the pointer over samples n, which has not been clicked
    const QPoint at(samples->width() / 2, samples->height() / 2);
    const auto notch = [&](int delta) {
      QWheelEvent wheel(QPointF(at), QPointF(samples->mapToGlobal(at)), QPoint(), QPoint(0, delta),
                        Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
      QApplication::sendEvent(samples, &wheel);
      return wheel.isAccepted();
    };
    // Left unaccepted, the windowing system's wheel event goes on to the scroll area (Qt does
    // not propagate a synthesized one, so the scrolling itself is Qt's and not checked here).
    samples->clearFocus();  // activating the window focused the first box
    QVERIFY(!samples->hasFocus());
    QVERIFY(!notch(-120));
    QCOMPARE(samples->value(), ViewerParams{}.samples);
    QCOMPARE(area.verticalScrollBar()->value(), scrolled);
    QTest::qWait(300);  // past the debounce
    QCOMPARE(changed.count(), 0);
    // typed digits apply on Enter, not at each keystroke
    QTest::mouseClick(samples, Qt::LeftButton, {}, at);
    QVERIFY(samples->hasFocus());
    samples->selectAll();
    QTest::keyClicks(samples, "64");
    QTest::qWait(300);
    QCOMPARE(changed.count(), 0);
    QTest::keyClick(samples, Qt::Key_Return);
    QTRY_COMPARE(changed.count(), 1);
    QCOMPARE(widget->params().samples, 64);
    // focused, the wheel edits
    QVERIFY(notch(120));
    QCOMPARE(samples->value(), 65);
  }

  void unticking_automatic_range_starts_from_the_range_on_screen() {
    ParametersWidget widget;
    widget.set_current_range(0.0, 21.5);
    widget.findChild<QCheckBox*>("auto_range")->setChecked(false);
    QTRY_COMPARE(widget.params().range_max, 21.5f);
    QCOMPARE(widget.params().range_min, 0.0f);
  }

  void settings_persist() {
    QSettings().clear();
    ViewerParams p;
    p.samples = 64;
    p.colormap = render::Colormap::magma;
    p.show_isolines = false;
    {
      MainWindow window;
      window.session().set_params(p);
      window.session().set_layout(3, false);
      window.close();  // saves
    }
    MainWindow again;
    QCOMPARE(again.session().state().params.samples, 64);
    QCOMPARE(again.session().state().params.colormap, render::Colormap::magma);
    QVERIFY(!again.session().state().params.show_isolines);
    QCOMPARE(again.parameters().params().samples, 64);
    QCOMPARE(again.session().scene().columns, 3);
    QVERIFY(!again.session().scene().shared_camera);
    QSettings().clear();
  }

  void crest_line_layer_draws_the_ridges() {
    QTemporaryDir cache;
    Session session;
    session.set_cache_dir(cache.path().toStdString());
    session.add_mesh(elliptic_cylinder(), "ellipse");
    session.cancel_descriptors();
    QSignalSpy finished(&session, &Session::crest_lines_finished);
    ViewerParams p;
    p.show_crest_lines = true;
    session.set_params(p);  // returns at once: the lines are computed in the background
    wait_for_crest_lines(session);
    QCOMPARE(finished.count(), 1);
    const ViewerShape& s = session.state().shapes[0];
    QVERIFY(s.crest_lines);
    QCOMPARE(s.crest_lines->count(CrestType::ridge), 2);
    QCOMPARE(s.crest_lines->count(CrestType::valley), 0);
    QCOMPARE(s.crest_signatures.size(), std::size_t{2});
    QCOMPARE(s.view->curves().size(), std::size_t{2});
    for (const render::Curve& c : s.view->curves()) {
      QVERIFY(c.points.size() >= 2);
      QVERIFY(std::abs(std::abs(c.points.front().x()) - 2.0f) < 0.02f);  // on the major axis
      QCOMPARE(c.color, (render::Rgba{0.95f, 0.55f, 0.0f, 1.0f}));       // the ridge colour
    }
    // only valleys: none on this shape; hiding the layer draws nothing
    p.crest_types = 2;
    session.set_params(p);
    wait_for_crest_lines(session);
    QVERIFY(s.crest_lines && s.crest_lines->lines.empty());
    p.crest_types = 0;
    p.show_crest_lines = false;
    session.set_params(p);
    QVERIFY(s.view->curves().empty());
    QVERIFY(!session.crest_lines_busy());  // the lines are dropped, none computed while hidden
    // cancelling shows nothing partial
    p.show_crest_lines = true;
    session.set_params(p);
    QVERIFY(session.crest_lines_busy());
    session.cancel_crest_lines();
    QTRY_VERIFY_WITH_TIMEOUT(!session.crest_lines_busy(), 120000);
    QVERIFY(!s.crest_lines);
    QVERIFY(s.view->curves().empty());
  }

  void clicked_crest_line_matches_its_copy() {
    QTemporaryDir cache;
    Session session;
    session.set_cache_dir(cache.path().toStdString());
    ViewerParams p;
    p.samples = 32;
    p.show_crest_lines = true;
    session.set_params(p);
    QCOMPARE(session.load_files({kMeshes + "/spot.obj", kMeshes + "/spot.obj"}), 2);
    session.cancel_descriptors();
    wait_for_crest_lines(session);
    const AppState& st = session.state();
    const ViewerShape& a = st.shapes[0];
    const ViewerShape& b = st.shapes[1];
    QVERIFY(a.crest_lines && b.crest_lines);
    const std::size_t n = a.crest_lines->lines.size();
    QVERIFY2(n >= 3, "spot has several crest lines");
    QCOMPARE(b.crest_lines->lines.size(), n);
    // a click on a point of line k selects it (not the nearest vertex as a point source)
    const int k = static_cast<int>(n / 2);
    const CrestLine& line = a.crest_lines->lines[static_cast<std::size_t>(k)];
    const SurfacePoint at = line.points[line.points.size() / 2];
    QCOMPARE(session.crest_line_near(0, position(*a.mesh, at)), k);
    QSignalSpy messages(&session, &Session::message);
    session.pick(0, at.face, at.bary, 0);
    session.wait_for_source();
    QVERIFY(st.curve_query && st.curve_query->shape_id == a.id() && st.curve_query->line == k);
    QVERIFY(st.source && !st.source->vertex);  // the line is the source
    QCOMPARE(b.crest_distances.size(), static_cast<Eigen::Index>(n));
    QCOMPARE(b.crest_best, k);  // its copy on the identical shape is the best match
    QCOMPARE(b.crest_distances[k], 0.0);
    QVERIFY(a.crest_best >= 0 && a.crest_best != k);  // on its own shape: the best other line
    bool reported = false;
    for (const QList<QVariant>& m : messages)
      reported = reported || m.front().toString().contains("best curve matches");
    QVERIFY(reported);
    // every crest line is coloured red (near) to blue (far); the copy is pure red
    const std::vector<render::Curve>& curves = b.view->curves();
    QCOMPARE(curves.size(), n);
    QCOMPARE(curves[static_cast<std::size_t>(k)].color, (render::Rgba{1.0f, 0.0f, 0.0f, 1.0f}));
    bool some_blue = false;
    for (const render::Curve& c : curves) some_blue = some_blue || c.color[2] > 0.5f;
    QVERIFY(some_blue);
    QVERIFY(b.view->markers().size() >= 1);  // the best match is marked
    // a sketched (polyline) source is the query too: the same line as a sketch matches its copy
    QVERIFY(session.set_source(0, line.source(), "sketch"));
    session.wait_for_source();
    QVERIFY(st.curve_query && st.curve_query->line == -1);
    QCOMPARE(b.crest_best, k);
    QVERIFY(b.crest_distances[k] < 1e-9);
    // a finished sketch is matched against every crest line, the report in the status bar
    messages.clear();
    session.sketch_add(0, line.points.front().face, Eigen::Vector3d(0.2, 0.3, 0.5));
    session.sketch_add(0, line.points.back().face, Eigen::Vector3d(0.2, 0.3, 0.5));
    QVERIFY(session.sketch_finish());
    session.wait_for_source();
    QVERIFY(st.curve_query && st.curve_query->line == -1);
    QCOMPARE(b.crest_distances.size(), static_cast<Eigen::Index>(n));
    QVERIFY(b.crest_best >= 0);
    QVERIFY(messages.back().front().toString().contains("best curve matches"));
    // a point source ends the matching
    const SurfacePoint v = vertex_point(*a.mesh, 10);
    session.set_source(0, Source::point(v), "point");
    session.wait_for_source();
    QVERIFY(!st.curve_query);
    QCOMPARE(b.crest_distances.size(), Eigen::Index{0});
  }

  void crest_lines_menu_action_toggles_the_layer() {
    MainWindow window(false);
    QVERIFY(window.crest_action());
    window.crest_action()->setChecked(true);
    QVERIFY(window.session().state().params.show_crest_lines);
    QVERIFY(window.parameters().params().show_crest_lines);
    window.crest_action()->setChecked(false);
    QVERIFY(!window.session().state().params.show_crest_lines);
  }

  void a_mesh_with_unused_vertices_is_offered_the_repair() {
    // An octahedron and one vertex no face uses, like the Stanford bunny's 1,113: the solvers
    // refuse it ("vertex 6 is used by no face"), so it would never get a heatmap.
    QTemporaryDir dir;
    const QString path = dir.filePath("loose.off");
    {
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(
          "OFF\n7 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n5 5 5\n"
          "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n");
    }
    for (const bool repair : {true, false}) {
      MainWindow window(false);
      window.set_dialogs(false);
      window.set_repair_without_asking(repair);
      window.session().set_cache_dir(dir.filePath("cache").toStdString());
      QSignalSpy messages(&window.session(), &Session::message);
      QCOMPARE(window.open_files({path}), 1);
      const ViewerShape& s = window.session().state().shapes[0];
      QCOMPARE(s.mesh->n_vertices(), repair ? 6 : 7);
      bool said = false;
      for (const auto& m : messages) said = said || m[0].toString().contains("repaired");
      QCOMPARE(said, repair);
      QTRY_VERIFY_WITH_TIMEOUT(!window.session().descriptors_busy(), 30000);
      QCOMPARE(s.descriptor_status, repair ? DescriptorStatus::ready : DescriptorStatus::failed);
    }
  }

  void up_axis_menu_turns_every_shape() {
    MainWindow window(false);
    QCOMPARE(window.session().load_files({kMeshes + "/spot.obj"}), 1);
    render::ShapeView& spot = *window.session().state().shapes[0].view;
    QCOMPARE(spot.up, render::UpAxis::pos_y);  // guessed on load
    QAction* z = window.findChild<QAction*>("up_+z");
    QAction* automatic = window.findChild<QAction*>("up_automatic");
    QVERIFY(z && automatic && automatic->isChecked());
    z->trigger();
    QCOMPARE(spot.up, render::UpAxis::pos_z);
    QCOMPARE(window.session().up_axis(), std::optional(render::UpAxis::pos_z));
    window.session().add_mesh(procedural::icosphere(1.0, 1), "ball");  // new shapes follow it
    QCOMPARE(window.session().state().shapes[1].view->up, render::UpAxis::pos_z);
    automatic->trigger();
    QCOMPARE(spot.up, render::UpAxis::pos_y);
  }

  void soft_map_row_is_a_distribution_on_the_target() {
    QTemporaryDir cache;
    Session session;
    session.set_cache_dir(cache.path().toStdString());
    ViewerParams p;
    p.samples = 32;
    session.set_params(p);
    session.add_mesh(elliptic_cylinder(24, 12), "small");  // 312 vertices
    session.add_mesh(elliptic_cylinder(24, 12), "copy");
    session.add_mesh(elliptic_cylinder(), "large");  // 4,704 vertices: refused
    session.cancel_descriptors();
    QSignalSpy errors(&session, &Session::error);
    QVERIFY(!session.compute_soft_map(0, 2));
    QCOMPARE(errors.count(), 1);
    QVERIFY(errors.front().front().toString().contains("decimate"));
    QVERIFY(!session.state().soft_map && !session.soft_map_busy());
    QVERIFY(session.compute_soft_map(0, 1));
    const AppState& st = session.state();
    QVERIFY(session.soft_map_busy());  // in the background, nothing partial shown
    QVERIFY(st.soft_map && !st.soft_map->map);
    QTRY_VERIFY_WITH_TIMEOUT(!session.soft_map_busy(), 120000);
    QVERIFY(st.soft_map && st.soft_map->map);
    const int v = 100;
    const SurfacePoint at = vertex_point(*st.shapes[0].mesh, v);
    session.pick(0, at.face, at.bary, v);  // a click on the source shows its row
    QCOMPARE(st.soft_map->vertex, v);
    QVERIFY(!st.source);
    const ViewerShape& target = st.shapes[1];
    QVERIFY(target.view->has_scalar());
    const std::vector<float>& row = target.view->scalar();
    QCOMPARE(row.size(), static_cast<std::size_t>(target.mesh->n_vertices()));
    double sum = 0.0;
    for (const float x : row) {
      QVERIFY(x >= 0.0f);
      sum += x;
    }
    QVERIFY(std::abs(sum - 1.0) < 1e-4);
    QVERIFY(std::abs(st.soft_map->map->probabilities.row(v).sum() - 1.0) < 1e-9);
    QCOMPARE(st.scene.overlays.colorbar_label, std::string("soft map probability"));
    QVERIFY(!st.shapes[2].view->has_scalar() && !st.shapes[0].view->has_scalar());
    // a pick on another shape is an ordinary source again
    const SurfacePoint w = vertex_point(*st.shapes[1].mesh, 5);
    session.pick(1, w.face, w.bary, 5);
    session.wait_for_source();
    QVERIFY(st.source && st.source->vertex == 5);
    QCOMPARE(st.soft_map->vertex, -1);
    session.close_shape(1);
    QVERIFY(!st.soft_map);
  }

  void soft_map_menu_action_maps_the_selected_shape() {
    QTemporaryDir cache;
    MainWindow window(false);
    window.set_dialogs(false);
    window.session().set_cache_dir(cache.path().toStdString());
    window.session().add_mesh(elliptic_cylinder(24, 12), "small");
    window.session().cancel_descriptors();
    window.soft_map_action()->trigger();  // one shape: refused
    QVERIFY(window.last_error().contains("two shapes"));
    window.session().add_mesh(elliptic_cylinder(), "large");
    window.session().cancel_descriptors();
    window.shape_list().setCurrentRow(0);
    window.soft_map_action()->trigger();  // small → large: refused with the core's message
    QVERIFY(window.last_error().contains("decimate"));
    QVERIFY(!window.session().soft_map_busy());
    window.session().add_mesh(elliptic_cylinder(24, 12), "copy");
    window.session().cancel_descriptors();
    window.shape_list().setCurrentRow(2);
    window.soft_map_action()->trigger();  // copy → small (the next shape, wrapping)
    QVERIFY(window.session().soft_map_busy());
    const AppState& st = window.session().state();
    QVERIFY(st.soft_map && st.soft_map->source_id == st.shapes[2].id() &&
            st.soft_map->target_id == st.shapes[0].id());
    QTRY_VERIFY_WITH_TIMEOUT(!window.session().soft_map_busy(), 120000);
    QVERIFY(st.soft_map && st.soft_map->map);
  }

  void export_dialog_keeps_the_aspect_and_scales_the_overlays() {
    ExportDialog dialog(nullptr, "x.png", QSize(400, 300));
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    auto* width = dialog.findChild<QSpinBox*>("width");
    auto* height = dialog.findChild<QSpinBox*>("height");
    auto* keep = dialog.findChild<QCheckBox*>("keep_aspect");
    QVERIFY(width && height && keep && keep->isChecked());
    width->setFocus();
    width->selectAll();
    QTest::keyClicks(width, "800");  // typed: the height follows, 4:3
    QCOMPARE(height->value(), 600);
    QCOMPARE(dialog.options().scale, 2.0f);  // text, lines and markers twice the window's
    QTest::mouseClick(keep, Qt::LeftButton, {}, QPoint(4, keep->height() / 2));
    QVERIFY(!keep->isChecked());
    height->setFocus();
    height->selectAll();
    QTest::keyClicks(height, "150");
    QCOMPARE(width->value(), 800);           // unlocked: the width stays
    QCOMPARE(dialog.options().scale, 0.5f);  // the smaller ratio: text fits the shorter side
  }

  void plot_exports() {
    Signature sig;
    sig.radii = Eigen::VectorXd::LinSpaced(4, 0.25, 1.0);
    sig.lengths = Eigen::Vector4d(1.0, 2.0, 1.5, 0.0);
    sig.components = Eigen::Vector4i(1, 2, 2, 0);
    sig.dmax = 1.0;
    const auto series = app::signature_series(sig, "spot v:1", {0, 0, 1, 1});
    QCOMPARE(series.x.size(), std::size_t{4});
    QCOMPARE(series.events.size(), std::size_t{2});  // 1→2 and 2→0 components
    const std::string csv = app::plot_csv({series});
    QCOMPARE(std::count(csv.begin(), csv.end(), '\n'), 5L);
    QVERIFY(csv.rfind("series,index,radius,length,event\n", 0) == 0);
    QVERIFY(csv.find("spot v:1,1,0.5,2,1") != std::string::npos);
    app::PlotSvgOptions options;
    options.x_label = "radius";
    options.y_label = "length <l>";
    const std::string svg = app::plot_svg({series}, options);
    QVERIFY(svg.find("<svg") != std::string::npos);
    QVERIFY(svg.find("<polyline") != std::string::npos);
    QVERIFY(svg.find("length &lt;l&gt;") != std::string::npos);
    QVERIFY(svg.find("</svg>") != std::string::npos);
  }

  // Issue #31 item 3: the matches are the best D_GICS, spread apart, best first, and listed.
  void matches_are_the_best_spread_apart_and_listed() {
    ViewerParams p;
    p.best_matches = 5;
    CachedSession cached(p);
    Session& session = cached.session;
    QCOMPARE(session.load_files({kMeshes + "/spot.obj", kMeshes + "/bob.obj"}), 2);
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    cached.pick(0, 1000);
    const auto rows = session.matches();
    QCOMPARE(rows.size(), std::size_t{10});  // five on each shape
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const ViewerShape& s = session.state().shapes[rows[k].shape];
      QCOMPARE(rows[k].rank, static_cast<int>(k % 5) + 1);
      QCOMPARE(rows[k].distance, s.heatmap[rows[k].vertex]);
      if (rows[k].rank > 1) QVERIFY(rows[k].distance >= rows[k - 1].distance);
    }
    QCOMPARE(rows[0].vertex, 1000);  // the source matches itself, at D_GICS 0
    QCOMPARE(rows[0].distance, 0.0);
    for (std::size_t shape = 0; shape < 2; ++shape) {
      const ViewerShape& s = session.state().shapes[shape];
      const double apart = app::match_separation(*s.mesh);
      QVERIFY(apart > 0.0);
      for (std::size_t a = 0; a < s.matches.size(); ++a)
        for (std::size_t b = a + 1; b < s.matches.size(); ++b)
          QVERIFY((s.mesh->V().row(s.matches[a].vertex) - s.mesh->V().row(s.matches[b].vertex))
                      .norm() >= apart);
      // nothing better was skipped but a vertex too near a better match
      const double worst = s.matches.back().distance;
      for (Eigen::Index v = 0; v < s.heatmap.size(); ++v)
        if (s.heatmap[v] < worst) {
          bool near = false;
          for (const app::Match& m : s.matches)
            near = near || m.vertex == v ||
                   (s.mesh->V().row(m.vertex) - s.mesh->V().row(v)).norm() < apart;
          QVERIFY2(near, qPrintable(QString("vertex %1 skipped").arg(v)));
        }
      // the markers: tagged with the ranks, the best one larger
      std::vector<const render::Marker*> tagged;
      for (const render::Marker& m : s.view->markers())
        if (!m.label.empty()) tagged.push_back(&m);
      QCOMPARE(tagged.size(), std::size_t{5});
      QCOMPARE(tagged[0]->label, std::string("1"));
      for (std::size_t k = 1; k < tagged.size(); ++k)
        QVERIFY(tagged[0]->size_px > tagged[k]->size_px);
    }
    // turning to a match: the camera then looks against the match's normal (as drawn)
    const Session::MatchRow far = rows[7];
    session.turn_to_vertex(far.shape, far.vertex);
    const render::ShapeView& view = *session.state().shapes[far.shape].view;
    const Eigen::Vector3f n =
        render::up_rotation(view.up) * view.normals().row(far.vertex).transpose();
    const render::Camera c = session.scene().camera_for(far.shape);
    const glm::vec3 to_eye = glm::normalize(c.eye() - c.target());
    QVERIFY(glm::dot(to_eye, glm::vec3(n.x(), n.y(), n.z())) > 0.5f);
  }

  // Found by the monkey test: going back to an n whose descriptors are in memory put up
  // "heatmap of spot: the source signature has 100 samples, the target descriptors 32" until
  // the source was recomputed for the new n. Now there is no map meanwhile, and no error.
  void changing_n_back_reports_no_mismatch_while_the_source_catches_up() {
    ViewerParams p;
    p.samples = 32;
    CachedSession cached(p);
    Session& session = cached.session;
    QSignalSpy errors(&session, &Session::error);
    QCOMPARE(session.load_files({kMeshes + "/spot.obj"}), 1);
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    p.samples = 100;
    session.set_params(p);
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    cached.pick(0, 7);
    p.samples = 32;  // its descriptors come back from memory at once
    session.set_params(p);
    session.wait_for_source();
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    QCOMPARE(errors.count(), 0);
    QCOMPARE(session.state().source->signature.lengths.size(), Eigen::Index{32});
    QCOMPARE(session.state().shapes[0].heatmap[7], 0.0);  // the map for the new n is there
  }

  // Issue #31 item 5: declining exact goes back to heat, whose heatmaps return at once.
  void declining_exact_returns_to_the_previous_method_and_its_heatmaps() {
    CachedSession cached;
    Session& session = cached.session;
    QCOMPARE(session.load_files({kMeshes + "/spot.obj"}), 1);
    QTRY_VERIFY_WITH_TIMEOUT(!session.descriptors_busy(), 120000);
    const Mesh& spot = *session.state().shapes[0].mesh;
    cached.pick(0, 10);
    const Eigen::VectorXd heat = session.state().shapes[0].heatmap;
    QCOMPARE(heat.size(), Eigen::Index{spot.n_vertices()});
    ViewerParams p = session.state().params;
    p.method = Method::exact;
    session.set_params(p);
    QCOMPARE(session.state().shapes[0].descriptor_status, DescriptorStatus::awaiting);
    session.decline_exact_descriptors();
    session.wait_for_source();
    QCOMPARE(session.state().params.method, Method::heat);
    QTRY_VERIFY_WITH_TIMEOUT(session.state().shapes[0].heatmap.size() == heat.size(), 30000);
    QVERIFY((session.state().shapes[0].heatmap - heat).cwiseAbs().maxCoeff() < 1e-12);
  }

  // Issue #31 item 4: pins of shapes of different scales are each drawn over their d_max,
  // and the plot's texts are never cut at the widths the dock takes in a 1024+ window.
  void plot_normalizes_pins_of_other_scales_and_clips_no_text() {
    CachedSession cached;
    Session& session = cached.session;
    QCOMPARE(session.load_files({kMeshes + "/spot.obj"}), 1);
    Mesh big = *session.state().shapes[0].mesh;
    big = make_mesh(big.V() * 10.0, big.F());  // ten times spot
    session.add_mesh(std::move(big), "spot x10");
    cached.pick(0, 1000);
    QVERIFY(!session.plot_normalized());
    session.pin_source();
    cached.pick(1, 1000);
    QVERIFY(session.plot_normalized());  // d_max ten times apart
    const auto plotted = session.plotted();
    QCOMPARE(plotted.size(), std::size_t{2});
    // the same vertex of the same shape at ten times the size: one curve over d_max
    for (Eigen::Index i = 0; i < plotted[0].signature.radii.size(); ++i) {
      QVERIFY(std::abs(plotted[0].signature.radii[i] - plotted[1].signature.radii[i]) < 1e-9);
      QVERIFY(std::abs(plotted[0].signature.lengths[i] - plotted[1].signature.lengths[i]) < 1e-6);
    }
    QVERIFY(QString::fromStdString(session.scene().overlays.plot_x_label).contains("d_max"));
    // the dock's plot: long names, every width from the narrowest dock up
    PlotWidget plot;
    std::vector<render::PlotSeries> series;
    for (const PlottedSignature& s : plotted)
      series.push_back(app::signature_series(s.signature, s.label + " with a long name", s.color));
    plot.set_series(series, "geodesic radius r / d_max", "isocontour length / d_max");
    for (const int width : {240, 320, 480, 800}) {
      plot.resize(width, 220);
      const PlotWidget::Layout L = plot.layout();
      const QRectF widget(0, 0, width, 220);
      const QFontMetricsF fm(plot.font());
      QCOMPARE(L.legend.size(), series.size());
      for (std::size_t k = 0; k < L.legend.size(); ++k) {
        QVERIFY2(widget.contains(L.legend[k]), qPrintable(QString("legend at %1").arg(width)));
        // whole unless one name alone is wider than the widget
        const QString name = QString::fromStdString(series[k].name);
        if (fm.horizontalAdvance(name) + 40.0 < width) QCOMPARE(L.legend_texts[k], name);
      }
      for (const QRectF& r : {L.x_label, L.y_label})
        QVERIFY2(widget.contains(r), qPrintable(QString("label at %1").arg(width)));
      QCOMPARE(L.x_text, QString("geodesic radius r / d_max"));
      QCOMPARE(L.y_text, QString("isocontour length / d_max"));
      QVERIFY(widget.contains(L.plot) && L.plot.height() > 40.0);
      for (const QRectF& r : L.legend) QVERIFY(!r.intersects(L.plot));
    }
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("gics-tests");  // never the user's own settings
  QCoreApplication::setApplicationName("viewer_widgets_test");
  ViewerWidgetsTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "viewer_widgets_test.moc"
