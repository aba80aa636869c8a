// SPDX-License-Identifier: MIT
// The Session's descriptor jobs: all-vertex GICS descriptors of each shape in the background,
// read from or written to the disk cache; on big shapes those of farthest-point samples, a
// coarse eighth of them first so that a heatmap shows early. Shapes are scheduled for the user:
// smallest first, those already in the disk cache (or in memory, for earlier parameters) at
// once, the others concurrently up to one per core; each can be cancelled on its own.
#include "session.h"

#include "session_jobs.h"

#include "gics/core/signature/descriptor_io.h"

#include <QElapsedTimer>
#include <QMetaObject>
#include <QThread>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <filesystem>

namespace gics::viewer {

DescriptorOptions descriptor_options(const ViewerParams& params) {
  DescriptorOptions options;
  options.signature = params.signature_options();
  options.signature.components = false;
  // Exact solves take tens of milliseconds to seconds each: batches of one source, so that a
  // cancel waits for one source per thread, not for 32.
  if (params.method == Method::exact) options.batch = 1;
  return options;
}

int Session::map_samples_of(const ViewerShape& s) const {
  const int n = s.mesh->n_vertices();
  if (map_samples_ < 0) return default_map_samples(n);
  return map_samples_ > 0 && map_samples_ < n ? map_samples_ : 0;
}

std::filesystem::path Session::descriptor_cache_file(const ViewerShape& s) const {
  const SignatureOptions options = state_.params.signature_options();
  const int samples = map_samples_of(s);
  return samples > 0
             ? sampled_cache_path(cache_dir_, *s.mesh, options, state_.params.method, samples)
             : descriptor_cache_path(cache_dir_, *s.mesh, options, state_.params.method);
}

std::string Session::descriptor_key(const ViewerShape& s) const {
  return descriptor_cache_file(s).filename().string();
}

bool Session::descriptors_busy() const {
  return !descriptor_jobs_.empty() || !queue_.empty();
}

void Session::queue_descriptors(ViewerShape& s) {
  if (s.has_descriptors() || !s.solver) return;
  if (std::find(queue_.begin(), queue_.end(), s.id()) != queue_.end()) return;
  for (const auto& job : descriptor_jobs_)
    if (job->shape_id == s.id() && job->generation == generation_) return;
  // Computed earlier for these parameters: back at once.
  const std::string key = descriptor_key(s);
  for (const DescriptorMemo& m : s.descriptor_memo)
    if (m.key == key) {
      s.descriptors = m.all;
      s.sampled = m.sampled;
      s.sampled_final = m.sampled != nullptr;
      s.descriptor_status = DescriptorStatus::ready;
      return;
    }
  s.descriptor_fraction = 0.0;
  s.descriptor_seconds_left = -1.0;
  if (state_.params.method == Method::exact && !exact_confirmed_) {
    s.descriptor_status = DescriptorStatus::awaiting;  // start_next_descriptor_job estimates
    return;
  }
  s.descriptor_status = DescriptorStatus::queued;
  queue_.push_back(s.id());
}

void Session::confirm_exact_descriptors() {
  exact_confirmed_ = true;
  for (ViewerShape& s : state_.shapes)
    if (s.descriptor_status == DescriptorStatus::awaiting) queue_descriptors(s);
  emit shapes_changed();
  start_next_descriptor_job();
}

void Session::decline_exact_descriptors() {
  for (ViewerShape& s : state_.shapes)
    if (s.descriptor_status == DescriptorStatus::awaiting)
      s.descriptor_status = DescriptorStatus::missing;
  // Back to the method before exact, whose descriptors are still in memory: its heatmaps
  // return at once instead of "exact descriptors missing" on every shape.
  if (state_.params.method == Method::exact && method_before_exact_ != Method::exact) {
    ViewerParams p = state_.params;
    p.method = method_before_exact_;
    set_params(p);
    const std::string_view name = to_string(p.method);
    emit message(QString("exact declined: back to %1")
                     .arg(QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size()))));
  }
  emit shapes_changed();
}

