// SPDX-License-Identifier: MIT
// The Session's source: clicks and finished sketches become a source request, computed off the
// UI thread (field, signature, isocontours, markers); the newest request replaces a waiting one.
#include "session.h"

#include "session_jobs.h"
#include "sketch.h"

#include "gics/app/source_view.h"

#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <sstream>

namespace gics::viewer {
namespace {

// The source's field, signature, isocontours (at isocontour_count signature radii spread evenly
// in radius, so the surface stays readable at n = 100; on the exact level set for exact
// geodesics) and markers, through the logic `gics render` shares.
SourceState compute_source_state(const Mesh& mesh, const GeodesicSolver& solver,
                                 const Source& source, const ViewerParams& params) {
  SourceState s;
  s.source = source;
  const app::DrawnField field = app::solve_drawn_field(solver, source);
  s.field = field.values;
  s.signature = source_signature(mesh, s.field, source, params.signature_options());
  const double scale = params.normalized ? s.signature.dmax : 1.0;  // curves in mesh units
  std::vector<double> radii;
  for (const double r : s.signature.radii) radii.push_back(r * scale);
  if (params.isocontour_count > 0)
    s.contour_radii = app::spread_radii(radii, params.isocontour_count);
  s.curves = app::isocontour_curves(mesh, field, s.contour_radii, params.curve_colormap);
  s.contour_curves = s.curves.size();
  const std::size_t m = s.contour_radii.size();
  for (std::size_t i = 0; i < m; ++i) {
    const render::Rgb c = render::colormap_color(
        params.curve_colormap, m > 1 ? static_cast<float>(i) / static_cast<float>(m - 1) : 0.0f);
    s.plot_marks.push_back(
        {static_cast<float>(s.contour_radii[i] / scale), {c[0], c[1], c[2], 1.0f}});
  }
  s.markers = app::source_markers(mesh, source, kSourceColor);
  for (const SourceSegment& seg : source_segments(mesh, source)) {  // polylines drawn as lines
    const Eigen::Vector3d a = position(mesh, SurfacePoint{seg.face, seg.a_bary});
    const Eigen::Vector3d b = position(mesh, SurfacePoint{seg.face, seg.b_bary});
    if ((a - b).norm() > 0.0)
      s.curves.push_back(
          render::Curve{{a.cast<float>(), b.cast<float>()}, {}, kSourceColor, false});
  }
  return s;
}

std::string format_bary(const Eigen::Vector3d& b) {
  std::ostringstream s;
  s.precision(3);
  s << b[0] << "," << b[1];
  return s.str();
}

}  // namespace

void Session::pick(std::size_t shape, int face, const Eigen::Vector3d& bary, int nearest_vertex) {
  if (shape >= state_.shapes.size()) return;
  const std::string& name = state_.shapes[shape].name();
  if (state_.soft_map && state_.soft_map->map &&
      state_.soft_map->source_id == state_.shapes[shape].id()) {
    show_soft_map_row(nearest_vertex);
    return;
  }
  if (state_.params.show_crest_lines && state_.shapes[shape].crest_lines) {
    const Eigen::Vector3d p = position(*state_.shapes[shape].mesh, SurfacePoint{face, bary});
    if (const int line = crest_line_near(shape, p); line >= 0) {
      select_curve(shape, line);
      return;
    }
  }
  if (state_.params.snap_to_vertex) {
    set_source(shape, Source::vertex(nearest_vertex),
               name + " v:" + std::to_string(nearest_vertex));
  } else {
    SurfacePoint p{face, bary};
    set_source(shape, Source::point(p),
               name + " f:" + std::to_string(face) + ":" + format_bary(bary));
  }
}

bool Session::set_source(std::size_t shape, const Source& source, std::string label) {
  return request_source(shape, source, std::move(label), {});
}

bool Session::request_source(std::size_t shape, const Source& source, std::string label,
                             std::function<void()> then) {
  if (shape >= state_.shapes.size()) return false;
  const ViewerShape& s = state_.shapes[shape];
  try {
    validate(source, *s.mesh);
  } catch (const std::exception& e) {
    emit error(QString("cannot use %1 as the source: %2")
                   .arg(QString::fromStdString(label), QString::fromStdString(e.what())));
    return false;
  }
  SourceRequest request{s.id(), source, std::move(label), std::move(then)};
  if (source_job_) {
    pending_source_ = std::move(request);  // replaces an older pending one
    return true;
  }
  start_source_job(std::move(request));
  return true;
}

void Session::start_source_job(SourceRequest request) {
  ViewerShape* s = shape_by_id(request.shape_id);
  if (!s) return;  // closed meanwhile
  if (!s->solver) {
    emit error(QString::fromStdString(s->name() + ": no " +
                                      std::string(to_string(state_.params.method)) + " solver"));
    return;
  }
  source_job_ = std::make_unique<SourceJob>();
  source_job_->request = std::move(request);
  source_job_->timer.start();
  const SourceJob* job = source_job_.get();
  connect(&source_job_->watcher, &QFutureWatcher<SourceJobResult>::finished, this, [this, job] {
    if (source_job_.get() == job) source_job_finished();
  });
  // The job keeps the mesh and its solver alive even if the shape is closed meanwhile.
  source_job_->watcher.setFuture(
      QtConcurrent::run([mesh = s->mesh, solver = s->solver, source = job->request.source,
                         params = state_.params]() -> SourceJobResult {
        SourceJobResult result;
        try {
          result.state = compute_source_state(*mesh, *solver, source, params);
        } catch (const std::exception& e) {
          result.error = e.what();
        }
        return result;
      }));
  emit message(
      QString("computing the source %1 …").arg(QString::fromStdString(job->request.label)));
}

bool Session::source_busy() const {
  return source_job_ != nullptr;
}

void Session::wait_for_source() {
  while (source_job_) {
    source_job_->watcher.waitForFinished();
    source_job_finished();
  }
}

void Session::source_job_finished() {
  std::unique_ptr<SourceJob> job = std::move(source_job_);
  if (pending_source_) {  // a newer request: this result is stale
    SourceRequest next = std::move(*pending_source_);
    pending_source_.reset();
    start_source_job(std::move(next));
    return;
  }
  SourceJobResult result = job->watcher.result();
  SourceRequest& request = job->request;
  ViewerShape* s = shape_by_id(request.shape_id);
  if (!s) return;  // closed meanwhile
  if (!result.state) {
    emit error(
        QString("cannot use %1 as the source: %2")
            .arg(QString::fromStdString(request.label), QString::fromStdString(result.error)));
    return;
  }
  SourceState& next = *result.state;
  const bool same = state_.source && state_.source->shape_id == request.shape_id &&
                    state_.source->label == request.label;  // recomputed with new options
  if (!request.undo && !same) remember_source();
  next.shape_id = request.shape_id;
  next.label = request.label;
  if (request.source.elements.size() == 1)
    if (const int* v = std::get_if<int>(&request.source.elements.front())) next.vertex = *v;
  state_.source = std::move(next);
  if (state_.soft_map) state_.soft_map->vertex = -1;  // the source's maps replace its row
  // A polyline source is also the curve query (select_curve() then names its crest line).
  state_.curve_query.reset();
  if (request.source.elements.size() == 1 &&
      std::holds_alternative<SurfacePolyline>(request.source.elements.front()))
    state_.curve_query =
        CurveQuery{request.shape_id, -1, state_.source->label, state_.source->signature};
  if (request.then) request.then();
  const QString matches = recompute_curve_matches();
  recompute_heatmaps();
  refresh_scene();
  last_source_ms_ = static_cast<double>(job->timer.nsecsElapsed()) * 1e-6;
  emit message(QString("source: %1 (%2 ms)")
                   .arg(QString::fromStdString(state_.source->label))
                   .arg(last_source_ms_, 0, 'f', 1));
  if (!matches.isEmpty()) emit message(matches);  // the status bar keeps the last
  emit changed();
}

void Session::recompute_source(std::function<void()> then) {
  // The newest source asked for, not the one shown: a waiting request starts with the new
  // options anyway, and one being computed (with the old) is asked for again.
  if (pending_source_) return;
  if (source_job_) {
    pending_source_ = source_job_->request;
    return;
  }
  if (!state_.source) return;
  const std::optional<std::size_t> index = state_.index_of(state_.source->shape_id);
  if (!index) {
    state_.source.reset();
    return;
  }
  request_source(*index, state_.source->source, state_.source->label, std::move(then));
}

void Session::remember_source() {
  constexpr std::size_t kUndoDepth = 100;
  SourceUndo undo{std::nullopt, ++undo_step_};
  if (state_.source)
    undo.record =
        SourceRecord{state_.source->shape_id, state_.source->source, state_.source->label};
  source_history_.push_back(std::move(undo));
  if (source_history_.size() > kUndoDepth) source_history_.erase(source_history_.begin());
}

bool Session::undo_source() {
  while (!source_history_.empty()) {
    const std::optional<SourceRecord> record = source_history_.back().record;
    source_history_.pop_back();
    if (!record) {
      clear_source(false);
      return true;
    }
    const std::optional<std::size_t> index = state_.index_of(record->shape_id);
    if (!index) continue;  // its shape was closed: the one before
    SourceRequest request{record->shape_id, record->source, record->label, {}, true};
    if (source_job_)
      pending_source_ = std::move(request);
    else
      start_source_job(std::move(request));
    return true;
  }
  return false;
}

void Session::clear_source(bool remember) {
  if (remember && state_.source) remember_source();
  state_.source.reset();
  state_.curve_query.reset();
  for (ViewerShape& s : state_.shapes) {
    s.crest_distances.resize(0);
    s.crest_best = -1;
  }
  for (ViewerShape& s : state_.shapes) s.heatmap.resize(0);
  state_.heatmap_max = 0.0f;
  refresh_scene();
  emit changed();
}

void Session::sketch_add(std::size_t shape, int face, const Eigen::Vector3d& bary) {
  if (shape >= state_.shapes.size()) return;
  const std::uint64_t id = state_.shapes[shape].id();
  if (!state_.sketch || state_.sketch->shape_id != id) {
    state_.sketch = SketchState{id, {}, {}, false};
    update_sketch_paths();  // the old sketch's paths are not needed any more
  }
  state_.sketch->clicks.push_back(SurfacePoint{face, bary});
  update_sketch_paths();
  emit message(QString("sketch: %1 point%2 (Enter or double-click to finish, Backspace to undo)")
                   .arg(state_.sketch->clicks.size())
                   .arg(state_.sketch->clicks.size() == 1 ? "" : "s"));
  refresh_scene();
  emit changed();
}

void Session::sketch_undo() {
  if (!state_.sketch) return;
  state_.sketch->clicks.pop_back();
  if (state_.sketch->clicks.empty()) state_.sketch.reset();
  update_sketch_paths();
  refresh_scene();
  emit changed();
}

void Session::sketch_cancel() {
  state_.sketch.reset();
  update_sketch_paths();
  refresh_scene();
  emit changed();
}

bool Session::sketch_finish() {
  if (!state_.sketch) return false;
  const auto index = state_.index_of(state_.sketch->shape_id);
  if (!index) return false;
  const ViewerShape& s = state_.shapes[*index];
  SketchState& sketch = *state_.sketch;
  const bool snapped = state_.params.snap_sketch;
  if (snapped && std::any_of(sketch.paths.begin(), sketch.paths.end(),
                             [](const auto& path) { return !path.has_value(); })) {
    sketch.finish_requested = true;  // path_job_finished() finishes it with the last path
    emit message("sketch: finishing once its geodesics are computed …");
    return true;
  }
  if (snapped && std::any_of(sketch.paths.begin(), sketch.paths.end(),
                             [](const auto& path) { return !path->reachable(); })) {
    sketch.finish_requested = false;
    emit error("a polyline needs its points on one connected piece of the surface");
    return false;
  }
  SurfacePolyline line = sketched_polyline(s, sketch);
  if (line.points.size() < 2) {
    emit error("a polyline needs two distinct points on one connected piece of the surface");
    return false;
  }
  const std::size_t clicks = sketch.clicks.size();
  state_.sketch.reset();
  return set_source(*index, Source::polyline(std::move(line)),
                    s.name() + (snapped ? " geodesic polyline (" : " polyline (") +
                        std::to_string(clicks) + " clicks)");
}

}  // namespace gics::viewer
