// SPDX-License-Identifier: MIT
// The Session's state and wiring: shapes, parameters, layout, pins, the sketch. The background
// jobs live in session_source.cpp, session_paths.cpp, session_descriptors.cpp,
// session_crest_lines.cpp and session_soft_map.cpp; what the state shows in session_scene.cpp.
#include "session.h"

#include "lazy_solver.h"

#include "session_jobs.h"

#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/render/renderer.h"

#include <QFileInfo>
#include <QThread>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gics::viewer {
namespace {

// Colours of pinned signature curves (the current source's curve is always the first).
const render::Rgba kSeriesColors[] = {{0.10f, 0.30f, 0.90f, 1.0f}, {0.85f, 0.33f, 0.10f, 1.0f},
                                      {0.20f, 0.63f, 0.17f, 1.0f}, {0.58f, 0.40f, 0.74f, 1.0f},
                                      {0.55f, 0.34f, 0.29f, 1.0f}, {0.89f, 0.47f, 0.76f, 1.0f},
                                      {0.50f, 0.50f, 0.50f, 1.0f}, {0.74f, 0.74f, 0.13f, 1.0f}};
constexpr float kInitialAzimuth = 135.0f;  // degrees about +y: spot and bob face the viewer

}  // namespace

Session::Session(QObject* parent)
    : QObject(parent),
      cache_dir_(default_cache_dir()),
      max_descriptor_jobs_(std::max(1, QThread::idealThreadCount())) {
  // the running jobs, plus the estimate and the disk-cache reads that start beside them
  descriptor_pool_.setMaxThreadCount(max_descriptor_jobs_ + 2);
  path_pool_.setMaxThreadCount(1);
  progress_timer_.setInterval(100);
  connect(&progress_timer_, &QTimer::timeout, this, &Session::poll_progress);
  state_.scene.background = {1.0f, 1.0f, 1.0f, 1.0f};
  // Linked views: one orientation, zoom and pan, each cell framed for its own shape, so every
  // shape fills its cell whatever the others' sizes (unless the scale is off: true sizes, one
  // camera); the panels keep their place while empty, so a pick never moves the cells.
  state_.scene.frame_each = true;
  state_.scene.tight_cells = true;
  state_.scene.overlays.reserve_panels = true;
}

Session::~Session() {
  queue_.clear();
  pending_source_.reset();
  if (source_job_) {  // a solve cannot be interrupted: wait for it
    source_job_->watcher.disconnect();
    source_job_->watcher.waitForFinished();
  }
  path_queue_.clear();
  if (path_job_) {
    path_job_->cancel->store(true);
    path_job_->watcher.disconnect();
    path_job_->watcher.waitForFinished();
  }
  if (soft_map_job_) {
    soft_map_job_->cancel->store(true);
    soft_map_job_->watcher.disconnect();
    soft_map_job_->watcher.waitForFinished();
  }
  if (crest_job_) {
    crest_job_->cancel->store(true);
    crest_job_->watcher.disconnect();
    crest_job_->watcher.waitForFinished();
  }
  for (const auto& job : descriptor_jobs_) {
    job->cancel->store(true);
    job->watcher.disconnect();
  }
  for (const auto& job : descriptor_jobs_) job->watcher.waitForFinished();
  for (const auto& job : refine_jobs_) {
    job->cancel->store(true);
    job->watcher.disconnect();
  }
  for (const auto& job : refine_jobs_) job->watcher.waitForFinished();
  if (estimate_job_) {
    estimate_job_->watcher.disconnect();
    estimate_job_->watcher.waitForFinished();
  }
}

ViewerShape* Session::shape_by_id(std::uint64_t id) {
  for (ViewerShape& s : state_.shapes)
    if (s.id() == id) return &s;
  return nullptr;
}

