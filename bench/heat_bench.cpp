// SPDX-License-Identifier: MIT
// Heat method benchmark: our HeatSolver against CGAL's Heat_method_3 (intrinsic Delaunay) on
// man_6890, refined_elephant and a ~164k-vertex icosphere; accuracy of both against CGAL's exact
// Surface_mesh_shortest_path on man_6890; and the sparse solver choice (Eigen SimplicialLDLT,
// CHOLMOD supernodal, our simplicial kernel) on man_6890's heat system.
//   heat_bench --benchmark_counters_tabular=true
#include "bench_support.h"
#include "gics/core/geodesic/cholesky.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/geodesic/intrinsic_delaunay.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <benchmark/benchmark.h>
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include "cgal_mesh.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using gics::cgal::Kernel;
using gics::cgal::SurfaceMesh;
using gics::cgal::VertexIndex;
using CgalHeat =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<SurfaceMesh,
                                                           CGAL::Heat_method_3::Intrinsic_Delaunay>;
using gics::cgal::ShortestPath;

struct Case {
  gics::Mesh mesh;
  SurfaceMesh surface;
  std::vector<gics::Source> sources;  // evenly spaced vertices
};

gics::Mesh load_case_mesh(const std::string& name) {
  if (name == "icosphere7") return gics::procedural::icosphere(1.0, 7);
  return gics::load_mesh(std::filesystem::path(GICS_DATA) / "single/cgal" / (name + ".off")).mesh;
}

Case& get_case(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Case>> cases;
  auto& slot = cases[name];
  if (!slot) {
    gics::Mesh mesh = load_case_mesh(name);
    SurfaceMesh surface = gics::cgal::to_surface_mesh(mesh);
    const int count = mesh.n_vertices() > 50000 ? 16 : 64;
    std::vector<gics::Source> sources;
    for (int i = 0; i < count; ++i)
      sources.push_back(gics::Source::vertex(
          static_cast<int>(static_cast<long long>(i) * mesh.n_vertices() / count)));
    slot = std::make_unique<Case>(Case{std::move(mesh), std::move(surface), std::move(sources)});
  }
  return *slot;
}

using gics::bench::ms_since;
using gics::bench::timings;

void BM_HeatPrecompute(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  double ms = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(gics::HeatSolver(c.mesh));
    ms += ms_since(start);
  }
  ms /= static_cast<double>(state.iterations());
  timings()[name + "/ours_precompute"] = ms;
  state.counters["ms"] = ms;
  state.counters["vertices"] = c.mesh.n_vertices();
  state.counters["flips"] = static_cast<double>(gics::HeatSolver(c.mesh).intrinsic_flips());
  state.counters["peak_rss_MiB"] = gics::bench::peak_rss_mib();
}

void BM_HeatSolve(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  const gics::HeatSolver solver(c.mesh);
  const double ms = gics::bench::ms_per_item(state, c.sources.size(), [&] {
    for (const gics::Source& s : c.sources) benchmark::DoNotOptimize(solver.solve(s));
  });
  timings()[name + "/ours_solve"] = ms;
  state.counters["ms_per_source"] = ms;
}

void BM_HeatSolveMany(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  const gics::HeatSolver solver(c.mesh);
  const auto threads = static_cast<int>(state.range(0));
  const double ms = gics::bench::ms_per_item(state, c.sources.size(), [&] {
    solver.solve_many(c.sources,
                      [](std::size_t, gics::DistanceField&& f) { benchmark::DoNotOptimize(f); },
                      {.threads = threads});
  });
  timings()[name + "/ours_many" + std::to_string(threads)] = ms;
  state.counters["ms_per_source"] = ms;
}

void BM_CgalHeatPrecompute(benchmark::State& state, const std::string& name) {
  const Case& c = get_case(name);
  double ms = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    CgalHeat heat(c.surface);
    benchmark::DoNotOptimize(heat);
    ms += ms_since(start);
  }
  ms /= static_cast<double>(state.iterations());
  timings()[name + "/cgal_precompute"] = ms;
  state.counters["ms"] = ms;
}

