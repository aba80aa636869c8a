// SPDX-License-Identifier: MIT
#include "sketch.h"

#include "gics/core/support/error.h"

#include <algorithm>
#include <limits>
#include <queue>

namespace gics::viewer {
namespace {

int nearest_corner(const Mesh& mesh, const SurfacePoint& p) {
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (p.bary[j] > p.bary[k]) k = j;
  return mesh.F()(p.face, k);
}

bool same_point(const Mesh& mesh, const SurfacePoint& a, const SurfacePoint& b) {
  return (position(mesh, a) - position(mesh, b)).squaredNorm() <=
         1e-24 * std::max(1.0, mesh.bounding_box().diagonal());
}

}  // namespace

std::vector<int> edge_path(const Mesh& mesh, int a, int b) {
  const int n = mesh.n_vertices();
  std::vector<double> dist(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> previous(static_cast<std::size_t>(n), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  dist[a] = 0.0;
  heap.emplace(0.0, a);
  const TriMesh& m = mesh.halfedges();
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[v]) continue;
    if (v == b) break;
    for (auto heh : m.voh_range(OpenMesh::VertexHandle(v))) {
      const int w = m.to_vertex_handle(heh).idx();
      const double nd = d + mesh.edge_lengths()[m.edge_handle(heh).idx()];
      if (nd < dist[w]) {
        dist[w] = nd;
        previous[w] = v;
        heap.emplace(nd, w);
      }
    }
  }
  if (a != b && previous[b] < 0) return {};  // another component
  std::vector<int> path{b};
  while (path.back() != a) path.push_back(previous[path.back()]);
  std::reverse(path.begin(), path.end());
  return path;
}

SurfacePolyline sketch_polyline(const Mesh& mesh, const std::vector<SurfacePoint>& clicks) {
  return snapped_polyline(mesh, clicks,
                          std::vector<std::optional<GeodesicPath>>(
                              clicks.empty() ? 0 : clicks.size() - 1, std::nullopt));
}

SurfacePolyline snapped_polyline(const Mesh& mesh, const std::vector<SurfacePoint>& clicks,
                                 const std::vector<std::optional<GeodesicPath>>& paths) {
  if (paths.size() + 1 != std::max<std::size_t>(clicks.size(), 1))
    throw InvalidArgument("snapped_polyline: " + std::to_string(paths.size()) + " paths for " +
                          std::to_string(clicks.size()) + " clicks");
  SurfacePolyline line;
  const auto add = [&](const SurfacePoint& p) {
    if (line.points.empty() || !same_point(mesh, line.points.back(), p)) line.points.push_back(p);
  };
  for (std::size_t i = 0; i < clicks.size(); ++i) {
    add(clicks[i]);
    if (i + 1 == clicks.size()) break;
    if (paths[i] && paths[i]->reachable()) {
      // the path's ends are the clicks (perhaps expressed in a neighbouring face)
      for (const SurfacePoint& p : paths[i]->points) add(p);
      continue;
    }
    const std::vector<int> path =
        edge_path(mesh, nearest_corner(mesh, clicks[i]), nearest_corner(mesh, clicks[i + 1]));
    for (const int v : path) add(vertex_point(mesh, v));
  }
  if (line.points.size() < 2) line.points.clear();
  return line;
}

}  // namespace gics::viewer
