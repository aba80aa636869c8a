// SPDX-License-Identifier: MIT
#include "commands.h"

#include "gics/core/array_io.h"
#include "gics/core/geodesic.h"
#include "gics/core/mesh_io.h"
#include "gics/core/source.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace gics::cli {
namespace {

struct GeodesicOptions {
  std::string mesh;
  std::vector<std::string> sources;
  std::string method = "heat";
  std::string out;
};

void run(const GeodesicOptions& options) {
  const Method method = parse_method(options.method);  // before loading: bad names fail fast
  const BuiltMesh built = load_mesh(options.mesh);
  const Mesh& mesh = built.mesh;
  Source source;
  for (const std::string& spec : options.sources)
    for (SourceElement& element : parse_source(spec, mesh).elements)
      source.elements.push_back(std::move(element));
  const DistanceField field = make_solver(mesh, method)->solve(source);
  if (!options.out.empty()) {
    write_vector(options.out, field.values);
    return;
  }
  std::string text;
  for (const double v : field.values) {
    text += format_value(v);
    text.push_back('\n');
  }
  std::fwrite(text.data(), 1, text.size(), stdout);
}

}  // namespace

void add_geodesic_command(CLI::App& app) {
  auto options = std::make_shared<GeodesicOptions>();
  CLI::App* cmd = app.add_subcommand(
      "geodesic",
      "Geodesic distance from a source to every vertex of a mesh: one value per vertex, in vertex\n"
      "order, 'inf' where the source cannot reach (another component).");
  cmd->add_option("mesh", options->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  cmd->add_option("-s,--source", options->sources,
                  "Source; repeat for a set source (the distance to the nearest of them).\n"
                  "  v:VERTEX          a vertex, e.g. v:123 (0-based)\n"
                  "  f:FACE:B0,B1      a point inside a face by barycentrics, B2 = 1 - B0 - B1,\n"
                  "                    e.g. f:77:0.2,0.3\n"
                  "  poly:FILE         a polyline on the surface: one point a line, either\n"
                  "                    'FACE B0 B1' or 'v:VERTEX'; consecutive points share a face;\n"
                  "                    '#' starts a comment")
      ->required()
      ->allow_extra_args(false)  // one value per --source, so the mesh may follow it
      ->take_all();
  cmd->add_option("-m,--method", options->method,
                  "Geodesic method: heat (Crane et al. 2013, default), fmm (fast marching),\n"
                  "dijkstra (edge graph, a lower-quality baseline)")
      ->capture_default_str();
  cmd->add_option("-o,--out", options->out,
                  "Write the distances to FILE.npy (NumPy float64, shape (#V,)) or FILE.csv (one\n"
                  "value a line) instead of printing them one a line; written atomically");
  cmd->callback([options]() { run(*options); });
}

}  // namespace gics::cli
