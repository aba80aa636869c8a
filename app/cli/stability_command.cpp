// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"
#include "progress_bar.h"

#include "gics/app/output_paths.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/evaluation/stability.h"
#include "gics/core/mesh/decimation.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

namespace gics::cli {
namespace {

namespace fs = std::filesystem;

struct StabilityCommand {
  std::string high;
  std::vector<std::string> lows;
  std::vector<std::string> descriptors;
  std::string method = "heat";
  bool nearest = false;
  int threads = 0;
  std::string out = "stability";
};

std::string folder_name(std::string name) {
  for (char& ch : name)
    if (ch == ':' || ch == '/' || ch == '\\') ch = '_';
  return name;
}

void run(const StabilityCommand& c, const app::WorkLimits& limits) {
  const Method method = parse_method(c.method);
  std::vector<std::unique_ptr<Descriptor>> descriptors;
  for (const std::string& name : c.descriptors) descriptors.push_back(make_descriptor(name));
  std::set<std::string> stems;
  for (const std::string& s : c.lows)
    if (!stems.insert(fs::path(s).stem().string()).second)
      throw InvalidArgument("two low-res meshes are named '" + fs::path(s).stem().string() +
                            "': their outputs would collide");
  const fs::path out = c.out;
  app::check_output_folder(out);  // created when the first result is written
  const Mesh high = app::load_input_mesh(limits, c.high).mesh;
  std::vector<Mesh> lows;
  std::vector<std::vector<int>> maps;
  std::vector<std::string> map_sources;
  for (const std::string& s : c.lows) {
    lows.push_back(app::load_input_mesh(limits, s).mesh);
    const fs::path vmap = vertex_map_path(s);
    if (!c.nearest && fs::exists(vmap)) {
      maps.push_back(read_vts(vmap, high.n_vertices()));
      if (static_cast<int>(maps.back().size()) != lows.back().n_vertices())
        throw FormatError(vmap.string() + ": " + std::to_string(maps.back().size()) +
                          " lines for a mesh of " + std::to_string(lows.back().n_vertices()) +
                          " vertices");
      for (size_t k = 0; k < maps.back().size(); ++k)
        if ((lows.back().V().row(static_cast<Eigen::Index>(k)) - high.V().row(maps.back()[k]))
                .norm() > 1e-9 * high.bounding_box().diagonal())
          throw FormatError(vmap.string() + ":" + std::to_string(k + 1) +
                            ": the vertex is not at its high-res counterpart's position (a map "
                            "for another mesh?); use --nearest");
      map_sources.push_back(vmap.string());
    } else {
      maps.push_back(nearest_vertex_map(lows.back(), high));
      map_sources.push_back("nearest");
    }
  }
  install_interrupt_handler();
  const auto high_solver = make_solver(high, method);
  nlohmann::json results = nlohmann::json::array();
  for (size_t i = 0; i < lows.size(); ++i) {
    const auto low_solver = make_solver(lows[i], method);
    const std::string low_name = fs::path(c.lows[i]).stem().string();
    nlohmann::json per_descriptor = nlohmann::json::object();
    for (const auto& descriptor : descriptors) {
      StabilityResult r;
      {
        ProgressBar bar(descriptor->name() + " " + low_name);
        r = stability(*descriptor, *high_solver, *low_solver, maps[i],
                      {.threads = c.threads, .progress = bar.callback()});
      }
      const fs::path npy = fs::path(low_name + "_" + folder_name(descriptor->name()) + ".npy");
      app::create_output_folder(out);
      write_vector(out / npy, r.normalized);
      const auto median = [](Eigen::VectorXd v) {
        std::sort(v.data(), v.data() + v.size());
        return v.size() ? v[v.size() / 2] : 0.0;
      };
      per_descriptor[descriptor->name()] = {{"mean", r.mean},
                                            {"max", r.max},
                                            {"median", median(r.normalized)},
                                            {"bound", r.bound},
                                            {"raw_mean", r.distance.mean()},
                                            {"raw_max", r.distance.maxCoeff()},
                                            {"per_vertex", npy.generic_string()}};
    }
    results.push_back({{"low", fs::absolute(c.lows[i]).string()},
                       {"low_vertices", lows[i].n_vertices()},
                       {"map", map_sources[i]},
                       {"descriptors", per_descriptor}});
  }
  const nlohmann::json summary = {{"format", "gics-stability"},
                                  {"version", 1},
                                  {"high", fs::absolute(c.high).string()},
                                  {"high_vertices", high.n_vertices()},
                                  {"method", std::string(to_string(method))},
                                  {"results", results}};
  app::create_output_folder(out);  // also when there was nothing to compare
  write_file_atomically(out / "stability.json",
                        [&](std::ostream& o) { o << summary.dump(1) << '\n'; });
  std::cout << summary.dump(1) << '\n';
}

}  // namespace

void add_stability_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<StabilityCommand>();
  CLI::App* cmd = app.add_subcommand(
      "stability",
      "Descriptor stability under decimation (paper §5.3): for every vertex of each LOW mesh the\n"
      "descriptor distance to its counterpart on HIGH, divided by the distance's upper bound\n"
      "(n for GICS, the energies for WKS, the radii for Tevs, 1 for HOG), so it lies in [0, 1]\n"
      "(HKS's L2 distance has no bound and is left raw). Counterparts come from LOW.vmap\n"
      "(written by 'gics decimate') when present, else the nearest HIGH vertex. Writes\n"
      "OUT/<low>_<descriptor>.npy (#V float64, for heatmaps) and OUT/stability.json (mean, median, "
      "max per low mesh and descriptor; also on stdout).");
  cmd->add_option("high", c->high, "High-resolution mesh")->required();
  cmd->add_option("low", c->lows, "Low-resolution meshes")->required();
  cmd->add_option(
         "-d,--descriptor", c->descriptors,
         "Descriptor, repeatable: gics:x4, gics:x2, gics:x, gics:xP, gics:x4r (gics:xPrC: the\n"
         "cone model below C mean edges, --cone-radius), tevs, wks, hks, hog")
      ->required();
  cmd->add_option("-m,--method", c->method, "Geodesic method: heat, exact, fmm, dijkstra")
      ->capture_default_str();
  cmd->add_flag("--nearest", c->nearest, "Pair by nearest position even where a .vmap exists");
  add_threads_option(cmd, c->threads);
  cmd->add_option("-o,--out", c->out, "Output folder (created when the first result is written)")
      ->capture_default_str();
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
