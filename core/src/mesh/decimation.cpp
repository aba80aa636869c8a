// SPDX-License-Identifier: MIT
#include "gics/core/mesh/decimation.h"

#include "gics/core/mesh/mesh_build.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <tbb/parallel_for.h>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <charconv>
#include <limits>
#include <numeric>
#include <string>

namespace gics {
namespace {

/// The most decimate()'s progress reports before it is done.
constexpr double kBeforeDone = 0.999;

/// A binary decimater module that allows every collapse, so that the decimation is unchanged,
/// and polls the progress every kPeriod collapse evaluations (the decimater evaluates every
/// halfedge out of every vertex to set up its queue, then those around each collapse: a few ms)
/// with the fraction of the planned collapses done, throwing Cancelled when it returns false.
/// Unwinding through the decimater is safe: it holds its queue and its properties in RAII
/// members, an evaluation never interrupts a collapse, and the mesh is our copy, dropped.
class ModProgress : public OpenMesh::Decimater::ModBaseT<TriMesh> {
 public:
  using Handle = OpenMesh::Decimater::ModHandleT<ModProgress>;
  static constexpr int kPeriod = 4096;

  explicit ModProgress(TriMesh& mesh) : ModBaseT<TriMesh>(mesh, true) {}

  const std::string& name() const override { return name_; }

  /// `progress` (not empty, outliving the decimation) for `planned` collapses.
  void watch(const Progress& progress, int planned) {
    progress_ = &progress;
    planned_ = std::max(planned, 1);
  }

  float collapse_priority(const CollapseInfo& /*ci*/) override {
    if (--countdown_ == 0) {
      countdown_ = kPeriod;
      const double done = static_cast<double>(collapses_) / static_cast<double>(planned_);
      if (!(*progress_)(std::min(kBeforeDone, done))) throw Cancelled();
    }
    return static_cast<float>(LEGAL_COLLAPSE);
  }

  void postprocess_collapse(const CollapseInfo& /*ci*/) override { ++collapses_; }

 private:
  const std::string name_ = "Progress";
  const Progress* progress_ = nullptr;
  int planned_ = 1, countdown_ = kPeriod, collapses_ = 0;
};

/// Exact nearest neighbours among the rows of P by a k-d tree (Bentley 1975): the answer of
/// comparing (P.row(j) − p).squaredNorm() over every j, lowest j among equal values. A subtree
/// beyond a splitting plane at (rounded) squared distance δ from p is skipped only when
/// δ > best: rounding is monotone, so each of its points is at a computed squared distance of at
/// least δ, and can neither beat nor tie the best.
class NearestPoint {
 public:
  /// `progress` (may be empty) is polled with 0 at every subtree of 4096 or more points, so that
  /// a cancel does not wait for the whole build (half a second for 700k points).
  NearestPoint(const Eigen::MatrixX3d& P, const Progress& progress)
      : P_(P), ids_(static_cast<size_t>(P.rows())), progress_(progress) {
    std::iota(ids_.begin(), ids_.end(), 0);
    if (!ids_.empty()) build(0, static_cast<int>(ids_.size()));
  }

  /// The nearest row to p (lowest id among ties); 0 when P has no rows.
  int operator()(const Eigen::RowVector3d& p) const {
    Best best;
    if (!nodes_.empty()) search(0, p, best);
    return best.id;
  }

 private:
  static constexpr int kLeaf = 8;
  struct Node {
    int begin = 0, end = 0;  ///< its points: ids_[begin, end)
    int axis = -1;           ///< -1 for a leaf
    double split = 0.0;      ///< left points have P(id, axis) <= split, right ones >= split
    int left = -1, right = -1;
  };
  struct Best {
    double d = std::numeric_limits<double>::infinity();
    int id = 0;
  };

  int build(int begin, int end) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back({begin, end});
    if (end - begin <= kLeaf) return index;
    if (progress_ && end - begin >= 4096 && !progress_(0.0)) throw Cancelled();
    Eigen::RowVector3d lo = P_.row(ids_[static_cast<size_t>(begin)]), hi = lo;
    for (int k = begin + 1; k < end; ++k) {
      lo = lo.cwiseMin(P_.row(ids_[static_cast<size_t>(k)]));
      hi = hi.cwiseMax(P_.row(ids_[static_cast<size_t>(k)]));
    }
    Eigen::Index axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(ids_.begin() + begin, ids_.begin() + mid, ids_.begin() + end,
                     [&](int a, int b) { return P_(a, axis) < P_(b, axis); });
    const double split = P_(ids_[static_cast<size_t>(mid)], axis);
    const int left = build(begin, mid), right = build(mid, end);
    Node& node = nodes_[static_cast<size_t>(index)];  // after the pushes that may move it
    node.axis = static_cast<int>(axis);
    node.split = split;
    node.left = left;
    node.right = right;
    return index;
  }

