// SPDX-License-Identifier: MIT
// Fast marching and Dijkstra against CGAL's exact polyhedral geodesics (Surface_mesh_shortest_path,
// Xin & Wang's improvement of Chen & Han) on the irregular man_6890 mesh. Reports, per method,
// ms per source and the mean relative error over all vertices but each source's one-ring
// (METHOD.md, "Accuracy").
//   fmm_bench [--benchmark_filter=...]
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/geodesic/fmm_solver.h"
#include "gics/core/mesh/mesh_io.h"

#include <benchmark/benchmark.h>
#include "cgal_mesh.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

namespace {

using CgalMesh = gics::cgal::SurfaceMesh;
using gics::cgal::ShortestPath;

constexpr int kSources = 5;

/// The mesh, its sources, and CGAL's exact distances from each, computed once.
struct Reference {
  gics::Mesh mesh;
  std::vector<int> sources;
  std::vector<Eigen::VectorXd> exact;
  double cgal_ms_per_source = 0.0;
};

const Reference* reference() {
  static const std::unique_ptr<Reference> ref = []() -> std::unique_ptr<Reference> {
    const auto path = std::filesystem::path(GICS_DATA) / "single/cgal/man_6890.off";
    if (!std::filesystem::is_regular_file(path)) return nullptr;
    auto r = std::make_unique<Reference>(Reference{gics::load_mesh(path).mesh, {}, {}, 0.0});
    const gics::Mesh& m = r->mesh;
    const CgalMesh cgal = gics::cgal::to_surface_mesh(m);
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kSources; ++k) {
      const int s = k * m.n_vertices() / kSources;
      ShortestPath paths(cgal);
      paths.add_source_point(CgalMesh::Vertex_index(static_cast<CgalMesh::size_type>(s)));
      paths.build_sequence_tree();
      Eigen::VectorXd d(m.n_vertices());
      for (int v = 0; v < m.n_vertices(); ++v)
        d[v] = paths
                   .shortest_distance_to_source_points(
                       CgalMesh::Vertex_index(static_cast<CgalMesh::size_type>(v)))
                   .first;
      r->sources.push_back(s);
      r->exact.push_back(std::move(d));
    }
    r->cgal_ms_per_source =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        kSources;
    return r;
  }();
  return ref.get();
}

/// Mean and max of |d - exact| / exact over the vertices outside the source's one-ring.
std::pair<double, double> relative_error(const gics::Mesh& mesh, int source,
                                         const Eigen::VectorXd& d, const Eigen::VectorXd& exact) {
  std::vector<char> skip(static_cast<std::size_t>(mesh.n_vertices()), 0);
  skip[source] = 1;
  for (const auto vh : mesh.halfedges().vv_range(gics::TriMesh::VertexHandle(source)))
    skip[vh.idx()] = 1;
  double sum = 0.0, worst = 0.0;
  int n = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (skip[v]) continue;
    const double e = std::abs(d[v] - exact[v]) / exact[v];
    sum += e;
    worst = std::max(worst, e);
    ++n;
  }
  return {sum / n, worst};
}

using MakeSolver = std::unique_ptr<gics::GeodesicSolver> (*)(const gics::Mesh&);

std::unique_ptr<gics::GeodesicSolver> make_fmm(const gics::Mesh& m) {
  return std::make_unique<gics::FmmSolver>(m);
}
std::unique_ptr<gics::GeodesicSolver> make_fmm_without_unfolding(const gics::Mesh& m) {
  return std::make_unique<gics::FmmSolver>(m, gics::FmmOptions{.unfolding_depth = 0});
}
std::unique_ptr<gics::GeodesicSolver> make_dijkstra(const gics::Mesh& m) {
  return std::make_unique<gics::DijkstraSolver>(m);
}

void BM_VersusExact(benchmark::State& state, MakeSolver make) {
  const Reference* ref = reference();
  if (ref == nullptr) {
    state.SkipWithError("man_6890.off not found under GICS_DATA");
    return;
  }
  const std::unique_ptr<gics::GeodesicSolver> owner = make(ref->mesh);
  const gics::GeodesicSolver& solver = *owner;
  std::vector<gics::Source> sources;
  for (const int s : ref->sources) sources.push_back(gics::Source::vertex(s));
  std::size_t i = 0;
  double elapsed_ms = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    gics::DistanceField field = solver.solve(sources[i % sources.size()]);
    elapsed_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(field.values.data());
    ++i;
  }
  double mean = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const auto [m, w] =
        relative_error(ref->mesh, ref->sources[k], solver.solve(sources[k]).values, ref->exact[k]);
    mean += m / static_cast<double>(sources.size());
    worst = std::max(worst, w);
  }
  state.counters["ms_per_source"] = elapsed_ms / static_cast<double>(i);
  state.counters["mean_rel_err"] = mean;
  state.counters["max_rel_err"] = worst;
  state.counters["cgal_exact_ms_per_source"] = ref->cgal_ms_per_source;
}

BENCHMARK_CAPTURE(BM_VersusExact, man_6890_fmm, make_fmm)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VersusExact, man_6890_fmm_without_unfolding, make_fmm_without_unfolding)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VersusExact, man_6890_dijkstra, make_dijkstra)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
