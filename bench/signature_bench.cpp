// SPDX-License-Identifier: MIT
// Signature costs on man_6890 (a FAUST-sized human, 6,889 vertices): all-vertex descriptors
// on 2 threads, one signature from one click (field + 100 lengths; heat, fmm, exact), the
// level-set pass alone,
// and a distance map from one signature to all vertices of four 7k-vertex shapes. The exact
// all-vertex descriptors take minutes and run only with GICS_BENCH_EXACT_DESCRIPTORS=1.
//   signature_bench --benchmark_counters_tabular=true
#include "bench_support.h"
#include "gics/core/geodesic/fmm_solver.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/signature/isocontour.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

namespace {

const gics::Mesh& man() {
  static const gics::Mesh mesh =
      gics::load_mesh(std::filesystem::path(GICS_DATA) / "single/cgal/man_6890.off").mesh;
  return mesh;
}

const gics::HeatSolver& heat() {
  static const gics::HeatSolver solver(man());
  return solver;
}

void BM_DescriptorsAllVertices(benchmark::State& state, gics::Method method) {
  if (method == gics::Method::exact && std::getenv("GICS_BENCH_EXACT_DESCRIPTORS") == nullptr) {
    state.SkipWithError("takes minutes; set GICS_BENCH_EXACT_DESCRIPTORS=1 to run it");
    return;
  }
  std::unique_ptr<gics::GeodesicSolver> solver = gics::make_solver(man(), method);
  for (auto _ : state) {
    const auto d =
        gics::compute_descriptors(*solver, {}, {.threads = static_cast<int>(state.range(0))});
    benchmark::DoNotOptimize(d.lengths.data());
  }
  state.counters["vertices"] = man().n_vertices();
  state.counters["peak_rss_MiB"] = gics::bench::peak_rss_mib();
}

void BM_OneSignature(benchmark::State& state, gics::Method method) {
  std::unique_ptr<gics::GeodesicSolver> solver = gics::make_solver(man(), method);
  int v = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gics::signature(*solver, gics::Source::vertex(v)));
    v = (v + 997) % man().n_vertices();
  }
}

void BM_LevelSetMeasures(benchmark::State& state) {
  // Fields of 32 sources spread over the mesh: the cost depends on where the source is.
  std::vector<Eigen::VectorXd> fields;
  std::vector<Eigen::VectorXd> radii;
  for (int k = 0; k < 32; ++k) {
    fields.push_back(heat().solve(gics::Source::vertex(k * man().n_vertices() / 32)).values);
    radii.push_back(gics::signature_radii(fields.back().maxCoeff()));
  }
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gics::level_set_measures(
        man(), fields[k], {radii[k].data(), static_cast<size_t>(radii[k].size())},
        state.range(0) != 0));
    k = (k + 1) % fields.size();
  }
}

void BM_DistanceMapFourShapes(benchmark::State& state) {
  static const gics::Descriptors d = gics::compute_descriptors(heat());
  const gics::Signature source = gics::signature(heat(), gics::Source::vertex(4000));
  for (auto _ : state)
    for (int shape = 0; shape < 4; ++shape) benchmark::DoNotOptimize(gics::distance_map(source, d));
  state.counters["targets"] = 4.0 * static_cast<double>(d.vertices.size());
}

BENCHMARK_CAPTURE(BM_DescriptorsAllVertices, heat, gics::Method::heat)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_DescriptorsAllVertices, fmm, gics::Method::fmm)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_DescriptorsAllVertices, exact, gics::Method::exact)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OneSignature, heat, gics::Method::heat)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneSignature, fmm, gics::Method::fmm)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneSignature, exact, gics::Method::exact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LevelSetMeasures)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DistanceMapFourShapes)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
