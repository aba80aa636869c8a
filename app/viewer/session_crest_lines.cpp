// SPDX-License-Identifier: MIT
// The Session's crest-line job (ridges, valleys and their curve signatures, every shape in one
// cancellable job) and curve matching against the curve query.
#include "session.h"

#include "session_jobs.h"

#include "gics/core/signature/curve_signature.h"

#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <limits>

namespace gics::viewer {
namespace {

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

bool Session::crest_lines_busy() const {
  return crest_job_ != nullptr;
}

void Session::clear_crest_lines() {
  ++crest_generation_;
  if (crest_job_) crest_job_->cancel->store(true);
  for (ViewerShape& s : state_.shapes) {
    s.crest_lines.reset();
    s.crest_signatures.clear();
    s.crest_distances.resize(0);
    s.crest_best = -1;
  }
  if (state_.curve_query && state_.curve_query->line >= 0) state_.curve_query.reset();
}

void Session::cancel_crest_lines() {
  if (!crest_job_) return;
  crest_job_->cancel->store(true);
  crest_again_ = false;
}

void Session::compute_crest_lines() {
  if (crest_job_) {
    crest_again_ = true;
    return;
  }
  struct Input {
    std::uint64_t id;
    std::shared_ptr<const Mesh> mesh;
    std::shared_ptr<const GeodesicSolver> solver;
  };
  std::vector<Input> inputs;
  for (const ViewerShape& s : state_.shapes)
    if (!s.crest_lines && s.solver) inputs.push_back({s.id(), s.mesh, s.solver});
  if (inputs.empty()) return;
  crest_job_ = std::make_unique<CrestJob>();
  crest_job_->generation = crest_generation_;
  auto cancel = crest_job_->cancel;
  const CrestLineOptions crest = state_.params.crest_options();
  const SignatureOptions signature = state_.params.signature_options();
  connect(&crest_job_->watcher, &QFutureWatcher<CrestJobResult>::finished, this,
          &Session::crest_job_finished);
  crest_job_->watcher.setFuture(
      QtConcurrent::run([inputs, crest, signature, cancel]() -> CrestJobResult {
        CrestJobResult result;
        const Progress progress = [cancel](double) { return !cancel->load(); };
        for (const Input& in : inputs) {
          if (cancel->load()) return CrestJobResult{{}, true};
          CrestShapeResult r;
          r.shape_id = in.id;
          try {
            auto lines = std::make_shared<CrestLines>(crest_lines(*in.mesh, crest));
            std::vector<SurfacePolyline> curves;
            for (const CrestLine& l : lines->lines) curves.push_back(l.polyline());
            r.signatures = curve_signatures(*in.solver, curves, signature, progress);
            r.lines = std::move(lines);
          } catch (const Cancelled&) {
            return CrestJobResult{{}, true};
          } catch (const std::exception& e) {
            r.error = e.what();
          }
          result.shapes.push_back(std::move(r));
        }
        if (cancel->load()) return CrestJobResult{{}, true};
        return result;
      }));
  emit message("computing crest lines…");
}

void Session::crest_job_finished() {
  std::unique_ptr<CrestJob> job = std::move(crest_job_);
  const CrestJobResult result = job->watcher.result();
  if (result.cancelled) {
    emit message("crest lines cancelled");
  } else if (job->generation == crest_generation_) {
    int lines = 0;
    for (const CrestShapeResult& r : result.shapes) {
      ViewerShape* s = shape_by_id(r.shape_id);
      if (!s) continue;
      if (!r.error.empty()) {
        emit error(QString::fromStdString("crest lines of " + s->name() + ": " + r.error));
        continue;
      }
      s->crest_lines = r.lines;
      s->crest_signatures = r.signatures;
      lines += static_cast<int>(r.lines->lines.size());
    }
    const QString matches = recompute_curve_matches();
    emit message(QString("crest lines: %1 on %2 shape%3")
                     .arg(lines)
                     .arg(result.shapes.size())
                     .arg(result.shapes.size() == 1 ? "" : "s") +
                 (matches.isEmpty() ? QString() : "; " + matches));
    refresh_scene();
    emit changed();
  }
  const bool again =
      crest_again_ || (job->generation != crest_generation_ && state_.params.show_crest_lines);
  crest_again_ = false;
  job.reset();
  emit crest_lines_finished();
  if (again && state_.params.show_crest_lines) compute_crest_lines();
}

int Session::crest_line_near(std::size_t shape, const Eigen::Vector3d& p) const {
  if (shape >= state_.shapes.size() || !state_.shapes[shape].crest_lines) return -1;
  const ViewerShape& s = state_.shapes[shape];
  double best = 2.0 * s.mesh->mean_edge_length();
  int found = -1;
  const std::vector<CrestLine>& lines = s.crest_lines->lines;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<Eigen::Vector3d>& q = lines[i].positions;
    for (std::size_t k = 0; k + 1 < q.size(); ++k)
      if (const double d = point_segment_distance(p, q[k], q[k + 1]); d < best) {
        best = d;
        found = static_cast<int>(i);
      }
    if (q.size() == 1 && (p - q[0]).norm() < best) {
      best = (p - q[0]).norm();
      found = static_cast<int>(i);
    }
  }
  return found;
}

bool Session::select_curve(std::size_t shape, int line) {
  if (shape >= state_.shapes.size()) return false;
  const ViewerShape& s = state_.shapes[shape];
  if (!s.crest_lines || line < 0 || line >= static_cast<int>(s.crest_lines->lines.size()) ||
      line >= static_cast<int>(s.crest_signatures.size()))
    return false;
  const CrestLine& l = s.crest_lines->lines[static_cast<std::size_t>(line)];
  const std::string label =
      s.name() + " " + std::string(to_string(l.type)) + " " + std::to_string(line);
  // Once the source is computed, the query is the crest line itself (its own signature).
  const std::uint64_t id = s.id();
  return request_source(shape, l.source(), label, [this, id, line, label] {
    const ViewerShape* owner = shape_by_id(id);
    if (!owner || line >= static_cast<int>(owner->crest_signatures.size())) return;
    state_.curve_query =
        CurveQuery{id, line, label, owner->crest_signatures[static_cast<std::size_t>(line)]};
  });
}

QString Session::recompute_curve_matches() {
  QStringList report;
  for (ViewerShape& s : state_.shapes) {
    s.crest_distances.resize(0);
    s.crest_best = -1;
    if (!state_.curve_query || !s.crest_lines || s.crest_signatures.empty()) continue;
    const std::vector<Signature> query = {state_.curve_query->signature};
    try {
      s.crest_distances = signature_distance_matrix(query, s.crest_signatures).row(0).transpose();
    } catch (const std::exception& e) {
      emit error(QString::fromStdString("curve matching on " + s.name() + ": " + e.what()));
      continue;
    }
    const bool own = s.id() == state_.curve_query->shape_id;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < s.crest_distances.size(); ++i) {
      if (own && i == state_.curve_query->line) continue;
      if (s.crest_distances[i] < best) {
        best = s.crest_distances[i];
        s.crest_best = static_cast<int>(i);
      }
    }
    if (s.crest_best >= 0)
      report << QString("%1: line %2, D_GICS %3")
                    .arg(QString::fromStdString(s.name()))
                    .arg(s.crest_best)
                    .arg(best, 0, 'g', 4);
  }
  curve_matches_ = report.isEmpty() ? QString() : "best curve matches: " + report.join("; ");
  return curve_matches_;
}

}  // namespace gics::viewer