int Session::load_files(const QStringList& paths) {
  int loaded = 0;
  const bool first = state_.shapes.empty();
  for (const QString& path : paths) {
    const std::string p = path.toStdString();
    try {
      BuiltMesh built = load_mesh(p);
      QStringList problems;
      for (const Problem& problem : built.report.problems)
        if (!problem.repaired && (problem.kind == ProblemKind::unreferenced_vertices ||
                                  problem.kind == ProblemKind::duplicate_vertices))
          problems << QString::fromStdString(problem.description);
      if (!problems.isEmpty() && ask_repair_ && ask_repair_(path, problems.join("; "))) {
        BuildOptions repair;
        repair.repair = true;
        const int before = built.mesh.n_vertices();
        built = load_mesh(p, repair);
        emit message(QString("%1: repaired (%2): %3 vertices, %4 before")
                         .arg(QFileInfo(path).fileName(), problems.join("; "))
                         .arg(built.mesh.n_vertices())
                         .arg(before));
      }
      add_shape(std::move(built.mesh), p, QFileInfo(path).completeBaseName().toStdString());
      ++loaded;
    } catch (const std::exception& e) {
      emit error(QString::fromStdString(e.what()));
    }
  }
  if (loaded == 0) return 0;
  const bool rescaled = update_display_scales();
  if (first) {  // a three-quarter view from slightly above; later shapes keep the camera
    state_.scene.camera = render::Camera::from_spherical(kInitialAzimuth, 20.0f, 3.0f);
    fit_all();
  } else if (rescaled) {
    fit_all();  // every shape changed size on screen
  }
  emit message(QString("loaded %1 shape%2").arg(loaded).arg(loaded == 1 ? "" : "s"));
  refresh_scene();
  emit shapes_changed();
  emit changed();
  start_next_descriptor_job();
  if (state_.params.show_crest_lines) compute_crest_lines();
  return loaded;
}

void Session::add_shape(Mesh built, const std::string& path, const std::string& name) {
  ViewerShape shape;
  shape.path = path;
  auto mesh = std::make_shared<const Mesh>(std::move(built));
  shape.mesh = mesh;
  shape.solver = viewer_solver(*mesh, state_.params.method);
  shape.view = std::make_shared<render::ShapeView>(name, *mesh);
  shape.view->up = up_axis_ ? *up_axis_ : render::guess_up_axis(shape.view->positions());
  state_.shapes.push_back(std::move(shape));
  state_.scene.shapes.push_back(state_.shapes.back().view);
  state_.scene.cell_cameras.push_back(state_.scene.camera);
  state_.scene.fit_cell(state_.scene.shapes.size() - 1);
  queue_descriptors(state_.shapes.back());
}

void Session::add_mesh(Mesh mesh, const std::string& name) {
  const bool first = state_.shapes.empty();
  add_shape(std::move(mesh), name, name);
  const bool rescaled = update_display_scales();
  if (first) {
    state_.scene.camera = render::Camera::from_spherical(kInitialAzimuth, 20.0f, 3.0f);
    fit_all();
  } else if (rescaled) {
    fit_all();
  }
  refresh_scene();
  emit shapes_changed();
  emit changed();
  start_next_descriptor_job();
  if (state_.params.show_crest_lines) compute_crest_lines();
}

void Session::close_shape(std::size_t index) {
  if (index >= state_.shapes.size()) return;
  const std::uint64_t id = state_.shapes[index].id();
  std::erase(queue_, id);
  for (const auto& job : descriptor_jobs_)
    if (job->shape_id == id) job->cancel->store(true);
  if (state_.source && state_.source->shape_id == id) {
    remember_source();  // the Ctrl+Z after the one that reopens the shape brings it back
    state_.source.reset();
  }
  // Kept for undo(): the shape as it is, its place, its camera and its measurements.
  constexpr std::size_t kClosedDepth = 8;
  ClosedShape closed{state_.shapes[index], index, state_.scene.camera, {}, 0};
  if (index < state_.scene.cell_cameras.size())
    closed.cell_camera = state_.scene.cell_cameras[index];
  for (const Measurement& m : state_.measurements)
    if (m.shape_id == id) closed.measurements.push_back(m);
  closed.step = ++undo_step_;
  closed_shapes_.push_back(std::move(closed));
  if (closed_shapes_.size() > kClosedDepth) closed_shapes_.erase(closed_shapes_.begin());
  if (state_.sketch && state_.sketch->shape_id == id) state_.sketch.reset();
  drop_shape_paths(id);
  if (state_.curve_query && state_.curve_query->shape_id == id) state_.curve_query.reset();
  if (state_.soft_map && (state_.soft_map->source_id == id || state_.soft_map->target_id == id))
    clear_soft_map();
  state_.shapes.erase(state_.shapes.begin() + static_cast<std::ptrdiff_t>(index));
  state_.scene.shapes.erase(state_.scene.shapes.begin() + static_cast<std::ptrdiff_t>(index));
  if (index < state_.scene.cell_cameras.size())
    state_.scene.cell_cameras.erase(state_.scene.cell_cameras.begin() +
                                    static_cast<std::ptrdiff_t>(index));
  if (index < state_.scene.layout_aspects.size())
    state_.scene.layout_aspects.erase(state_.scene.layout_aspects.begin() +
                                      static_cast<std::ptrdiff_t>(index));
  if (!state_.source)
    for (ViewerShape& s : state_.shapes) s.heatmap.resize(0);
  shape_set_changed();
}

