// SPDX-License-Identifier: MIT
// Private to the Session's files (session*.cpp): the records of its background jobs — the
// source, geodesic paths, descriptors, crest lines, soft maps — each created and finished in its
// own file, and the colour the source is drawn in.
#pragma once

#include "session.h"

#include "gics/core/applications/crest_lines.h"
#include "gics/core/applications/soft_map.h"
#include "gics/core/signature/descriptors.h"

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QTimer>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gics::viewer {

inline const render::Rgba kSourceColor = app::kSourceMarkerColor;

/// The descriptor options of the viewer's parameters (session_descriptors.cpp): no component
/// counts, and exact solves one source a batch, so that a cancel waits for one source a thread.
DescriptorOptions descriptor_options(const ViewerParams& params);

/// A source's field, signature and curves, or why they could not be computed.
struct SourceJobResult {
  std::optional<SourceState> state;
  std::string error;
};

/// One source being computed off the UI thread; the newest request waits in `pending` (only the
/// last one counts, so fast clicks do not queue solves).
struct Session::SourceJob {
  SourceRequest request;
  QElapsedTimer timer;
  QFutureWatcher<SourceJobResult> watcher;
};

/// One geodesic path (session_paths.cpp): an exact solve from the request's `from` and the path
/// traced back from `to`.
struct PathJobResult {
  GeodesicPath path;
  std::shared_ptr<const ExactSolver> solver;  ///< the one it used (built when the shape had none)
  std::string error;
  bool cancelled = false;
  double seconds = 0.0;
};

struct Session::PathJob {
  PathRequest request;
  std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
  QFutureWatcher<PathJobResult> watcher;
};

struct DescriptorJobResult {
  std::shared_ptr<const Descriptors> descriptors;
  std::shared_ptr<const SampledTarget> sampled;  ///< instead, on big shapes
  std::string error;
  bool cancelled = false;
};

struct Session::DescriptorJob {
  std::uint64_t shape_id = 0;
  std::uint64_t generation = 0;
  std::string name;
  std::string key;      ///< the descriptor cache key of its parameters
  bool cached = false;  ///< a read of the disk cache, not a computation
  QElapsedTimer timer;
  std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
  std::shared_ptr<std::atomic<double>> progress = std::make_shared<std::atomic<double>>(0.0);
  QFutureWatcher<DescriptorJobResult> watcher;
};

/// The refinement of one shape's sampled heatmap for one source (heatmap token): the
/// descriptors of the best samples' cells, off the UI thread, cancelled by the next source.
struct RefineJobResult {
  Eigen::VectorXd heatmap;
  std::string error;
  bool cancelled = false;
  double seconds = 0.0;
};

struct Session::RefineJob {
  std::uint64_t shape_id = 0;
  std::uint64_t token = 0;
  std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
  QFutureWatcher<RefineJobResult> watcher;
};

/// Seconds an exact all-vertex descriptor computation would take, per shape, from the time of
/// its first sources.
struct Session::EstimateJob {
  QFutureWatcher<std::vector<std::pair<std::uint64_t, double>>> watcher;
};

struct CrestShapeResult {
  std::uint64_t shape_id = 0;
  std::shared_ptr<const CrestLines> lines;
  std::vector<Signature> signatures;
  std::string error;
};

struct CrestJobResult {
  std::vector<CrestShapeResult> shapes;
  bool cancelled = false;
};

struct Session::CrestJob {
  std::uint64_t generation = 0;
  std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
  QFutureWatcher<CrestJobResult> watcher;
};

struct SoftMapJobResult {
  std::shared_ptr<const SoftMap> map;
  std::string error;
  bool cancelled = false;
  double seconds = 0.0;
};

struct Session::SoftMapJob {
  std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
  /// 0–0.5: the compatibility matrix, 0.5–1: the Sinkhorn iterations (of max_iterations)
  std::shared_ptr<std::atomic<double>> progress = std::make_shared<std::atomic<double>>(0.0);
  QTimer timer;  // reports progress to the status bar
  QFutureWatcher<SoftMapJobResult> watcher;
};

}  // namespace gics::viewer
