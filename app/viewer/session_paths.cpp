// SPDX-License-Identifier: MIT
// The Session's geodesic paths: measure mode's measurements and the segments of a sketch snapped
// to geodesics. Each is an exact solve from its first point (ExactSolver::solve_field) and the
// path traced back from its second (exact_path), computed off the UI thread, one at a time in
// the order asked; cancelled when what asked for it goes (undo, Clear measurements, an undone
// sketch point, a closed shape), within a poll of the solve (~1 ms).
#include "session.h"

#include "session_jobs.h"
#include "sketch.h"

#include <QElapsedTimer>
#include <QFileInfo>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>

namespace gics::viewer {
namespace {

bool same(const SurfacePoint& p, const SurfacePoint& q) {
  return p.face == q.face && p.bary == q.bary;
}

// Six significant digits: what the readout and the labels show of a length.
QString length_text(double x) {
  return QString::number(x, 'g', 6);
}

// An exact solve from `from` and its path to `to`; builds the shape's exact solver first when it
// has none (its face layouts: milliseconds, but not on the UI thread).
PathJobResult compute_path(const std::shared_ptr<const Mesh>& mesh,
                           std::shared_ptr<const ExactSolver> solver, const SurfacePoint& from,
                           const SurfacePoint& to, const std::atomic<bool>& cancel) {
  PathJobResult result;
  QElapsedTimer timer;
  timer.start();
  try {
    if (!solver)  // the deleter keeps the mesh it refers to alive as long as the solver
      solver = std::shared_ptr<const ExactSolver>(new ExactSolver(*mesh),
                                                  [mesh](const ExactSolver* s) { delete s; });
    result.solver = solver;
    const ExactField field =
        solver->solve_field(Source::point(from), [&cancel](double) { return !cancel.load(); });
    if (cancel.load()) throw Cancelled();
    result.path = exact_path(field, to);
  } catch (const Cancelled&) {
    result.cancelled = true;
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  result.seconds = static_cast<double>(timer.nsecsElapsed()) * 1e-9;
  return result;
}

}  // namespace

void Session::measure_click(std::size_t shape, int face, const Eigen::Vector3d& bary) {
  if (shape >= state_.shapes.size()) return;
  const ViewerShape& s = state_.shapes[shape];
  const SurfacePoint p{face, bary};
  const QString name = QString::fromStdString(s.name());
  try {
    validate(Source::point(p), *s.mesh);
  } catch (const std::exception& e) {
    emit error(QString("measure: %1").arg(e.what()));
    return;
  }
  if (!state_.measure_start || state_.measure_start->shape_id != s.id()) {
    emit message(
        state_.measure_start
            ? QString("measure: A is now on %1 (A and B lie on one shape); click B").arg(name)
            : QString("measure: A on %1; click B").arg(name));
    state_.measure_start = MeasureStart{s.id(), p};
    refresh_scene();
    emit changed();
    return;
  }
  const SurfacePoint a = state_.measure_start->a;
  if ((position(*s.mesh, a) - position(*s.mesh, p)).norm() <= 1e-12 * s.view->radius()) {
    emit message("measure: B is where A is; click another point");
    return;
  }
  state_.measure_start.reset();
  add_measurement(s.id(), a, p);
}

void Session::add_measurement(std::uint64_t shape_id, const SurfacePoint& a,
                              const SurfacePoint& b) {
  const ViewerShape* s = shape_by_id(shape_id);
  if (!s) return;
  Measurement m;
  m.id = ++undo_step_;
  m.shape_id = shape_id;
  m.a = a;
  m.b = b;
  m.straight = (position(*s->mesh, a) - position(*s->mesh, b)).norm();
  state_.measurements.push_back(m);
  request_path(PathRequest{shape_id, m.id, 0, a, b});
  emit message(
      QString("measure: the geodesic from A to B on %1 …").arg(QString::fromStdString(s->name())));
  refresh_scene();
  emit changed();
}

void Session::measure_cancel() {
  if (!state_.measure_start) return;
  state_.measure_start.reset();
  refresh_scene();
  emit changed();
}

void Session::clear_measurements() {
  cancel_paths([](const PathRequest& r) { return r.measurement != 0; });
  state_.measurements.clear();
  state_.measure_start.reset();
  refresh_scene();
  emit changed();
}

bool Session::undo() {
  const std::uint64_t source_step = source_history_.empty() ? 0 : source_history_.back().step;
  const std::uint64_t closed_step = closed_shapes_.empty() ? 0 : closed_shapes_.back().step;
  const std::uint64_t measured_step =
      state_.measurements.empty() ? 0 : state_.measurements.back().id;
  if (closed_step > source_step && closed_step > measured_step) {
    reopen_closed_shape();
    return true;
  }
  if (state_.measurements.empty() || state_.measurements.back().id < source_step)
    return undo_source();
  const std::uint64_t id = state_.measurements.back().id;
  cancel_paths([id](const PathRequest& r) { return r.measurement == id; });
  state_.measurements.pop_back();
  emit message("measure: the last measurement removed");
  refresh_scene();
  emit changed();
  return true;
}

QString Session::measurement_text(std::size_t i) const {
  if (i >= state_.measurements.size()) return {};
  const Measurement& m = state_.measurements[i];
  const std::optional<std::size_t> index = state_.index_of(m.shape_id);
  if (!index) return {};
  const ViewerShape& s = state_.shapes[*index];
  const QString head = QString("%1 #%2").arg(QString::fromStdString(s.name())).arg(i + 1);
  if (!m.done) return head + ": computing the geodesic …";
  return QString("%1: geodesic %2, straight %3, ratio %4 (units of %5)")
      .arg(head, length_text(m.path.length), length_text(m.straight),
           QString::number(m.path.length / m.straight, 'f', 4),
           QFileInfo(QString::fromStdString(s.path)).fileName());
}

bool Session::paths_busy() const {
  return path_job_ != nullptr || !path_queue_.empty();
}

void Session::wait_for_paths() {
  start_next_path_job();
  while (path_job_) {
    path_job_->watcher.waitForFinished();
    path_job_finished();  // starts the next one
  }
}

void Session::request_path(PathRequest request) {
  path_queue_.push_back(std::move(request));
  start_next_path_job();
}

void Session::cancel_paths(const std::function<bool(const PathRequest&)>& which) {
  std::erase_if(path_queue_, which);
  if (path_job_ && which(path_job_->request)) path_job_->cancel->store(true);
}

void Session::start_next_path_job() {
  while (!path_job_ && !path_queue_.empty()) {
    PathRequest request = std::move(path_queue_.front());
    path_queue_.pop_front();
    const ViewerShape* s = shape_by_id(request.shape_id);
    if (!s) continue;  // closed meanwhile
    std::shared_ptr<const ExactSolver> solver = s->exact_solver;
    if (!solver) solver = std::dynamic_pointer_cast<const ExactSolver>(s->solver);
    path_job_ = std::make_unique<PathJob>();
    path_job_->request = request;
    const PathJob* job = path_job_.get();
    connect(&path_job_->watcher, &QFutureWatcher<PathJobResult>::finished, this, [this, job] {
      if (path_job_.get() == job) path_job_finished();
    });
    path_job_->watcher.setFuture(QtConcurrent::run(
        &path_pool_,
        [mesh = s->mesh, solver, request, cancel = path_job_->cancel]() -> PathJobResult {
          return compute_path(mesh, solver, request.from, request.to, *cancel);
        }));
  }
}

void Session::path_job_finished() {
  std::unique_ptr<PathJob> job = std::move(path_job_);
  PathJobResult result = job->watcher.result();
  const PathRequest& r = job->request;
  ViewerShape* s = shape_by_id(r.shape_id);
  if (s && result.solver && !s->exact_solver) s->exact_solver = result.solver;  // for the next
  bool shown = false;
  if (s && !result.cancelled && r.measurement != 0) {
    const auto it = std::find_if(state_.measurements.begin(), state_.measurements.end(),
                                 [&](const Measurement& m) { return m.id == r.measurement; });
    if (it != state_.measurements.end()) {
      shown = true;
      if (!result.error.empty() || !result.path.reachable()) {
        state_.measurements.erase(it);
        emit error(result.error.empty()
                       ? QString("measure: A and B lie on two pieces of %1 that no path joins")
                             .arg(QString::fromStdString(s->name()))
                       : QString("measure: %1").arg(QString::fromStdString(result.error)));
      } else {
        it->positions.clear();
        const Eigen::MatrixX3d p = path_positions(*s->mesh, result.path);
        for (Eigen::Index k = 0; k < p.rows(); ++k) it->positions.push_back(p.row(k).transpose());
        it->path = std::move(result.path);
        it->done = true;
        emit message(
            QString("%1 (%2 s)")
                .arg(measurement_text(static_cast<std::size_t>(it - state_.measurements.begin())))
                .arg(result.seconds, 0, 'f', 2));
      }
    }
  } else if (s && !result.cancelled && state_.sketch && state_.sketch->shape_id == r.shape_id) {
    SketchState& k = *state_.sketch;
    if (r.segment < k.paths.size() && same(k.clicks[r.segment], r.from) &&
        same(k.clicks[r.segment + 1], r.to)) {
      shown = true;
      if (!result.error.empty())
        emit error(QString("sketch: %1").arg(QString::fromStdString(result.error)));
      k.paths[r.segment] = std::move(result.path);  // empty on an error: not reachable
      if (k.finish_requested &&
          std::all_of(k.paths.begin(), k.paths.end(), [](const auto& p) { return p.has_value(); }))
        sketch_finish();
    }
  }
  start_next_path_job();
  if (shown) {
    refresh_scene();
    emit changed();
  }
}

void Session::update_sketch_paths() {
  const auto sketch_segment = [](const PathRequest& r) { return r.measurement == 0; };
  if (!state_.sketch || !state_.params.snap_sketch) {
    cancel_paths(sketch_segment);
    if (state_.sketch) {
      state_.sketch->paths.clear();
      state_.sketch->finish_requested = false;
    }
    return;
  }
  SketchState& k = *state_.sketch;
  const std::size_t n = k.clicks.empty() ? 0 : k.clicks.size() - 1;
  const auto current = [&](const PathRequest& r) {
    return r.shape_id == k.shape_id && r.segment < n && same(k.clicks[r.segment], r.from) &&
           same(k.clicks[r.segment + 1], r.to);
  };
  cancel_paths([&](const PathRequest& r) { return sketch_segment(r) && !current(r); });
  k.paths.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (k.paths[i]) continue;
    const auto asked = [&](const PathRequest& r) {
      return sketch_segment(r) && current(r) && r.segment == i;
    };
    const bool running = path_job_ && !path_job_->cancel->load() && asked(path_job_->request);
    if (!running && std::none_of(path_queue_.begin(), path_queue_.end(), asked))
      request_path(PathRequest{k.shape_id, 0, i, k.clicks[i], k.clicks[i + 1]});
  }
}

SurfacePolyline Session::sketched_polyline(const ViewerShape& shape,
                                           const SketchState& sketch) const {
  if (state_.params.snap_sketch && sketch.paths.size() + 1 == sketch.clicks.size())
    return snapped_polyline(*shape.mesh, sketch.clicks, sketch.paths);
  return sketch_polyline(*shape.mesh, sketch.clicks);
}

void Session::drop_shape_paths(std::uint64_t id) {
  cancel_paths([id](const PathRequest& r) { return r.shape_id == id; });
  std::erase_if(state_.measurements, [id](const Measurement& m) { return m.shape_id == id; });
  if (state_.measure_start && state_.measure_start->shape_id == id) state_.measure_start.reset();
}

}  // namespace gics::viewer