void Session::shape_set_changed() {
  if (update_display_scales()) fit_all();  // every shape changed size on screen
  recompute_heatmaps();
  recompute_curve_matches();
  refresh_scene();
  emit shapes_changed();
  emit changed();
}

void Session::reopen_closed_shape() {
  ClosedShape closed = std::move(closed_shapes_.back());
  closed_shapes_.pop_back();
  const std::size_t index = std::min(closed.index, state_.shapes.size());
  const auto at = [index](auto& v) { return v.begin() + static_cast<std::ptrdiff_t>(index); };
  ViewerShape& s = *state_.shapes.insert(at(state_.shapes), std::move(closed.shape));
  state_.scene.shapes.insert(at(state_.scene.shapes), s.view);
  if (index <= state_.scene.cell_cameras.size())
    state_.scene.cell_cameras.insert(at(state_.scene.cell_cameras), closed.cell_camera);
  if (index <= state_.scene.layout_aspects.size())
    state_.scene.layout_aspects.insert(at(state_.scene.layout_aspects),
                                       closed.cell_camera.frame_aspect());
  s.heatmap.resize(0);
  if (!s.has_descriptors()) {  // its job was cancelled on closing: again (or from memory)
    s.descriptors.reset();
    s.sampled.reset();
    s.descriptor_status = DescriptorStatus::missing;
    queue_descriptors(s);
  }
  for (const Measurement& m : closed.measurements) {
    state_.measurements.push_back(m);
    if (!m.done) request_path(PathRequest{m.shape_id, m.id, 0, m.a, m.b});
  }
  std::sort(state_.measurements.begin(), state_.measurements.end(),
            [](const Measurement& a, const Measurement& b) { return a.id < b.id; });
  emit message(QString("reopened %1 (Ctrl+Z again for what came before)")
                   .arg(QString::fromStdString(s.name())));
  shape_set_changed();
  start_next_descriptor_job();
  if (state_.params.show_crest_lines) compute_crest_lines();
}

void Session::move_shape(std::size_t from, std::size_t to) {
  const std::size_t n = state_.shapes.size();
  if (from >= n || to >= n || from == to) return;
  auto rotate = [&](auto& v) {
    if (from < to)
      std::rotate(v.begin() + static_cast<std::ptrdiff_t>(from),
                  v.begin() + static_cast<std::ptrdiff_t>(from + 1),
                  v.begin() + static_cast<std::ptrdiff_t>(to + 1));
    else
      std::rotate(v.begin() + static_cast<std::ptrdiff_t>(to),
                  v.begin() + static_cast<std::ptrdiff_t>(from),
                  v.begin() + static_cast<std::ptrdiff_t>(from + 1));
  };
  rotate(state_.shapes);
  rotate(state_.scene.shapes);
  if (state_.scene.cell_cameras.size() == n) rotate(state_.scene.cell_cameras);
  if (state_.scene.layout_aspects.size() == n) rotate(state_.scene.layout_aspects);
  emit shapes_changed();
  emit changed();
}

void Session::pin_source() {
  if (!state_.source) return;
  const render::Rgba color =
      kSeriesColors[static_cast<std::size_t>(pinned_colors_++) % std::size(kSeriesColors)];
  state_.pinned.push_back({state_.source->label, state_.source->signature, color});
  refresh_scene();
  emit changed();
}

void Session::clear_pins() {
  state_.pinned.clear();
  pinned_colors_ = 0;
  refresh_scene();
  emit changed();
}