void Session::start_exact_estimate() {
  if (estimate_job_) return;
  struct Probe {
    std::uint64_t id;
    std::shared_ptr<const Mesh> mesh;
    std::shared_ptr<const GeodesicSolver> solver;
    int fields;  // one per vertex, or per sample
  };
  std::vector<Probe> probes;
  for (const ViewerShape& s : state_.shapes)
    if (s.descriptor_status == DescriptorStatus::awaiting && s.solver &&
        s.descriptor_seconds_left < 0.0)  // not measured yet
      probes.push_back({s.id(), s.mesh, s.solver,
                        map_samples_of(s) > 0 ? map_samples_of(s) : s.mesh->n_vertices()});
  if (probes.empty()) return;
  estimate_job_ = std::make_unique<EstimateJob>();
  connect(&estimate_job_->watcher, &QFutureWatcher<void>::finished, this, [this] {
    const auto estimates = estimate_job_->watcher.result();
    estimate_job_.reset();
    QStringList parts;
    for (const auto& [id, seconds] : estimates)
      if (ViewerShape* s = shape_by_id(id);
          s && s->descriptor_status == DescriptorStatus::awaiting) {
        s->descriptor_seconds_left = seconds;
        parts << QString("%1 about %2")
                     .arg(QString::fromStdString(s->name()),
                          QString::fromStdString(format_duration(seconds)));
      }
    emit shapes_changed();
    if (!parts.isEmpty())
      emit exact_estimate_ready(
          QString("Exact descriptors (one exact field per vertex, or per sample on shapes of "
                  "%3 vertices or more) would take %1 on %2 cores. Heat geodesics take seconds. "
                  "Compute the exact ones now?")
              .arg(parts.join(", "))
              .arg(max_descriptor_jobs_)
              .arg(kSampledMapFrom));
    start_exact_estimate();  // shapes opened while this one measured
  });
  const int threads = max_descriptor_jobs_;
  estimate_job_->watcher.setFuture(QtConcurrent::run(&descriptor_pool_, [probes, threads] {
    // Two sources apart on each shape: their mean time, times the fields, over the cores.
    std::vector<std::pair<std::uint64_t, double>> out;
    for (const Probe& p : probes) {
      const int n = p.mesh->n_vertices();
      QElapsedTimer timer;
      timer.start();
      int solved = 0;
      for (const int v : {0, n / 2}) {
        try {
          (void)p.solver->solve(Source::vertex(v));
          ++solved;
        } catch (const std::exception&) {
        }
      }
      const double per_source =
          static_cast<double>(timer.nsecsElapsed()) * 1e-9 / std::max(1, solved);
      out.emplace_back(p.id, per_source * p.fields / std::max(1, threads));
    }
    return out;
  }));
}

void Session::compute_missing_descriptors() {
  for (ViewerShape& s : state_.shapes)
    if (!s.has_descriptors() && s.descriptor_status != DescriptorStatus::computing)
      queue_descriptors(s);
  recompute_heatmaps();
  refresh_scene();
  emit shapes_changed();
  start_next_descriptor_job();
}

void Session::cancel_descriptors() {
  for (ViewerShape& s : state_.shapes) cancel_descriptors(s.id());
}

void Session::cancel_descriptors(std::uint64_t id) {
  ViewerShape* s = shape_by_id(id);
  const bool queued = std::erase(queue_, id) > 0;
  bool running = false;
  for (const auto& job : descriptor_jobs_)
    if (job->shape_id == id) {
      job->cancel->store(true);  // the solver stops after its current source
      running = true;
    }
  const bool awaiting = s && s->descriptor_status == DescriptorStatus::awaiting;
  if (s && (queued || running || awaiting)) {
    s->descriptor_status = DescriptorStatus::cancelled;
    s->descriptor_seconds_left = -1.0;
    emit message(QString::fromStdString("descriptors of " + s->name() + " cancelled"));
  }
  emit shapes_changed();
  start_next_descriptor_job();
}

