// SPDX-License-Identifier: MIT
// Exact geodesics against the peers whose code is public, in one run on the same sources:
// VTP (Qin et al. 2016, triangle-oriented wavefront propagation; YipengQin/VTP_source_code),
// built from the source tree given at configure time (-DGICS_PEER_VTP_DIR=...), never from a
// copy in ours. For each mesh (man_6890, refined_elephant) the sources are spread vertices
// k·V/N; each source is solved by ours and by VTP back to back (interleaved, so that the load
// of a shared machine falls on both alike), single-threaded, and the table gives ms per source,
// the ratio VTP/ours (> 1: ours is faster) and the largest relative disagreement of the vertex
// distances. VTP's mesh and algorithm objects are built before its clock starts (its solver
// keeps state between solves), as our solver is.
//   cmake -B build -DGICS_PEER_VTP_DIR=/path/to/VTP_source_code && cmake --build build --target
//   exact_peers_bench build/bench/exact_peers_bench --benchmark_counters_tabular=true
#include "bench_support.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/mesh/mesh_io.h"

#include <benchmark/benchmark.h>

#if GICS_PEER_VTP
// VTP's OBJ reader (unused here) calls MSVC's sscanf_s; the standard sscanf takes the same
// arguments for its numeric conversions.
#include <cstdio>
#define sscanf_s std::sscanf
#include <geodesic_algorithm_exact.h>
#include <geodesic_mesh.h>
#undef sscanf_s
#endif
#if GICS_PEER_GC
#include <geometrycentral/surface/exact_geodesics.h>
#include <geometrycentral/surface/manifold_surface_mesh.h>
#include <geometrycentral/surface/vertex_position_geometry.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

/// One peer: a solve from a vertex, its objects built before `start` is taken.
struct Peer {
  std::string name;
  double ms = 0.0, worst = 0.0;
};

#if GICS_PEER_VTP
/// VTP's mesh and solver for one solve: its algorithm does not reset the vertices it reached.
Eigen::VectorXd vtp_solve(const gics::Mesh& mesh, int source, double& ms) {
  std::vector<double> points(static_cast<std::size_t>(mesh.V().rows() * 3));
  for (Eigen::Index v = 0; v < mesh.V().rows(); ++v)
    for (int k = 0; k < 3; ++k) points[static_cast<std::size_t>(3 * v + k)] = mesh.V()(v, k);
  std::vector<unsigned> faces(static_cast<std::size_t>(mesh.F().rows() * 3));
  for (Eigen::Index f = 0; f < mesh.F().rows(); ++f)
    for (int k = 0; k < 3; ++k)
      faces[static_cast<std::size_t>(3 * f + k)] = static_cast<unsigned>(mesh.F()(f, k));
  geodesic::Mesh vtp;
  vtp.initialize_mesh_data(points, faces);
  geodesic::GeodesicAlgorithmExact algorithm(&vtp);
  const auto start = std::chrono::steady_clock::now();
  algorithm.propagate(static_cast<unsigned>(source));
  ms = gics::bench::ms_since(start);
  Eigen::VectorXd d(mesh.n_vertices());
  for (int v = 0; v < mesh.n_vertices(); ++v)
    d[v] = vtp.vertices()[static_cast<std::size_t>(v)].geodesic_distance();
  return d;
}
#endif

#if GICS_PEER_GC
Eigen::VectorXd gc_solve(const gics::Mesh& mesh, int source, double& ms) {
  namespace gcs = geometrycentral::surface;
  std::vector<std::vector<std::size_t>> polygons(static_cast<std::size_t>(mesh.n_faces()));
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      polygons[static_cast<std::size_t>(f)].push_back(static_cast<std::size_t>(mesh.F()(f, k)));
  gcs::ManifoldSurfaceMesh gc(polygons);
  gcs::VertexData<geometrycentral::Vector3> positions(gc);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    positions[gc.vertex(static_cast<std::size_t>(v))] = {mesh.V()(v, 0), mesh.V()(v, 1),
                                                         mesh.V()(v, 2)};
  gcs::VertexPositionGeometry geometry(gc, positions);
  gcs::GeodesicAlgorithmExact mmp(gc, geometry);
  const auto start = std::chrono::steady_clock::now();
  mmp.propagate(gc.vertex(static_cast<std::size_t>(source)));
  ms = gics::bench::ms_since(start);
  const gcs::VertexData<double> field = mmp.getDistanceFunction();
  Eigen::VectorXd d(mesh.n_vertices());
  for (int v = 0; v < mesh.n_vertices(); ++v) d[v] = field[gc.vertex(static_cast<std::size_t>(v))];
  return d;
}
#endif

void BM_ExactPeers(benchmark::State& state, const std::string& name) {
  const gics::Mesh mesh =
      gics::load_mesh(std::filesystem::path(GICS_DATA) / "single/cgal" / (name + ".off")).mesh;
  const gics::ExactSolver ours(mesh);
  using Solve = Eigen::VectorXd (*)(const gics::Mesh&, int, double&);
  std::vector<std::pair<Peer, Solve>> peers;
#if GICS_PEER_VTP
  peers.push_back({{"vtp"}, &vtp_solve});
#endif
#if GICS_PEER_GC
  peers.push_back({{"gc"}, &gc_solve});
#endif
  const int count = mesh.n_vertices() > 20000 ? 8 : 32;
  double ours_ms = 0.0;
  int solves = 0;
  for (auto _ : state) {
    double iteration = 0.0;
    for (int i = 0; i < count; ++i) {
      const int source = static_cast<int>(static_cast<long long>(i) * mesh.n_vertices() / count);
      const auto start = std::chrono::steady_clock::now();
      const gics::DistanceField field = ours.solve(gics::Source::vertex(source));
      const double ms = gics::bench::ms_since(start);
      ours_ms += ms, iteration += ms, ++solves;
      for (auto& [peer, solve] : peers) {
        double peer_ms = 0.0;
        const Eigen::VectorXd d = solve(mesh, source, peer_ms);
        peer.ms += peer_ms, iteration += peer_ms;
        for (int v = 0; v < mesh.n_vertices(); ++v)
          if (field.values[v] > 0.0)
            peer.worst = std::max(peer.worst, std::abs(d[v] - field.values[v]) / field.values[v]);
      }
    }
    state.SetIterationTime(iteration * 1e-3);
  }
  state.counters["vertices"] = mesh.n_vertices();
  state.counters["ours_ms"] = ours_ms / solves;
  for (const auto& [peer, solve] : peers) {
    state.counters[peer.name + "_ms"] = peer.ms / solves;
    state.counters[peer.name + "_over_ours"] = peer.ms / ours_ms;
    state.counters[peer.name + "_max_rel_diff"] = peer.worst;
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string name : {"man_6890", "refined_elephant"})
    benchmark::RegisterBenchmark(("ExactPeers/" + name).c_str(), BM_ExactPeers, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
