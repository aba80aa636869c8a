// SPDX-License-Identifier: MIT
// The main window's tools, in the Source menu and the Tools toolbar: sketch mode (S), snap the
// sketch to geodesics (G), measure mode (M) and Clear measurements. Sketch and measure mode
// exclude each other: a plain click does one thing.
#include "main_window.h"

#include "parameters_dock.h"
#include "viewport.h"

#include <QAction>
#include <QActionGroup>
#include <QMenu>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QToolBar>

namespace gics::viewer {

void MainWindow::build_tools(QMenu* source, QAction* sketch) {
  snap_sketch_action_ = source->addAction("Snap sketch to &geodesics");
  snap_sketch_action_->setObjectName("snap_sketch_action");
  snap_sketch_action_->setCheckable(true);
  snap_sketch_action_->setShortcut(QKeySequence(Qt::Key_G));
  snap_sketch_action_->setToolTip(
      "Join the sketch's points by exact geodesics instead of shortest edge paths (G)");
  connect(snap_sketch_action_, &QAction::toggled, this, [this](bool on) {
    ViewerParams p = session_.state().params;
    if (p.snap_sketch == on) return;
    p.snap_sketch = on;
    session_.set_params(p);
    parameters_->set_params(p);
    statusBar()->showMessage(on ? "sketch: points joined by exact geodesics"
                                : "sketch: points joined by shortest edge paths",
                             5000);
  });
  connect(&session_, &Session::changed, this, [this] {
    const QSignalBlocker block(snap_sketch_action_);
    snap_sketch_action_->setChecked(session_.state().params.snap_sketch);
  });

  measure_action_ = source->addAction("&Measure geodesics (click A, then B)");
  measure_action_->setObjectName("measure_mode");
  measure_action_->setCheckable(true);
  measure_action_->setShortcut(QKeySequence(Qt::Key_M));
  measure_action_->setToolTip(
      "Measure mode (M): click A, then B on the same shape: the exact geodesic between them, its "
      "length, the straight-line distance and their ratio");
  connect(measure_action_, &QAction::toggled, this, [this, sketch](bool on) {
    viewport_->set_measure_mode(on);
    update_mode_indicator();
    if (!on) session_.measure_cancel();
    if (on || !sketch->isChecked())  // else sketch mode took over and says so
      statusBar()->showMessage(
          on ? "measure mode: click A, then B on the same shape (Esc drops A)" : "measure mode off",
          5000);
  });
  QAction* clear =
      source->addAction("C&lear measurements", this, [this] { session_.clear_measurements(); });
  clear->setObjectName("clear_measurements");

  auto* modes = new QActionGroup(this);  // at most one of the two click modes
  modes->setExclusionPolicy(QActionGroup::ExclusionPolicy::ExclusiveOptional);
  modes->addAction(sketch);
  modes->addAction(measure_action_);

  QToolBar* tools = addToolBar("Tools");
  tools->setObjectName("tools_toolbar");
  tools->setMovable(false);
  tools->setToolButtonStyle(Qt::ToolButtonTextOnly);
  sketch->setIconText("Sketch");
  snap_sketch_action_->setIconText("Snap to geodesics");
  measure_action_->setIconText("Measure");
  clear->setIconText("Clear measurements");
  tools->addActions({measure_action_, clear});
  tools->addSeparator();
  tools->addActions({sketch, snap_sketch_action_});
}

}  // namespace gics::viewer
