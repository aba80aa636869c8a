// SPDX-License-Identifier: MIT
// Exact geodesics benchmark: our ExactSolver against CGAL's exact Surface_mesh_shortest_path in
// the same run, on man_6890 (6,889 vertices) and refined_elephant (44,460): ms per source
// single-threaded and with solve_many on 2 threads, peak resident memory, the ratio, and the
// largest disagreement with CGAL on the sources CGAL was timed on. CGAL needs over 1 GB on
// refined_elephant (issue 4), so it runs there only with GICS_BENCH_CGAL_LARGE=1. Peak memory is
// process-wide: run one benchmark per process to read one method's peak.
//   exact_bench --benchmark_counters_tabular=true
//   exact_bench --benchmark_filter='ExactSolve/refined_elephant'   (our peak alone)
// ExactBig/<levels> times one source on refined_elephant Loop-subdivided `levels` times (1:
// 178k vertices, 2: 711k; made here, not shipped) and reports the windows the solve held at its
// peak (48 bytes each) next to the process's peak memory: run each in its own process.
//   exact_bench --benchmark_filter=ExactBig/2
#include "bench_support.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/subdivision.h"
#include "gics/core/signature/signature.h"

#include <benchmark/benchmark.h>
#include "cgal_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using gics::cgal::Kernel;
using gics::cgal::ShortestPath;
using gics::cgal::SurfaceMesh;
using gics::cgal::VertexIndex;

struct Case {
  gics::Mesh mesh;
  std::vector<gics::Source> sources;  ///< evenly spaced vertices, ours
  std::vector<int> cgal_sources;      ///< the first few of them, CGAL's
};

Case& get_case(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Case>> cases;
  auto& slot = cases[name];
  if (!slot) {
    gics::Mesh mesh =
        gics::load_mesh(std::filesystem::path(GICS_DATA) / "single/cgal" / (name + ".off")).mesh;
    const int count = mesh.n_vertices() > 20000 ? 8 : 32;
    std::vector<gics::Source> sources;
    std::vector<int> cgal;
    for (int i = 0; i < count; ++i) {
      const int v = static_cast<int>(static_cast<long long>(i) * mesh.n_vertices() / count);
      sources.push_back(gics::Source::vertex(v));
      if (i < (mesh.n_vertices() > 20000 ? 1 : 4)) cgal.push_back(v);
    }
    slot = std::make_unique<Case>(Case{std::move(mesh), std::move(sources), std::move(cgal)});
  }
  return *slot;
}

using gics::bench::ms_since;
using gics::bench::timings;

void BM_ExactSolve(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  const gics::ExactSolver solver(c.mesh);
  const double ms = gics::bench::ms_per_item(state, c.sources.size(), [&] {
    for (const gics::Source& s : c.sources) benchmark::DoNotOptimize(solver.solve(s));
  });
  timings()[name + "/ours"] = ms;
  state.counters["ms_per_source"] = ms;
  state.counters["vertices"] = c.mesh.n_vertices();
  state.counters["peak_rss_MiB"] = gics::bench::peak_rss_mib();
}

void BM_ExactSolveMany(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  const gics::ExactSolver solver(c.mesh);
  const auto threads = static_cast<int>(state.range(0));
  state.counters["ms_per_source"] = gics::bench::ms_per_item(state, c.sources.size(), [&] {
    solver.solve_many(c.sources,
                      [](std::size_t, gics::DistanceField&& f) { benchmark::DoNotOptimize(f); },
                      {.threads = threads});
  });
  state.counters["peak_rss_MiB"] = gics::bench::peak_rss_mib();
}

/// solve_field() per source, and ExactField::level_set_lengths at the 100 x⁴ radii of the
/// source's signature: what an exact-arc signature would cost on top of the field.
void BM_ExactLevelSets(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  const gics::ExactSolver solver(c.mesh);
  std::vector<gics::ExactField> fields;
  const double field_ms = gics::bench::ms_per_item(state, 1, [&] {
    fields.clear();
    for (std::size_t k = 0; k < 8 && k < c.sources.size(); ++k)
      fields.push_back(solver.solve_field(c.sources[k]));
  });
  double lengths_ms = 0.0;
  for (const gics::ExactField& f : fields) {
    const double dmax = f.vertices().values.maxCoeff();
    const Eigen::VectorXd radii = gics::signature_radii(dmax);
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(
        f.level_set_lengths({radii.data(), static_cast<std::size_t>(radii.size())}));
    lengths_ms += ms_since(t0);
  }
  state.counters["solve_field_ms"] = field_ms / static_cast<double>(fields.size());
  state.counters["lengths_ms"] = lengths_ms / static_cast<double>(fields.size());
  state.counters["ratio"] = lengths_ms / field_ms;
}