  void search(int index, const Eigen::RowVector3d& p, Best& best) const {
    const Node& node = nodes_[static_cast<size_t>(index)];
    if (node.axis < 0) {
      for (int k = node.begin; k < node.end; ++k) {
        const int id = ids_[static_cast<size_t>(k)];
        const double d = (P_.row(id) - p).squaredNorm();
        if (d < best.d || (d == best.d && id < best.id)) best = {d, id};
      }
      return;
    }
    const double diff = p[node.axis] - node.split;
    search(diff <= 0.0 ? node.left : node.right, p, best);
    if (diff * diff <= best.d) search(diff <= 0.0 ? node.right : node.left, p, best);
  }

  const Eigen::MatrixX3d& P_;
  std::vector<int> ids_;
  std::vector<Node> nodes_;
  const Progress& progress_;
};

}  // namespace

Decimation decimate(const Mesh& mesh, int target_vertices, const DecimationOptions& options) {
  if (target_vertices < 4)
    throw InvalidArgument("decimate: the target vertex count must be at least 4 (got " +
                          std::to_string(target_vertices) + ")");
  const Progress& progress = options.progress;
  if (progress && !progress(0.0)) throw Cancelled();
  if (target_vertices >= mesh.n_vertices()) {
    std::vector<int> identity(static_cast<size_t>(mesh.n_vertices()));
    std::iota(identity.begin(), identity.end(), 0);
    if (progress && !progress(1.0)) throw Cancelled();
    return {mesh, std::move(identity)};
  }
  TriMesh m = mesh.halfedges();
  m.request_vertex_status();
  m.request_edge_status();
  m.request_halfedge_status();
  m.request_face_status();
  m.request_face_normals();
  m.update_face_normals();
  OpenMesh::VPropHandleT<int> original;  // survives garbage collection with its vertex
  m.add_property(original);
  for (const auto v : m.vertices()) m.property(original, v) = v.idx();

  {
    using Decimater = OpenMesh::Decimater::DecimaterT<TriMesh>;
    Decimater decimater(m);
    OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.module(quadric).unset_max_err();
    OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle flips;
    if (options.prevent_normal_flips) decimater.add(flips);
    ModProgress::Handle polling;
    if (progress) {
      decimater.add(polling);
      decimater.module(polling).watch(progress, mesh.n_vertices() - target_vertices);
    }
    if (!decimater.initialize()) throw InternalError("decimate: OpenMesh decimater set-up failed");
    decimater.decimate_to(static_cast<size_t>(target_vertices));
  }
  m.garbage_collection();

  // OpenMesh's garbage collection fills holes from the end; renumber the survivors in their
  // original order instead, so that low-res ids ascend with high-res ids.
  std::vector<int> map;
  for (const auto v : m.vertices()) map.push_back(m.property(original, v));
  std::vector<int> order(map.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return map[a] < map[b]; });
  std::vector<int> new_id(map.size());
  for (size_t k = 0; k < order.size(); ++k)
    new_id[static_cast<size_t>(order[k])] = static_cast<int>(k);
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(m.n_vertices()), 3);
  std::vector<int> sorted_map(map.size());
  for (const auto v : m.vertices()) {
    const auto& p = m.point(v);
    const int k = new_id[static_cast<size_t>(v.idx())];
    V.row(k) << p[0], p[1], p[2];
    sorted_map[static_cast<size_t>(k)] = map[static_cast<size_t>(v.idx())];
  }
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(m.n_faces()), 3);
  for (const auto f : m.faces()) {
    int c = 0;
    for (const auto v : f.vertices()) F(f.idx(), c++) = new_id[static_cast<size_t>(v.idx())];
  }
  Decimation out{make_mesh(V, F, "decimated mesh"), std::move(sorted_map)};
  if (progress && !progress(1.0)) throw Cancelled();
  return out;
}

std::vector<int> nearest_vertex_map(const Mesh& low, const Mesh& high, const Progress& progress) {
  constexpr int kBlock = 4096;  // vertices of `low` between two calls of the progress
  if (progress && !progress(0.0)) throw Cancelled();
  const NearestPoint nearest(high.V(), progress);
  std::vector<int> map(static_cast<size_t>(low.n_vertices()));
  for (int first = 0; first < low.n_vertices(); first += kBlock) {
    if (first > 0 && progress &&
        !progress(static_cast<double>(first) / static_cast<double>(low.n_vertices())))
      throw Cancelled();
    tbb::parallel_for(first, std::min(first + kBlock, low.n_vertices()),
                      [&](int k) { map[static_cast<size_t>(k)] = nearest(low.V().row(k)); });
  }
  if (progress && !progress(1.0)) throw Cancelled();
  return map;
}

void write_vertex_map(std::ostream& out, std::span<const int> map) {
  for (const int id : map) out << id + 1 << '\n';
}

void write_vertex_map(const std::filesystem::path& path, std::span<const int> map) {
  write_file_atomically(path, [&](std::ostream& out) { write_vertex_map(out, map); });
}

std::filesystem::path vertex_map_path(const std::filesystem::path& mesh_path) {
  std::filesystem::path p = mesh_path;
  p.replace_extension(".vmap");
  return p;
}

}  // namespace gics
