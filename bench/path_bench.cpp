// SPDX-License-Identifier: MIT
// Geodesic path benchmark: the cost of tracing exact paths beside the solve they follow, on
// man_6890 and refined_elephant (issue 34: tracing ≤ 5% of the solve on refined_elephant).
// PathSolve/<mesh> times solve_field from one vertex (the windows a path needs); PathTrace/<mesh>
// times exact_path to 100 targets spread over the mesh from that field and reports ms per path,
// the faces a path crosses and its cost as a share of the solve.
//   path_bench --benchmark_counters_tabular=true
#include "bench_support.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/geodesic_path.h"
#include "gics/core/mesh/mesh_io.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Case {
  explicit Case(gics::Mesh m) : mesh(std::move(m)) {}
  gics::Mesh mesh;
  std::unique_ptr<gics::ExactSolver> solver;
  gics::ExactField field;
  std::vector<gics::SurfacePoint> targets;
};

Case& get_case(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Case>> cases;
  auto& slot = cases[name];
  if (!slot) {
    slot = std::make_unique<Case>(
        gics::load_mesh(std::filesystem::path(GICS_DATA) / "single/cgal" / (name + ".off")).mesh);
    slot->solver = std::make_unique<gics::ExactSolver>(slot->mesh);
    slot->field = slot->solver->solve_field(gics::Source::vertex(0));
    const int n = slot->mesh.n_faces();
    for (int i = 0; i < 100; ++i)
      slot->targets.push_back({static_cast<int>(static_cast<long long>(i) * n / 100 + n / 200),
                               Eigen::Vector3d(0.2, 0.3, 0.5)});
  }
  return *slot;
}

void BM_PathSolve(benchmark::State& state, const std::string& name) {
  Case& c = get_case(name);
  const double ms = gics::bench::ms_per_item(
      state, 1, [&] { benchmark::DoNotOptimize(c.solver->solve_field(gics::Source::vertex(0))); });
  gics::bench::timings()[name + "/solve"] = ms;
  state.counters["ms_per_solve"] = ms;
  state.counters["vertices"] = c.mesh.n_vertices();
}

void BM_PathTrace(benchmark::State& state, const std::string& name) {
  Case& c = get_case(name);
  double points = 0.0;
  const double ms = gics::bench::ms_per_item(state, c.targets.size(), [&] {
    points = 0.0;
    for (const gics::SurfacePoint& t : c.targets)
      points += static_cast<double>(gics::exact_path(c.field, t).points.size());
  });
  state.counters["ms_per_path"] = ms;
  state.counters["points_per_path"] = points / static_cast<double>(c.targets.size());
  const auto solve = gics::bench::timings().find(name + "/solve");
  if (solve != gics::bench::timings().end())
    state.counters["percent_of_solve"] = 100.0 * ms / solve->second;
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string name : {"man_6890", "refined_elephant"}) {
    benchmark::RegisterBenchmark(("PathSolve/" + name).c_str(), BM_PathSolve, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("PathTrace/" + name).c_str(), BM_PathTrace, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