void BM_CgalHeatSolve(benchmark::State& state, const std::string& name) {
  Case& c = get_case(name);
  CgalHeat heat(c.surface);
  auto distance = c.surface.add_property_map<VertexIndex, double>("v:bench_distance", 0.0).first;
  const double ms = gics::bench::ms_per_item(state, c.sources.size(), [&] {
    for (const gics::Source& s : c.sources) {
      const VertexIndex v(static_cast<unsigned>(std::get<int>(s.elements.front())));
      heat.add_source(v);
      heat.estimate_geodesic_distances(distance);
      heat.remove_source(v);
    }
  });
  c.surface.remove_property_map(distance);
  timings()[name + "/cgal_solve"] = ms;
  state.counters["ms_per_source"] = ms;
}

/// Ratios of CGAL's ms per source to ours, from the rows above.
void BM_Ratio(benchmark::State& state, const std::string& name) {
  for (auto _ : state) benchmark::DoNotOptimize(name);
  auto& t = timings();
  const double cgal = t[name + "/cgal_solve"];
  state.counters["cgal_over_solve"] = cgal / t[name + "/ours_solve"];
  state.counters["cgal_over_many2"] = cgal / t[name + "/ours_many2"];
  state.counters["cgal_over_precompute"] =
      t[name + "/cgal_precompute"] / t[name + "/ours_precompute"];
}

/// Mean relative error over all vertices but the source's one-ring, for a few sources.
double mean_relative_error(const gics::Mesh& mesh, int source, const std::vector<double>& d,
                           const std::vector<double>& exact) {
  std::vector<char> skip(static_cast<size_t>(mesh.n_vertices()), 0);
  skip[static_cast<size_t>(source)] = 1;
  for (int e = 0; e < mesh.n_edges(); ++e) {
    if (mesh.E()(e, 0) == source) skip[static_cast<size_t>(mesh.E()(e, 1))] = 1;
    if (mesh.E()(e, 1) == source) skip[static_cast<size_t>(mesh.E()(e, 0))] = 1;
  }
  double sum = 0.0;
  int count = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (skip[static_cast<size_t>(v)] || !(exact[static_cast<size_t>(v)] > 0.0)) continue;
    sum += std::abs(d[static_cast<size_t>(v)] - exact[static_cast<size_t>(v)]) /
           exact[static_cast<size_t>(v)];
    ++count;
  }
  return sum / count;
}

void BM_Accuracy(benchmark::State& state, const std::string& name) {
  Case& c = get_case(name);
  const std::vector<int> sources = {0, c.mesh.n_vertices() / 3, 2 * c.mesh.n_vertices() / 3};
  std::vector<std::vector<double>> exact;
  for (const int s : sources) {  // exact distances, once, outside the timed loop
    ShortestPath sp(c.surface);
    sp.add_source_point(VertexIndex(static_cast<unsigned>(s)));
    sp.build_sequence_tree();
    std::vector<double> d(static_cast<size_t>(c.mesh.n_vertices()));
    for (int v = 0; v < c.mesh.n_vertices(); ++v)
      d[static_cast<size_t>(v)] =
          sp.shortest_distance_to_source_points(VertexIndex(static_cast<unsigned>(v))).first;
    exact.push_back(std::move(d));
  }
  const gics::HeatSolver ours(c.mesh);
  gics::HeatOptions extrinsic;
  extrinsic.intrinsic_delaunay = false;
  const gics::HeatSolver ours_extrinsic(c.mesh, extrinsic);
  CgalHeat cgal(c.surface);
  auto distance = c.surface.add_property_map<VertexIndex, double>("v:accuracy_distance", 0.0).first;
  double e_ours = 0.0, e_extrinsic = 0.0, e_cgal = 0.0;
  for (auto _ : state) {
    e_ours = e_extrinsic = e_cgal = 0.0;
    for (size_t i = 0; i < sources.size(); ++i) {
      const Eigen::VectorXd d = ours.solve(gics::Source::vertex(sources[i])).values;
      e_ours += mean_relative_error(c.mesh, sources[i], std::vector<double>(d.begin(), d.end()),
                                    exact[i]);
      const Eigen::VectorXd dx = ours_extrinsic.solve(gics::Source::vertex(sources[i])).values;
      e_extrinsic += mean_relative_error(c.mesh, sources[i],
                                         std::vector<double>(dx.begin(), dx.end()), exact[i]);
      const VertexIndex v(static_cast<unsigned>(sources[i]));
      cgal.add_source(v);
      cgal.estimate_geodesic_distances(distance);
      cgal.remove_source(v);
      std::vector<double> dc(static_cast<size_t>(c.mesh.n_vertices()));
      for (int u = 0; u < c.mesh.n_vertices(); ++u)
        dc[static_cast<size_t>(u)] = distance[VertexIndex(static_cast<unsigned>(u))];
      e_cgal += mean_relative_error(c.mesh, sources[i], dc, exact[i]);
    }
  }
  c.surface.remove_property_map(distance);
  const auto n = static_cast<double>(sources.size());
  state.counters["err_ours_idt"] = e_ours / n;
  state.counters["err_ours_extrinsic"] = e_extrinsic / n;
  state.counters["err_cgal_idt"] = e_cgal / n;
}

