// SPDX-License-Identifier: MIT
// gics-viewer MESH... [--pick SHAPE:S] [--screenshot FILE.png [--size WxH]] [--quit]
// With no meshes it restores the autosaved session of a run that did not quit cleanly, else it
// opens the bundled examples (spot and bob).
#include "main_window.h"
#include "parameters_dock.h"
#include "viewport.h"

#include "gics/core/signature/sampled_map.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QRegularExpression>

#include <cstdio>
#include <memory>

#ifndef GICS_VIEWER_RESOURCES
#define GICS_VIEWER_RESOURCES ""
#endif

namespace {

// The bundled meshes: beside the executable when installed, else the source tree's resources/.
QStringList example_meshes() {
  for (const QString& dir : {QCoreApplication::applicationDirPath() + "/../share/gics/meshes",
                             QString(GICS_VIEWER_RESOURCES) + "/meshes"}) {
    const QString spot = dir + "/spot.obj", bob = dir + "/bob.obj";
    if (QFileInfo::exists(spot) && QFileInfo::exists(bob)) return {spot, bob};
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  // gics::render needs an OpenGL 3.3 core context; ask before the application exists.
  gics::viewer::Viewport::request_gl_format();

  // --help and --version print and exit: they need no display, so no QApplication (whose
  // platform plugin would abort without one), wherever they stand on the command line.
  bool info_only = false;
  for (int i = 1; i < argc; ++i)
    for (const char* flag : {"-h", "--help", "--help-all", "-v", "--version"})
      info_only = info_only || QString(argv[i]) == flag;
  // Without a display Qt would abort; say what to do instead (`gics render` needs none).
  if (!info_only && qEnvironmentVariableIsEmpty("DISPLAY") &&
      qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") &&
      qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
    std::fprintf(
        stderr,
        "gics-viewer: no display (DISPLAY and WAYLAND_DISPLAY are unset); run it under "
        "xvfb-run for screenshots, or render the scene with `gics render MESH... -o FILE.png`\n");
    return 1;
  }
  const std::unique_ptr<QCoreApplication> app = info_only
                                                    ? std::make_unique<QCoreApplication>(argc, argv)
                                                    : std::make_unique<QApplication>(argc, argv);
  QCoreApplication::setOrganizationName("gics");
  QCoreApplication::setApplicationName("gics-viewer");
  QCoreApplication::setApplicationVersion(GICS_VERSION);

  QCommandLineParser parser;
  parser.setApplicationDescription(
      "GICS Studio viewer: click a shape to see its geodesic isocontours, signature and the "
      "descriptor-distance heatmap on every shape. With no MESH, opens the bundled examples.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("MESH", "mesh files (OBJ, OFF, PLY, STL)", "[MESH...]");
  QCommandLineOption pick("pick",
                          "pick a source once descriptors are ready: SHAPE:S with SHAPE "
                          "an index or name and S as in `gics` (v:123, f:7:0.2,0.3, poly:FILE)",
                          "SHAPE:S");
  QCommandLineOption screenshot("screenshot", "write a PNG of the window's scene", "FILE.png");
  QCommandLineOption size("size", "screenshot size", "WxH");
  QCommandLineOption window_shot(
      "window-screenshot", "write a PNG of the whole window (docks, plot, status bar)", "FILE.png");
  QCommandLineOption plot("plot-overlay",
                          "draw the signature plot in the viewport (and screenshots)");
  QCommandLineOption crest("crest-lines", "show the crest-line layer (View → Crest lines)");
  QCommandLineOption match_curve("match-curve",
                                 "with --crest-lines: crest line LINE of SHAPE as the curve query",
                                 "SHAPE:LINE");
  QCommandLineOption soft_map(
      "soft-map", "compute the soft map of shape SOURCE onto TARGET, then show vertex V's row",
      "SOURCE:TARGET:V");
  QCommandLineOption log("log",
                         "print status messages to stderr with the seconds since start, and the "
                         "frame times when the script ends");
  QCommandLineOption pin("pin", "with --pick: pin the picked source's signature (P)");
  QCommandLineOption quit("quit",
                          "quit when the scripted steps are done (exit 1 on any error); such "
                          "runs neither ask nor autosave");
  static_assert(gics::kSampledMapFrom == 20'000 && gics::kSampledMapSamples == 2'000,
                "update the --map-samples help text");
  QCommandLineOption map_samples(
      "map-samples",
      "heatmaps from the descriptors of N farthest-point samples (interpolated, then refined "
      "around the best match): auto (2000 on shapes of 20000 vertices or more), all, or N",
      "N", "auto");
  parser.addOptions({pick, screenshot, size, window_shot, plot, crest, match_curve, soft_map,
                     map_samples, log, pin, quit});
  parser.process(*app);

  gics::viewer::Script script;
  script.pick = parser.value(pick);
  script.screenshot = parser.value(screenshot);
  script.window_shot = parser.value(window_shot);
  script.match_curve = parser.value(match_curve);
  script.soft_map = parser.value(soft_map);
  script.pin = parser.isSet(pin);
  script.quit = parser.isSet(quit);
  if (parser.isSet(size)) {
    const auto m = QRegularExpression("^(\\d+)[xX](\\d+)$").match(parser.value(size));
    if (!m.hasMatch() || m.captured(1).toInt() <= 0 || m.captured(2).toInt() <= 0) {
      std::fprintf(stderr, "gics-viewer: --size %s: expected WxH, e.g. 1280x720\n",
                   parser.value(size).toLocal8Bit().constData());
      return 2;
    }
    script.width = m.captured(1).toInt();
    script.height = m.captured(2).toInt();
  }

  int samples = -1;  // auto
  if (const QString m = parser.value(map_samples); m == "all") {
    samples = 0;
  } else if (m != "auto") {
    bool ok = false;
    samples = m.toInt(&ok);
    if (!ok || samples < 1) {
      std::fprintf(stderr, "gics-viewer: --map-samples %s: expected auto, all or a count >= 1\n",
                   m.toLocal8Bit().constData());
      return 2;
    }
  }

  const QStringList meshes = parser.positionalArguments();

  gics::viewer::MainWindow window;
  const bool scripted = script.quit || !script.screenshot.isEmpty() ||
                        !script.window_shot.isEmpty() || !script.pick.isEmpty() ||
                        !script.match_curve.isEmpty() || !script.soft_map.isEmpty();
  window.session().set_map_samples(samples);
  window.set_log(parser.isSet(log));
  if (script.quit) window.set_dialogs(false);
  if (parser.isSet(plot) || parser.isSet(crest) || parser.isSet(match_curve)) {
    gics::viewer::ViewerParams p = window.session().state().params;
    p.show_plot_overlay = p.show_plot_overlay || parser.isSet(plot);
    p.show_crest_lines = parser.isSet(crest) || parser.isSet(match_curve);
    window.session().set_params(p);
    window.parameters().set_params(p);
  }
  window.show();
  // A session autosaved by a run that did not quit cleanly (a crash, a kill) comes back when no
  // meshes are named; else the named meshes, or the bundled examples.
  const QString autosave = gics::viewer::MainWindow::default_autosave_path();
  const bool restored =
      meshes.isEmpty() && QFileInfo::exists(autosave) && window.restore_autosave(autosave);
  if (!restored) {
    window.open_files(meshes.isEmpty() ? example_meshes() : meshes);
    window.mark_saved();  // what the command line opened is not work to lose
  }
  if (!script.quit) window.set_autosave(autosave);  // scripted runs leave no autosave behind
  if (scripted) window.run_script(script);
  return app->exec();
}