void Session::start_next_descriptor_job() {
  // Smallest first: a 3k-vertex shape does not wait behind a 44k one.
  std::stable_sort(queue_.begin(), queue_.end(), [this](std::uint64_t a, std::uint64_t b) {
    const ViewerShape* sa = shape_by_id(a);
    const ViewerShape* sb = shape_by_id(b);
    return (sa ? sa->mesh->n_vertices() : 0) < (sb ? sb->mesh->n_vertices() : 0);
  });
  // Shapes in the disk cache only read a file: they start whatever runs.
  for (std::size_t i = 0; i < queue_.size();) {
    ViewerShape* s = shape_by_id(queue_[i]);
    std::error_code ec;
    if (s && s->solver && std::filesystem::is_regular_file(descriptor_cache_file(*s), ec)) {
      queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(i));
      start_descriptor_job(*s);
    } else {
      ++i;
    }
  }
  int computing = 0;
  for (const auto& job : descriptor_jobs_) computing += job->cached ? 0 : 1;
  while (computing < max_descriptor_jobs_ && !queue_.empty()) {
    ViewerShape* s = shape_by_id(queue_.front());
    queue_.erase(queue_.begin());
    if (!s || s->has_descriptors() || !s->solver) continue;
    start_descriptor_job(*s);
    ++computing;
  }
  if (std::any_of(state_.shapes.begin(), state_.shapes.end(), [](const ViewerShape& s) {
        return s.descriptor_status == DescriptorStatus::awaiting;
      }))
    start_exact_estimate();
  if (descriptor_jobs_.empty()) {
    progress_timer_.stop();
    emit descriptors_idle();
  }
}

void Session::start_descriptor_job(ViewerShape& s) {
  s.descriptor_status = DescriptorStatus::computing;
  s.descriptor_fraction = 0.0;
  s.descriptor_seconds_left = -1.0;
  auto job = std::make_unique<DescriptorJob>();
  job->shape_id = s.id();
  job->generation = generation_;
  job->name = s.name();
  job->key = descriptor_key(s);
  std::error_code ec;
  job->cached = std::filesystem::is_regular_file(descriptor_cache_file(s), ec);
  job->timer.start();
  DescriptorOptions options = descriptor_options(state_.params);
  auto cancel = job->cancel;
  auto progress = job->progress;
  options.progress = [cancel, progress](double fraction) {
    progress->store(fraction);
    return !cancel->load();
  };
  DescriptorJob* raw = job.get();
  connect(&job->watcher, &QFutureWatcher<DescriptorJobResult>::finished, this,
          [this, raw] { descriptor_job_finished(raw); });
  // The job keeps the mesh and its solver alive even if the shape is closed meanwhile.
  struct Held {
    std::shared_ptr<const Mesh> mesh;
    std::shared_ptr<const GeodesicSolver> solver;
  };
  const int samples = map_samples_of(s);
  const bool cached = job->cached;
  const std::uint64_t id = s.id(), generation = generation_;
  job->watcher.setFuture(QtConcurrent::run(
      &descriptor_pool_,
      [this, held = Held{s.mesh, s.solver}, options, dir = cache_dir_, cancel, samples, cached, id,
       generation]() -> DescriptorJobResult {
        DescriptorJobResult result;
        try {
          if (samples == 0) {
            result.descriptors =
                std::make_shared<const Descriptors>(cached_descriptors(*held.solver, options, dir));
          } else {
            // An eighth of the samples first (farthest points are nested: they are the first
            // of the final ones, whose rows they give), shown while the rest compute.
            std::shared_ptr<const SampledTarget> coarse;
            const int first = std::max(1, samples / 8);
            const double share = static_cast<double>(first) / samples;
            DescriptorOptions o = options;
            if (!cached) {
              o.progress = [&options, share](double f) { return options.progress(share * f); };
              coarse = std::make_shared<const SampledTarget>(
                  cached_sample_target(*held.solver, {.samples = first}, o, {}));
              // Delivered on the UI thread; dropped by Qt if the session is gone by then.
              QMetaObject::invokeMethod(
                  this,
                  [this, id, generation, coarse] { coarse_samples_ready(id, generation, coarse); },
                  Qt::QueuedConnection);
              o.progress = [&options, share](double f) {
                return options.progress(share + (1.0 - share) * f);
              };
            }
            result.sampled = std::make_shared<const SampledTarget>(
                cached_sample_target(*held.solver, {.samples = samples}, o, dir,
                                     coarse ? &coarse->descriptors : nullptr));
          }
          if (cancel->load()) result = DescriptorJobResult{nullptr, nullptr, "", true};
        } catch (const Cancelled&) {
          result.cancelled = true;
        } catch (const std::exception& e) {
          result.error = e.what();
        }
        return result;
      }));
  descriptor_jobs_.push_back(std::move(job));
  progress_timer_.start();
  emit shapes_changed();
  poll_progress();
}

