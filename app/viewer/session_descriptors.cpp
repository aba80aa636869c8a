// SPDX-License-Identifier: MIT
// The Session's descriptor jobs: all-vertex GICS descriptors of each shape in the background,
// one shape at a time from a queue, read from or written to the disk cache.
#include "session.h"

#include "session_jobs.h"

#include "gics/core/signature/descriptor_io.h"

#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>

namespace gics::viewer {

bool Session::descriptors_busy() const {
  return descriptor_job_ != nullptr || !queue_.empty();
}

void Session::compute_missing_descriptors() {
  for (ViewerShape& s : state_.shapes)
    if (!s.descriptors && s.descriptor_status != DescriptorStatus::computing &&
        std::find(queue_.begin(), queue_.end(), s.id()) == queue_.end()) {
      s.descriptor_status = DescriptorStatus::queued;
      queue_.push_back(s.id());
    }
  emit shapes_changed();
  start_next_descriptor_job();
}

void Session::cancel_descriptors() {
  for (const std::uint64_t id : queue_)
    if (ViewerShape* s = shape_by_id(id)) s->descriptor_status = DescriptorStatus::cancelled;
  queue_.clear();
  if (descriptor_job_) descriptor_job_->cancel->store(true);
  emit shapes_changed();
}

void Session::start_next_descriptor_job() {
  if (descriptor_job_) return;
  while (!queue_.empty()) {
    const std::uint64_t id = queue_.front();
    queue_.erase(queue_.begin());
    ViewerShape* s = shape_by_id(id);
    if (!s || s->descriptors || !s->solver) continue;
    s->descriptor_status = DescriptorStatus::computing;
    descriptor_job_ = std::make_unique<DescriptorJob>();
    descriptor_job_->shape_id = id;
    descriptor_job_->generation = generation_;
    descriptor_job_->name = s->name();
    DescriptorOptions options;
    options.signature = state_.params.signature_options();
    options.signature.components = false;
    auto cancel = descriptor_job_->cancel;
    auto progress = descriptor_job_->progress;
    options.progress = [cancel, progress](double fraction) {
      progress->store(fraction);
      return !cancel->load();
    };
    connect(&descriptor_job_->watcher, &QFutureWatcher<DescriptorJobResult>::finished, this,
            &Session::descriptor_job_finished);
    // The job keeps the mesh and its solver alive (released solver first) even if the shape
    // is closed meanwhile.
    struct Held {
      std::shared_ptr<const Mesh> mesh;
      std::shared_ptr<const GeodesicSolver> solver;
    };
    descriptor_job_->watcher.setFuture(
        QtConcurrent::run([held = Held{s->mesh, s->solver}, options, dir = cache_dir_,
                           cancel]() -> DescriptorJobResult {
          DescriptorJobResult result;
          try {
            result.descriptors =
                std::make_shared<const Descriptors>(cached_descriptors(*held.solver, options, dir));
            if (cancel->load()) result = DescriptorJobResult{nullptr, "", true};
          } catch (const Cancelled&) {
            result.cancelled = true;
          } catch (const std::exception& e) {
            result.error = e.what();
          }
          return result;
        }));
    progress_timer_.start();
    emit shapes_changed();
    emit descriptor_progress(0.0, QString::fromStdString(descriptor_job_->name),
                             static_cast<int>(queue_.size()));
    return;
  }
  progress_timer_.stop();
  emit descriptors_idle();
}

void Session::poll_progress() {
  if (descriptor_job_)
    emit descriptor_progress(descriptor_job_->progress->load(),
                             QString::fromStdString(descriptor_job_->name),
                             static_cast<int>(queue_.size()));
}

void Session::descriptor_job_finished() {
  std::unique_ptr<DescriptorJob> job = std::move(descriptor_job_);
  const DescriptorJobResult result = job->watcher.result();
  ViewerShape* s = shape_by_id(job->shape_id);
  if (s && job->generation == generation_) {
    if (result.descriptors) {
      s->descriptors = result.descriptors;
      s->descriptor_status = DescriptorStatus::ready;
      recompute_heatmaps();
      refresh_scene();
      emit changed();
    } else if (result.cancelled) {
      s->descriptor_status = DescriptorStatus::cancelled;
      emit message(QString::fromStdString("descriptors of " + s->name() + " cancelled"));
    } else {
      s->descriptor_status = DescriptorStatus::failed;
      s->descriptor_error = result.error;
      emit error(QString::fromStdString("descriptors of " + s->name() + ": " + result.error));
    }
  } else if (s && s->descriptor_status == DescriptorStatus::computing) {
    s->descriptor_status = DescriptorStatus::queued;  // superseded by new options; re-queued
  }
  emit shapes_changed();
  start_next_descriptor_job();
}

}  // namespace gics::viewer
