// SPDX-License-Identifier: MIT
// The monkey test (issue #31 item 8; label slow): random real events against the window for
// GICS_MONKEY_SECONDS (default 600) — clicks, drags, the wheel, keys and shortcuts, menu
// actions, resizes, parameter edits, the hostile corpus's files and good meshes opened —
// with no crash, no sanitizer report (run it in a GICS_SANITIZE build with the viewer) and no
// step that holds the event loop more than 2 s (6 s under AddressSanitizer). The seed is
// printed first; GICS_MONKEY_SEED=N replays a run.
#include "main_window.h"
#include "session.h"
#include "viewport.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QMenu>
#include <QMenuBar>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include <chrono>
#include <cstdlib>
#include <random>

using namespace gics;
using namespace gics::viewer;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr qint64 kHangMs = 6000;
#else
constexpr qint64 kHangMs = 2000;
#endif

const QString kMeshes = QStringLiteral(GICS_RESOURCES "/meshes");
const QString kHostile = QStringLiteral(GICS_SOURCE_DIR "/tests/data/hostile");

long long env_number(const char* name, long long fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoll(v) : fallback;
}

}  // namespace

class ViewerMonkeyTest : public QObject {
  Q_OBJECT

  std::unique_ptr<MainWindow> window_;
  QTemporaryDir dir_;
  std::mt19937_64 rng_;
  QStringList files_;               // the hostile corpus and good meshes
  std::vector<QAction*> actions_;   // every menu action that opens no modal dialog
  std::vector<std::string> trail_;  // the last steps, for the failure message

  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  QPoint somewhere() {
    Viewport& v = window_->viewport();
    return {pick(std::max(1, v.width())), pick(std::max(1, v.height()))};
  }

  void collect(QMenu* menu) {
    for (QAction* a : menu->actions()) {
      if (a->menu()) {
        collect(a->menu());
        continue;
      }
      const QString text = a->text();
      // dialogs wait for a person: those that open one ("…"), help, and quitting are left out
      if (a->isSeparator() || text.contains(QChar(0x2026)) || text.contains("...") ||
          text.contains("Quit") || text.contains("Keyboard") || text.contains("About"))
        continue;
      actions_.push_back(a);
    }
  }

