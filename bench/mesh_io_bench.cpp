// SPDX-License-Identifier: MIT
// Loading cost: parsing, validation and halfedge construction, per format and mesh size.
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/topology.h"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

const std::filesystem::path resources = GICS_RESOURCES;
const std::filesystem::path data = GICS_DATA;

void load(benchmark::State& state, const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path.string()).c_str());
    return;
  }
  for (auto _ : state) {
    auto built = gics::load_mesh(path);
    benchmark::DoNotOptimize(built.mesh.total_area());
    state.counters["vertices"] = built.mesh.n_vertices();
  }
}

void topology(benchmark::State& state, const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path.string()).c_str());
    return;
  }
  const auto built = gics::load_mesh(path);
  for (auto _ : state) benchmark::DoNotOptimize(gics::topology(built.mesh).genus);
}

BENCHMARK_CAPTURE(load, spot_obj, resources / "meshes/spot.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, elephant_off, resources / "meshes/elephant.off")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, refined_elephant_off_44k, data / "single/cgal/refined_elephant.off")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, michael0_off_52k, data / "tosca_hires/michael0.off")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(topology, refined_elephant_44k, data / "single/cgal/refined_elephant.off")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
