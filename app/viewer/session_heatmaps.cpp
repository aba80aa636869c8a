// SPDX-License-Identifier: MIT
// The Session's D_GICS heatmaps: from all-vertex descriptors at once, or on big shapes from
// their samples' (core/signature/sampled_map.h): interpolated at once, then refined in the
// background (the descriptors of the best samples' cells and descents to the best vertex;
// seconds on refined_elephant), cancelled by the next source.
#include "session.h"

#include "session_jobs.h"

#include <QElapsedTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <cmath>
#include <optional>

namespace gics::viewer {
namespace {

constexpr int kExactRefineVertices = 256;

/// The top of the heatmaps' shared colour scale: their largest finite value.
float heatmap_max(const std::vector<ViewerShape>& shapes) {
  float top = 0.0f;
  for (const ViewerShape& s : shapes)
    for (Eigen::Index i = 0; i < s.heatmap.size(); ++i)
      if (std::isfinite(s.heatmap[i])) top = std::max(top, static_cast<float>(s.heatmap[i]));
  return top;
}

}  // namespace

void Session::recompute_heatmaps(std::optional<std::uint64_t> only) {
  for (ViewerShape& s : state_.shapes) {
    if (only && s.id() != *only) continue;
    // A new map: the shape's running refinement is for the old one.
    ++s.heatmap_token;
    for (const auto& job : refine_jobs_)
      if (job->shape_id == s.id()) job->cancel->store(true);
    s.heatmap.resize(0);
    s.heatmap_refined = true;
    s.heatmap_refining = false;
    if (!state_.source || !(s.descriptors || s.sampled)) continue;
    // Between a change of n and the source recomputed for it, the source and the descriptors
    // have different sample counts: no map yet (it comes with the new source), not an error.
    const Descriptors& d = s.descriptors ? *s.descriptors : s.sampled->descriptors;
    if (d.unit_radii.size() != state_.source->signature.lengths.size()) continue;
    try {
      if (s.descriptors) {
        s.heatmap = distance_map(state_.source->signature, *s.descriptors);
      } else {
        s.heatmap = interpolated_distance_map(state_.source->signature, *s.sampled, *s.mesh);
        s.heatmap_refined = false;
      }
    } catch (const std::exception& e) {
      emit error(QString::fromStdString("heatmap of " + s.name() + ": " + e.what()));
      s.heatmap.resize(0);
    }
  }
  state_.heatmap_max = heatmap_max(state_.shapes);
  start_refine_jobs();
}

void Session::start_refine_jobs() {
  if (!state_.source) return;
  for (ViewerShape& s : state_.shapes) {
    // A coarse first sampling is not refined: its final samples come soon and replace it.
    if (s.heatmap_refined || !s.sampled || !s.sampled_final || !s.solver) continue;
    const bool running = std::any_of(refine_jobs_.begin(), refine_jobs_.end(), [&](const auto& j) {
      return j->shape_id == s.id() && j->token == s.heatmap_token;
    });
    if (running) continue;
    auto job = std::make_unique<RefineJob>();
    job->shape_id = s.id();
    job->token = s.heatmap_token;
    RefineJob* raw = job.get();
    connect(&job->watcher, &QFutureWatcher<RefineJobResult>::finished, this,
            [this, raw] { refine_job_finished(raw); });
    DescriptorOptions options = descriptor_options(state_.params);
    auto cancel = job->cancel;
    options.progress = [cancel](double) { return !cancel->load(); };
    job->watcher.setFuture(QtConcurrent::run(
        &descriptor_pool_, [map = s.heatmap, signature = state_.source->signature,
                            sampled = s.sampled, solver = s.solver, options]() mutable {
          RefineJobResult result;
          QElapsedTimer timer;
          timer.start();
          try {
            SampledMapOptions o;
            o.samples = static_cast<int>(sampled->samples.size());
            // An exact field costs ~200 heat ones (0.78 s on refined_elephant): 256 refined
            // vertices and the descents, about 2 min a click there, instead of 15.
            if (solver->method() == Method::exact) o.refine_vertices = kExactRefineVertices;
            refine_distance_map(map, signature, *sampled, *solver, o, options);
            result.heatmap = std::move(map);
          } catch (const Cancelled&) {
            result.cancelled = true;
          } catch (const std::exception& e) {
            result.error = e.what();
          }
          result.seconds = static_cast<double>(timer.nsecsElapsed()) * 1e-9;
          return result;
        }));
    refine_jobs_.push_back(std::move(job));
    s.heatmap_refining = true;
    emit shape_progress();  // the row says so
  }
}

void Session::refine_job_finished(RefineJob* finished) {
  auto it = std::find_if(refine_jobs_.begin(), refine_jobs_.end(),
                         [finished](const auto& j) { return j.get() == finished; });
  if (it == refine_jobs_.end()) return;
  std::unique_ptr<RefineJob> job = std::move(*it);
  refine_jobs_.erase(it);
  RefineJobResult result = job->watcher.result();
  ViewerShape* s = shape_by_id(job->shape_id);
  // Only for the heatmap it was started from: a newer source or descriptors replaced it.
  const bool current =
      s && !result.cancelled && job->token == s->heatmap_token && !s->heatmap_refined;
  if (s && job->token == s->heatmap_token) {  // what the row and the readout say ends with it
    s->heatmap_refining = false;
    emit shape_progress();
    if (result.cancelled) emit changed();
  }
  if (current) {
    if (!result.error.empty() || result.heatmap.size() != s->heatmap.size()) {
      emit error(QString::fromStdString("refining the heatmap of " + s->name() + ": " +
                                        (result.error.empty() ? "no map" : result.error)));
    } else {
      s->heatmap = std::move(result.heatmap);
      s->heatmap_refined = true;
      state_.heatmap_max = heatmap_max(state_.shapes);
      refresh_scene();
      emit message(QString("heatmap of %1 refined around its best match (%2 s)")
                       .arg(QString::fromStdString(s->name()))
                       .arg(result.seconds, 0, 'f', 1));
      emit changed();
    }
  }
  if (refine_jobs_.empty()) emit heatmaps_refined();
}

}  // namespace gics::viewer