/// CGAL per source (tree built from scratch, as a one-source query needs), and the largest
/// relative disagreement of our distances with CGAL's on those sources.
void BM_CgalExact(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  if (c.mesh.n_vertices() > 20000 && std::getenv("GICS_BENCH_CGAL_LARGE") == nullptr) {
    state.SkipWithError("CGAL needs over 1 GB here; set GICS_BENCH_CGAL_LARGE=1 to run it");
    return;
  }
  const SurfaceMesh surface = gics::cgal::to_surface_mesh(c.mesh);
  const gics::ExactSolver ours(c.mesh);
  const double scale = c.mesh.bounding_box().diagonal();
  double ms = 0.0, worst = 0.0;
  for (auto _ : state) {
    worst = 0.0;
    double elapsed = 0.0;
    for (const int s : c.cgal_sources) {
      const auto start = std::chrono::steady_clock::now();
      ShortestPath sp(surface);
      sp.add_source_point(VertexIndex(static_cast<unsigned>(s)));
      sp.build_sequence_tree();
      std::vector<double> d(static_cast<std::size_t>(c.mesh.n_vertices()));
      for (int v = 0; v < c.mesh.n_vertices(); ++v)
        d[static_cast<std::size_t>(v)] =
            sp.shortest_distance_to_source_points(VertexIndex(static_cast<unsigned>(v))).first;
      elapsed += ms_since(start);
      const Eigen::VectorXd mine = ours.solve(gics::Source::vertex(s)).values;
      for (int v = 0; v < c.mesh.n_vertices(); ++v)
        worst = std::max(worst, std::abs(mine[v] - d[static_cast<std::size_t>(v)]) /
                                    std::max(d[static_cast<std::size_t>(v)], scale));
    }
    state.SetIterationTime(elapsed * 1e-3);
    ms += elapsed / static_cast<double>(c.cgal_sources.size());
  }
  ms /= static_cast<double>(state.iterations());
  timings()[name + "/cgal"] = ms;
  state.counters["ms_per_source"] = ms;
  state.counters["max_rel_diff"] = worst;
  state.counters["peak_rss_MiB"] = gics::bench::peak_rss_mib();
}

void BM_ExactBig(benchmark::State& state) {
  const auto levels = static_cast<int>(state.range(0));
  const gics::Mesh mesh = gics::loop_subdivide(
      gics::load_mesh(std::filesystem::path(GICS_DATA) / "single/cgal/refined_elephant.off").mesh,
      levels);
  const gics::ExactSolver solver(mesh);
  gics::ExactSolver::SolveStats stats;
  double ms = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(solver.solve(gics::Source::vertex(0), stats));
    ms = ms_since(start);
    state.SetIterationTime(ms / 1000.0);
  }
  state.counters["vertices"] = mesh.n_vertices();
  state.counters["s_per_source"] = ms / 1000.0;
  state.counters["peak_windows_M"] = static_cast<double>(stats.peak_windows) / 1e6;
  state.counters["window_MiB"] = static_cast<double>(stats.peak_windows) * 48.0 / 1048576.0;
  state.counters["peak_rss_MiB"] = gics::bench::peak_rss_mib();
}

void BM_Ratio(benchmark::State& state, const std::string& name) {
  for (auto _ : state) benchmark::DoNotOptimize(name);
  auto& t = timings();
  if (t.count(name + "/cgal") && t.count(name + "/ours"))
    state.counters["cgal_over_ours"] = t[name + "/cgal"] / t[name + "/ours"];
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string name : {"man_6890", "refined_elephant"}) {
    benchmark::RegisterBenchmark(("ExactSolve/" + name).c_str(), BM_ExactSolve, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("ExactSolveMany/" + name).c_str(), BM_ExactSolveMany, name)
        ->Arg(2)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("CgalExact/" + name).c_str(), BM_CgalExact, name)
        ->Iterations(1)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Ratio/" + name).c_str(), BM_Ratio, name)->Iterations(1);
    if (name == std::string("man_6890"))
      benchmark::RegisterBenchmark(("ExactLevelSets/" + name).c_str(), BM_ExactLevelSets, name)
          ->Iterations(1)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("ExactBig", BM_ExactBig)
      ->Arg(1)
      ->Arg(2)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kSecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
