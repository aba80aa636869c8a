// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"

#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/topology.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace gics::cli {
namespace {

struct InfoOptions {
  std::string path;
  bool json = false;
  bool repair = false;
};

nlohmann::json to_json(const std::string& path, const BuiltMesh& built, const Topology& t) {
  const Mesh& m = built.mesh;
  const auto& box = m.bounding_box();
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : built.report.problems)
    problems.push_back({{"kind", std::string(to_string(p.kind))},
                        {"count", p.count},
                        {"repaired", p.repaired},
                        {"description", p.description}});
  return {{"path", path},
          {"vertices", t.vertices},
          {"faces", t.faces},
          {"edges", t.edges},
          {"unreferenced_vertices", t.unreferenced_vertices},
          {"components", t.components},
          {"boundary_loops", t.boundary_loops},
          {"boundary_edges", t.boundary_edges},
          {"euler_characteristic", t.euler_characteristic},
          {"genus", t.genus},
          {"bounding_box",
           {{"min", {box.min.x(), box.min.y(), box.min.z()}},
            {"max", {box.max.x(), box.max.y(), box.max.z()}}}},
          {"mean_edge_length", m.mean_edge_length()},
          {"total_area", m.total_area()},
          {"polygons_triangulated", built.report.polygons_triangulated},
          {"faces_flipped", built.report.faces_flipped},
          {"problems", problems}};
}

void print_text(const std::string& path, const BuiltMesh& built, const Topology& t) {
  const Mesh& m = built.mesh;
  const auto& box = m.bounding_box();
  const auto line = [](const char* key, const std::string& value) {
    std::printf("%-22s %s\n", key, value.c_str());
  };
  const auto vec = [](const Eigen::Vector3d& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x(), v.y(), v.z());
    return std::string(buf);
  };
  const auto num = [](double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return std::string(buf);
  };
  line("mesh", path);
  line("vertices", std::to_string(t.vertices));
  line("faces", std::to_string(t.faces));
  line("edges", std::to_string(t.edges));
  line("components", std::to_string(t.components));
  line("boundary loops",
       std::to_string(t.boundary_loops) + " (" + std::to_string(t.boundary_edges) + " edges)");
  line("euler characteristic", std::to_string(t.euler_characteristic));
  line("genus", std::to_string(t.genus));
  line("bounding box", vec(box.min) + " to " + vec(box.max) + ", diagonal " + num(box.diagonal()));
  line("mean edge length", num(m.mean_edge_length()));
  line("total area", num(m.total_area()));
  if (built.report.polygons_triangulated > 0)
    line("triangulated", std::to_string(built.report.polygons_triangulated) + " polygons");
  if (built.report.problems.empty()) line("problems", "none");
  for (const auto& p : built.report.problems) line("problem", p.description);
}

}  // namespace

void add_info_command(CLI::App& app, const app::WorkLimits& limits) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Print counts, topology (components, boundary loops, genus), bounding box, mean edge "
      "length,\n"
      "total area and the problems found in a mesh. A mesh that cannot be used (truncated file,\n"
      "non-manifold, degenerate faces, ...) is refused with one line naming the problem.");
  cmd->add_option("mesh", options->path, "Mesh file (.off, .obj, .ply, .stl)")->required();
  cmd->add_flag("--json", options->json, "Print one JSON object instead of text");
  cmd->add_flag("--repair", options->repair,
                "Weld duplicate vertices and drop unreferenced ones before reporting "
                "(renumbers vertices)");
  cmd->callback([options, &limits]() {
    BuildOptions build;
    build.repair = options->repair;
    const BuiltMesh built = app::load_input_mesh(limits, options->path, build);
    const Topology t = topology(built.mesh);
    if (options->json)
      std::cout << to_json(options->path, built, t).dump(2) << '\n';
    else
      print_text(options->path, built, t);
  });
}

}  // namespace gics::cli