void Session::poll_progress() {
  if (descriptor_jobs_.empty()) return;
  double sum = 0.0;
  QStringList names;
  for (const auto& job : descriptor_jobs_) {
    const double f = job->progress->load();
    sum += f;
    names << QString::fromStdString(job->name);
    if (ViewerShape* s = shape_by_id(job->shape_id); s && job->generation == generation_) {
      s->descriptor_fraction = f;
      // From the rate so far, once it means something (5% done or 3 s in).
      const double elapsed = static_cast<double>(job->timer.elapsed()) / 1000.0;
      s->descriptor_seconds_left =
          f > 0.0 && (f >= 0.05 || elapsed >= 3.0) ? elapsed * (1.0 - f) / f : -1.0;
    }
  }
  emit descriptor_progress(sum / static_cast<double>(descriptor_jobs_.size()), names.join(", "),
                           static_cast<int>(queue_.size()));
  emit shape_progress();
}

void Session::descriptor_job_finished(DescriptorJob* finished) {
  auto it = std::find_if(descriptor_jobs_.begin(), descriptor_jobs_.end(),
                         [finished](const auto& j) { return j.get() == finished; });
  if (it == descriptor_jobs_.end()) return;
  std::unique_ptr<DescriptorJob> job = std::move(*it);
  descriptor_jobs_.erase(it);
  const DescriptorJobResult result = job->watcher.result();
  ViewerShape* s = shape_by_id(job->shape_id);
  const bool current = s && job->generation == generation_;
  if (s && (result.descriptors || result.sampled)) {
    // Kept for its parameters even when they changed meanwhile: going back is then instant.
    auto& memo = s->descriptor_memo;
    std::erase_if(memo, [&](const DescriptorMemo& e) { return e.key == job->key; });
    memo.push_back({job->key, result.descriptors, result.sampled});
    if (memo.size() > kDescriptorMemo) memo.erase(memo.begin());
  }
  if (current && s->descriptor_status == DescriptorStatus::computing) {
    if (result.descriptors || result.sampled) {
      s->descriptors = result.descriptors;
      s->sampled = result.sampled;
      s->sampled_final = result.sampled != nullptr;
      s->descriptor_status = DescriptorStatus::ready;
      s->descriptor_seconds_left = -1.0;
      const double seconds = static_cast<double>(job->timer.elapsed()) / 1000.0;
      emit message(result.sampled ? QString("descriptors of %1: %2 samples ready (%3 s)")
                                        .arg(QString::fromStdString(s->name()))
                                        .arg(result.sampled->samples.size())
                                        .arg(seconds, 0, 'f', 1)
                                  : QString("descriptors of %1 ready (%2 s)")
                                        .arg(QString::fromStdString(s->name()))
                                        .arg(seconds, 0, 'f', 1));
      recompute_heatmaps(s->id());
      refresh_scene();
      emit changed();
    } else {
      s->descriptor_status =
          result.cancelled ? DescriptorStatus::cancelled : DescriptorStatus::failed;
      if (!result.cancelled) {
        s->descriptor_error = result.error;
        emit error(QString::fromStdString("descriptors of " + s->name() + ": " + result.error));
      }
      if (s->sampled) {  // the coarse first samples go with the job: nothing partial stays
        s->sampled.reset();
        recompute_heatmaps(s->id());
        refresh_scene();
        emit changed();
      }
    }
  }
  emit shapes_changed();
  start_next_descriptor_job();
}

void Session::coarse_samples_ready(std::uint64_t shape_id, std::uint64_t generation,
                                   std::shared_ptr<const SampledTarget> coarse) {
  ViewerShape* s = shape_by_id(shape_id);
  if (!s || generation != generation_ || s->descriptor_status != DescriptorStatus::computing ||
      s->has_descriptors())
    return;
  s->sampled = std::move(coarse);
  s->sampled_final = false;
  emit message(QString("%1: heatmap from its first %2 of %3 samples while the rest compute")
                   .arg(QString::fromStdString(s->name()))
                   .arg(s->sampled->samples.size())
                   .arg(map_samples_of(*s)));
  recompute_heatmaps(s->id());
  refresh_scene();
  emit changed();
}

}  // namespace gics::viewer