/// One heat-system solve per right-hand side, k right-hand sides at once, for each backend.
struct BackendSystem {
  Eigen::SparseMatrix<double> A;
  Eigen::MatrixXd B;  // column-major, for Eigen and CHOLMOD
  gics::RowMajorBlock Bt;
};

BackendSystem& backend_system() {
  static BackendSystem s = [] {
    const gics::Mesh& mesh = get_case("man_6890").mesh;
    const gics::EdgeLengthMesh tri = gics::intrinsic_delaunay(mesh).triangles;
    const double h = mesh.mean_edge_length();
    BackendSystem b;
    b.A = h * h * gics::cotan_laplacian(tri);
    b.A += Eigen::SparseMatrix<double>(gics::lumped_mass(tri).asDiagonal());
    b.B = Eigen::MatrixXd::Random(mesh.n_vertices(), 64);
    b.Bt = b.B;
    return b;
  }();
  return s;
}

/// Times `solve` (k right-hand sides at once) and reports ms per right-hand side.
template <class Solve>
void time_backend(benchmark::State& state, const Solve& solve) {
  state.counters["ms_per_rhs"] =
      gics::bench::ms_per_item(state, static_cast<std::size_t>(state.range(0)), solve);
}

void BM_BackendEigenLDLT(benchmark::State& state) {
  const BackendSystem& s = backend_system();
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(s.A);
  const Eigen::MatrixXd B = s.B.leftCols(state.range(0));
  time_backend(state, [&] { benchmark::DoNotOptimize(Eigen::MatrixXd(ldlt.solve(B))); });
}

void BM_BackendCholmodSupernodal(benchmark::State& state) {
  const BackendSystem& s = backend_system();
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt(s.A);
  const Eigen::MatrixXd B = s.B.leftCols(state.range(0));
  time_backend(state, [&] { benchmark::DoNotOptimize(Eigen::MatrixXd(llt.solve(B))); });
}

void BM_BackendGicsSimplicial(benchmark::State& state) {
  const BackendSystem& s = backend_system();
  const gics::SparseCholesky chol(s.A);
  const auto k = static_cast<int>(state.range(0));
  const gics::RowMajorBlock X = s.Bt.leftCols(k);
  gics::RowMajorBlock Y = X;
  time_backend(state, [&] {
    Y = X;  // permuted-order solve, as HeatSolver uses it
    chol.solve_permuted(Y.data(), k, k);
    benchmark::DoNotOptimize(Y.data());
  });
  state.counters["factor_nnz"] = static_cast<double>(chol.factor_nonzeros());
}

const int registered = [] {
  for (const std::string name : {"man_6890", "refined_elephant", "icosphere7"}) {
    benchmark::RegisterBenchmark(("HeatPrecompute/" + name).c_str(), BM_HeatPrecompute, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("HeatSolve/" + name).c_str(), BM_HeatSolve, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("HeatSolveMany/" + name).c_str(), BM_HeatSolveMany, name)
        ->Arg(1)
        ->Arg(2)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("CgalHeatPrecompute/" + name).c_str(), BM_CgalHeatPrecompute,
                                 name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("CgalHeatSolve/" + name).c_str(), BM_CgalHeatSolve, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Ratio/" + name).c_str(), BM_Ratio, name)->Iterations(1);
  }
  benchmark::RegisterBenchmark("Accuracy/man_6890", BM_Accuracy, std::string("man_6890"))
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  for (const auto bm :
       {benchmark::RegisterBenchmark("BackendEigenLDLT/man_6890", BM_BackendEigenLDLT),
        benchmark::RegisterBenchmark("BackendCholmodSupernodal/man_6890",
                                     BM_BackendCholmodSupernodal),
        benchmark::RegisterBenchmark("BackendGicsSimplicial/man_6890", BM_BackendGicsSimplicial)})
    bm->Arg(1)->Arg(16)->UseManualTime()->Unit(benchmark::kMicrosecond);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
