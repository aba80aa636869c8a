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

// VTP's OBJ reader (unused here) calls MSVC's sscanf_s; the standard sscanf takes the same
// arguments for its numeric conversions.
#include <cstdio>
#define sscanf_s std::sscanf
#include <geodesic_algorithm_exact.h>
#include <geodesic_mesh.h>
#undef sscanf_s

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace {

/// VTP's mesh and solver for one solve: its algorithm does not reset the vertices it reached.
struct VtpSolve {
  geodesic::Mesh mesh;
  std::unique_ptr<geodesic::GeodesicAlgorithmExact> algorithm;

  VtpSolve(std::vector<double> points, std::vector<unsigned> faces) {
    mesh.initialize_mesh_data(points, faces);
    algorithm = std::make_unique<geodesic::GeodesicAlgorithmExact>(&mesh);
  }
};

void BM_ExactPeers(benchmark::State& state, const std::string& name) {
  const gics::Mesh mesh =
      gics::load_mesh(std::filesystem::path(GICS_DATA) / "single/cgal" / (name + ".off")).mesh;
  std::vector<double> points(mesh.V().rows() * 3);
  for (Eigen::Index v = 0; v < mesh.V().rows(); ++v)
    for (int k = 0; k < 3; ++k) points[static_cast<std::size_t>(3 * v + k)] = mesh.V()(v, k);
  std::vector<unsigned> faces(mesh.F().rows() * 3);
  for (Eigen::Index f = 0; f < mesh.F().rows(); ++f)
    for (int k = 0; k < 3; ++k)
      faces[static_cast<std::size_t>(3 * f + k)] = static_cast<unsigned>(mesh.F()(f, k));
  const gics::ExactSolver ours(mesh);
  const int count = mesh.n_vertices() > 20000 ? 8 : 32;
  double ours_ms = 0.0, vtp_ms = 0.0, worst = 0.0;
  int solves = 0;
  for (auto _ : state) {
    double iteration = 0.0;
    for (int i = 0; i < count; ++i) {
      const int source = static_cast<int>(static_cast<long long>(i) * mesh.n_vertices() / count);
      auto start = std::chrono::steady_clock::now();
      const gics::DistanceField field = ours.solve(gics::Source::vertex(source));
      const double a = gics::bench::ms_since(start);
      VtpSolve vtp(points, faces);
      start = std::chrono::steady_clock::now();
      vtp.algorithm->propagate(static_cast<unsigned>(source));
      const double b = gics::bench::ms_since(start);
      ours_ms += a, vtp_ms += b, iteration += a + b, ++solves;
      for (int v = 0; v < mesh.n_vertices(); ++v) {
        const double d = field.values[v],
                     e = vtp.mesh.vertices()[static_cast<std::size_t>(v)].geodesic_distance();
        if (d > 0.0) worst = std::max(worst, std::abs(d - e) / d);
      }
    }
    state.SetIterationTime(iteration * 1e-3);
  }
  state.counters["vertices"] = mesh.n_vertices();
  state.counters["ours_ms"] = ours_ms / solves;
  state.counters["vtp_ms"] = vtp_ms / solves;
  state.counters["vtp_over_ours"] = vtp_ms / ours_ms;
  state.counters["max_rel_diff"] = worst;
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
