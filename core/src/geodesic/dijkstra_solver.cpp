// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/dijkstra_solver.h"

#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace gics {

/// The edge graph in compressed sparse rows: the neighbours of v are
/// neighbour[offset[v] .. offset[v+1]) at the distances in length[].
struct DijkstraSolver::Impl {
  std::vector<int> offset;
  std::vector<int> neighbour;
  std::vector<double> length;
};

DijkstraSolver::DijkstraSolver(const Mesh& mesh)
    : GeodesicSolver(mesh), impl_(std::make_unique<Impl>()) {
  const auto& E = mesh.E();
  const auto& lengths = mesh.edge_lengths();
  const int nv = mesh.n_vertices();
  impl_->offset.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    ++impl_->offset[E(e, 0) + 1];
    ++impl_->offset[E(e, 1) + 1];
  }
  for (int v = 0; v < nv; ++v) impl_->offset[v + 1] += impl_->offset[v];
  impl_->neighbour.resize(static_cast<std::size_t>(impl_->offset[nv]));
  impl_->length.resize(impl_->neighbour.size());
  std::vector<int> fill(impl_->offset.begin(), impl_->offset.end() - 1);
  for (Eigen::Index e = 0; e < E.rows(); ++e)
    for (int side = 0; side < 2; ++side) {
      const int from = E(e, side), to = E(e, 1 - side);
      impl_->neighbour[fill[from]] = to;
      impl_->length[fill[from]] = lengths[e];
      ++fill[from];
    }
}

DijkstraSolver::~DijkstraSolver() = default;

DistanceField DijkstraSolver::solve(const Source& source) const {
  validate(source, mesh());
  const double inf = std::numeric_limits<double>::infinity();
  DistanceField field;
  field.method = Method::dijkstra;
  field.values = Eigen::VectorXd::Constant(mesh().n_vertices(), inf);
  Eigen::VectorXd& d = field.values;

  using Entry = std::pair<double, int>;  // (tentative distance, vertex); stale entries skipped
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (const auto& [v, dist] : seed_distances(mesh(), source)) {
    d[v] = dist;
    heap.emplace(dist, v);
  }
  std::vector<char> done(static_cast<std::size_t>(mesh().n_vertices()), 0);
  while (!heap.empty()) {
    const auto [dist, v] = heap.top();
    heap.pop();
    if (done[v] || dist > d[v]) continue;
    done[v] = 1;
    for (int k = impl_->offset[v]; k < impl_->offset[v + 1]; ++k) {
      const int w = impl_->neighbour[k];
      const double candidate = dist + impl_->length[k];
      if (!done[w] && candidate < d[w]) {
        d[w] = candidate;
        heap.emplace(candidate, w);
      }
    }
  }
  return field;
}

}  // namespace gics