void Session::set_params(const ViewerParams& params) {
  const bool computation = params.computation_differs(state_.params);
  const bool method = params.method != state_.params.method;
  const ViewerParams old = state_.params;
  state_.params = params;
  if (method) {
    if (params.method == Method::exact) method_before_exact_ = old.method;
    rebuild_solvers();
    exact_confirmed_ = false;  // exact descriptors ask again each time exact is chosen
  }
  if (computation) {
    // Descriptors of the old options no longer match: drop them (nothing stale is shown) and
    // compute the new ones; the running job is cancelled.
    ++generation_;
    for (const auto& job : descriptor_jobs_) job->cancel->store(true);
    queue_.clear();
    for (ViewerShape& s : state_.shapes) {
      s.descriptors.reset();
      s.sampled.reset();
      s.sampled_final = false;
      s.heatmap.resize(0);
      queue_descriptors(s);  // from memory at once when computed for these options before
    }
    // The source again with the new options, off the UI thread: a sketch stays the curve query
    // (with its new signature); a crest line's signature comes with the new lines.
    const bool sketch = state_.curve_query && state_.curve_query->line < 0;
    if (!sketch) state_.curve_query.reset();
    recompute_source([this, sketch] {
      if (!sketch) state_.curve_query.reset();
    });
    recompute_heatmaps();
    if (state_.soft_map) clear_soft_map();  // its compatibility used the old signatures
    emit shapes_changed();
    start_next_descriptor_job();
  }
  if (params.snap_sketch != old.snap_sketch) update_sketch_paths();
  if (params.crest_differs(old)) clear_crest_lines();
  if (params.show_crest_lines && (!old.show_crest_lines || params.crest_differs(old)))
    compute_crest_lines();
  refresh_scene();
  emit changed();
}

void Session::rebuild_solvers() {
  for (ViewerShape& s : state_.shapes) {
    try {
      s.solver = viewer_solver(*s.mesh, state_.params.method);
    } catch (const std::exception& e) {
      emit error(QString("%1: %2 solver: %3")
                     .arg(QString::fromStdString(s.name()),
                          QString::fromStdString(std::string(to_string(state_.params.method))),
                          e.what()));
    }
  }
}

void Session::set_layout(int columns, bool shared_camera) {
  render::Scene& scene = state_.scene;
  scene.columns = columns;
  if (shared_camera != scene.shared_camera) {
    if (scene.shared_camera) {  // each cell goes on from what it shows now
      std::vector<render::Camera> shown;
      for (std::size_t i = 0; i < scene.shapes.size(); ++i) shown.push_back(scene.camera_for(i));
      scene.cell_cameras = std::move(shown);
      scene.shared_camera = false;
    } else {  // linked again: every cell framed as the shared camera looks
      scene.shared_camera = true;
      for (std::size_t i = 0; i < scene.shapes.size(); ++i) scene.fit_cell(i);
    }
  }
  emit changed();
}

bool Session::update_display_scales() {
  double lo = std::numeric_limits<double>::max(), hi = 0.0;
  for (const ViewerShape& s : state_.shapes) {
    const double size = std::sqrt(s.mesh->total_area());
    lo = std::min(lo, size);
    hi = std::max(hi, size);
  }
  // True sizes (scale off) are seen through one camera; otherwise each cell frames its shape.
  state_.scene.frame_each = scale_mode_ != ScaleMode::off;
  scale_normalized_ =
      scale_mode_ == ScaleMode::on ||
      (scale_mode_ == ScaleMode::automatic && !state_.shapes.empty() && hi > kScaleRatio * lo);
  bool changed = false;
  for (ViewerShape& s : state_.shapes) {
    const double area = s.mesh->total_area();
    const float k =
        scale_normalized_ && area > 0.0 ? static_cast<float>(1.0 / std::sqrt(area)) : 1.0f;
    changed = changed || k != s.view->display_scale;
    s.view->display_scale = k;
  }
  return changed;
}

void Session::set_scale_mode(ScaleMode mode) {
  scale_mode_ = mode;
  update_display_scales();
  fit_all();
  emit changed();
}

void Session::set_visible(std::size_t index, bool visible) {
  if (index >= state_.shapes.size()) return;
  state_.shapes[index].view->visible = visible;
  emit changed();
}

void Session::set_up_axis(std::optional<render::UpAxis> up) {
  up_axis_ = up;
  for (ViewerShape& s : state_.shapes)
    s.view->up = up ? *up : render::guess_up_axis(s.view->positions());
  fit_all();
}

void Session::set_frame_size(int width, int height, float pixel_scale) {
  frame_width_ = width;
  frame_height_ = height;
  pixel_scale_ = pixel_scale > 0.0f ? pixel_scale : 1.0f;
}

void Session::fit_all() {
  // Framed for cells of any aspect (Camera::fit_points): a later layout change cannot clip.
  state_.scene.fit_all();
}

}  // namespace gics::viewer
