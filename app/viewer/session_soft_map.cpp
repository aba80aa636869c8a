// SPDX-License-Identifier: MIT
// The Session's soft-map job: the GICS compatibility and the entropic transport of one shape
// onto another in the background, then a clicked vertex's row as the target's heatmap.
#include "session.h"

#include "session_jobs.h"

#include <QtConcurrent/QtConcurrentRun>

namespace gics::viewer {

bool Session::soft_map_busy() const {
  return soft_map_job_ != nullptr;
}

void Session::cancel_soft_map() {
  if (soft_map_job_) soft_map_job_->cancel->store(true);
}

void Session::clear_soft_map() {
  cancel_soft_map();
  state_.soft_map.reset();
  refresh_scene();
  emit changed();
}

bool Session::compute_soft_map(std::size_t source, std::size_t target) {
  if (source >= state_.shapes.size() || target >= state_.shapes.size() || source == target) {
    emit error("a soft map needs two shapes: a source and a target");
    return false;
  }
  const ViewerShape& a = state_.shapes[source];
  const ViewerShape& b = state_.shapes[target];
  const SoftMapOptions defaults;
  try {
    check_soft_map_size(*a.mesh, *b.mesh, defaults.max_vertices);
  } catch (const std::exception& e) {
    emit error(QString("soft map %1 → %2: %3")
                   .arg(QString::fromStdString(a.name()), QString::fromStdString(b.name()),
                        QString::fromStdString(e.what())));
    return false;
  }
  if (soft_map_job_) {
    soft_map_job_->cancel->store(true);
    soft_map_job_->watcher.disconnect();
    soft_map_job_->watcher.waitForFinished();
    soft_map_job_.reset();
  }
  state_.soft_map = SoftMapState{a.id(), b.id(), nullptr, -1};
  soft_map_job_ = std::make_unique<SoftMapJob>();
  auto cancel = soft_map_job_->cancel;
  CompatibilityOptions compat;
  compat.signature = state_.params.signature_options();
  compat.signature.components = false;
  compat.method = state_.params.method;
  auto progress = soft_map_job_->progress;
  compat.progress = [cancel, progress](double f) {
    progress->store(0.5 * f);
    return !cancel->load();
  };
  SoftMapOptions options;
  options.progress = [cancel, progress](double f) {
    progress->store(0.5 + 0.5 * f);
    return !cancel->load();
  };
  soft_map_job_->timer.setInterval(500);
  connect(&soft_map_job_->timer, &QTimer::timeout, this,
          [this, progress, names = QString::fromStdString(a.name() + " → " + b.name())] {
            emit message(QString("computing the soft map %1: %2%")
                             .arg(names)
                             .arg(static_cast<int>(100.0 * progress->load())));
          });
  soft_map_job_->timer.start();
  connect(&soft_map_job_->watcher, &QFutureWatcher<SoftMapJobResult>::finished, this,
          &Session::soft_map_job_finished);
  soft_map_job_->watcher.setFuture(
      QtConcurrent::run([ma = a.mesh, mb = b.mesh, compat, options, cancel]() -> SoftMapJobResult {
        SoftMapJobResult result;
        QElapsedTimer timer;
        timer.start();
        try {
          const Eigen::MatrixXd c = compatibility_matrix(*ma, *mb, compat);
          result.map = std::make_shared<const SoftMap>(soft_map(*ma, *mb, c, options));
          if (cancel->load()) result = SoftMapJobResult{nullptr, "", true};
        } catch (const Cancelled&) {
          result.cancelled = true;
        } catch (const std::exception& e) {
          result.error = e.what();
        }
        result.seconds = static_cast<double>(timer.nsecsElapsed()) * 1e-9;
        return result;
      }));
  emit message(QString("computing the soft map %1 → %2…")
                   .arg(QString::fromStdString(a.name()), QString::fromStdString(b.name())));
  refresh_scene();
  emit changed();
  return true;
}

void Session::soft_map_job_finished() {
  std::unique_ptr<SoftMapJob> job = std::move(soft_map_job_);
  const SoftMapJobResult result = job->watcher.result();
  job.reset();
  if (!state_.soft_map) {
  } else if (result.map) {
    state_.soft_map->map = result.map;
    emit message(QString("soft map ready (%1 iterations, %2 s): click a vertex of the source")
                     .arg(result.map->iterations)
                     .arg(result.seconds, 0, 'f', 1));
  } else {
    state_.soft_map.reset();
    if (result.cancelled)
      emit message("soft map cancelled");
    else
      emit error(QString::fromStdString("soft map: " + result.error));
  }
  refresh_scene();
  emit changed();
  emit soft_map_finished();
}

void Session::show_soft_map_row(int v) {
  if (!state_.soft_map || !state_.soft_map->map) return;
  if (v < 0 || v >= state_.soft_map->map->probabilities.rows()) return;
  state_.source.reset();  // the row is what the target shows
  state_.curve_query.reset();
  for (ViewerShape& s : state_.shapes) {
    s.heatmap.resize(0);
    s.crest_distances.resize(0);
    s.crest_best = -1;
  }
  state_.soft_map->vertex = v;
  const Eigen::VectorXd row = state_.soft_map->map->probabilities.row(v).transpose();
  emit message(QString("soft map of vertex %1: max probability %2 at target vertex %3")
                   .arg(v)
                   .arg(row.maxCoeff(), 0, 'g', 4)
                   .arg([&] {
                     Eigen::Index i = 0;
                     row.maxCoeff(&i);
                     return static_cast<int>(i);
                   }()));
  refresh_scene();
  emit changed();
}

}  // namespace gics::viewer