  // One random event, as a person makes it.
  std::string step() {
    Viewport& v = window_->viewport();
    switch (pick(12)) {
      case 0:
      case 1: {
        const QPoint at = somewhere();
        QTest::mouseClick(&v, Qt::LeftButton, pick(4) == 0 ? Qt::ShiftModifier : Qt::NoModifier,
                          at);
        return "click";
      }
      case 2: {
        const QPoint a = somewhere();
        const Qt::MouseButton b = pick(2) == 0 ? Qt::LeftButton : Qt::RightButton;
        QTest::mousePress(&v, b, {}, a);
        for (int k = 1; k <= 4; ++k) QTest::mouseMove(&v, a + QPoint(12 * k, 5 * k));
        QTest::mouseRelease(&v, b, {}, a + QPoint(48, 20));
        return "drag";
      }
      case 3: {
        const QPoint at = somewhere();
        QWheelEvent e(QPointF(at), v.mapToGlobal(QPointF(at)), QPoint(),
                      QPoint(0, pick(2) == 0 ? 120 : -120), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
        QApplication::sendEvent(&v, &e);
        return "wheel";
      }
      case 4:
      case 5: {
        static const std::pair<int, Qt::KeyboardModifiers> keys[] = {
            {Qt::Key_F, Qt::NoModifier},      {Qt::Key_N, Qt::NoModifier},
            {Qt::Key_N, Qt::ShiftModifier},   {Qt::Key_M, Qt::NoModifier},
            {Qt::Key_S, Qt::NoModifier},      {Qt::Key_G, Qt::NoModifier},
            {Qt::Key_P, Qt::NoModifier},      {Qt::Key_Escape, Qt::NoModifier},
            {Qt::Key_Return, Qt::NoModifier}, {Qt::Key_Backspace, Qt::NoModifier},
            {Qt::Key_Z, Qt::ControlModifier}, {Qt::Key_W, Qt::ControlModifier}};
        const auto& [key, mods] = keys[pick(static_cast<int>(std::size(keys)))];
        QTest::keyClick(pick(2) == 0 ? static_cast<QWidget*>(window_.get()) : &v,
                        static_cast<Qt::Key>(key), mods);
        return "key " + QKeySequence(key | mods).toString().toStdString();
      }
      case 6:
      case 7: {
        QAction* a = actions_[static_cast<std::size_t>(pick(static_cast<int>(actions_.size())))];
        if (!a->isEnabled()) return "disabled action";
        a->trigger();
        return "action " + a->text().toStdString();
      }
      case 8: {
        const QString f = files_[pick(static_cast<int>(files_.size()))];
        if (window_->session().state().shapes.size() < 6) window_->open_files({f});
        return "open " + f.toStdString();
      }
      case 9: {
        window_->resize(900 + pick(700), 600 + pick(500));
        return "resize";
      }
      case 10: {
        ViewerParams p = window_->session().state().params;
        p.samples = 16 + 16 * pick(4);
        p.method = pick(3) == 0 ? Method::fmm : Method::heat;
        p.best_matches = pick(8);
        p.show_plot_overlay = pick(2) == 0;
        window_->session().set_params(p);
        return "parameters";
      }
      default: {
        if (window_->session().state().shapes.empty()) window_->open_files({kMeshes + "/spot.obj"});
        return "keep a shape";
      }
    }
  }

 private slots:
  void random_events_crash_nothing_and_never_hold_the_loop() {
    const long long seconds = env_number("GICS_MONKEY_SECONDS", 600);
    const auto seed = static_cast<std::uint64_t>(env_number(
        "GICS_MONKEY_SEED",
        static_cast<long long>(std::chrono::steady_clock::now().time_since_epoch().count() %
                               1000000)));
    rng_.seed(seed);
    qInfo("monkey seed %llu for %lld s (GICS_MONKEY_SEED=%llu replays it)",
          static_cast<unsigned long long>(seed), seconds, static_cast<unsigned long long>(seed));
    window_ = std::make_unique<MainWindow>(false);
    window_->set_dialogs(false);
    window_->set_repair_without_asking(true);
    window_->set_quick_save_dir(dir_.path());
    window_->session().set_cache_dir(dir_.filePath("cache").toStdString());
    window_->resize(1280, 800);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    QTRY_VERIFY(window_->viewport().ready());
    QCOMPARE(window_->open_files({kMeshes + "/spot.obj", kMeshes + "/bob.obj"}), 2);
    window_->activateWindow();
    for (const QMenu* menu : window_->menuBar()->findChildren<QMenu*>(Qt::FindDirectChildrenOnly))
      collect(const_cast<QMenu*>(menu));
    QVERIFY(!actions_.empty());
    for (const QString& kind : QDir(kHostile).entryList(QDir::Dirs | QDir::NoDotAndDotDot))
      for (const QString& f : QDir(kHostile + "/" + kind).entryList(QDir::Files))
        files_ << kHostile + "/" + kind + "/" + f;
    files_ << kMeshes + "/spot.obj" << kMeshes + "/bob.obj";
    QElapsedTimer total;
    total.start();
    long long steps = 0;
    qint64 slowest = 0;
    while (total.elapsed() < seconds * 1000) {
      QElapsedTimer t;
      t.start();
      const std::string what = step();
      QApplication::processEvents();
      const qint64 ms = t.elapsed();
      slowest = std::max(slowest, ms);
      trail_.push_back(what);
      if (trail_.size() > 12) trail_.erase(trail_.begin());
      if (ms > kHangMs) {
        std::string last;
        for (const std::string& s : trail_) last += s + "; ";
        QFAIL(qPrintable(QString("seed %1, step %2 (%3) held the event loop %4 ms; last steps: %5")
                             .arg(seed)
                             .arg(steps)
                             .arg(QString::fromStdString(what))
                             .arg(ms)
                             .arg(QString::fromStdString(last))));
      }
      ++steps;
      QTest::qWait(pick(40));
    }
    qInfo("monkey: %lld steps in %lld s, the slowest %lld ms, %d errors reported (seed %llu)",
          steps, static_cast<long long>(total.elapsed() / 1000), static_cast<long long>(slowest),
          window_->error_count(), static_cast<unsigned long long>(seed));
    window_.reset();
  }
};

QTEST_MAIN(ViewerMonkeyTest)
#include "viewer_monkey_test.moc"
