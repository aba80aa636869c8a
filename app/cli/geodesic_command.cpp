// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"

#include "gics/app/output_paths.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/array_io.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace gics::cli {
namespace {

struct GeodesicOptions {
  std::string mesh;
  std::vector<std::string> sources;
  std::string method = "exact";
  std::string out;
};

void run(const GeodesicOptions& options, const app::WorkLimits& limits) {
  const Method method = parse_method(options.method);  // before loading: bad names fail fast
  if (!options.out.empty()) {                          // before the solve, which can take minutes
    app::check_output_file(options.out);
    check_vector_path(options.out);
  }
  app::check_source_files(options.sources);
  const BuiltMesh built = app::load_input_mesh(limits, options.mesh);
  const Mesh& mesh = built.mesh;
  const Source source = app::parse_sources(options.sources, mesh);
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

void add_geodesic_command(CLI::App& app, const app::WorkLimits& limits) {
  auto options = std::make_shared<GeodesicOptions>();
  CLI::App* cmd = app.add_subcommand(
      "geodesic",
      "Geodesic distance from a source to every vertex of a mesh: one value per vertex, in vertex\n"
      "order, 'inf' where the source cannot reach (another component).");
  cmd->add_option("mesh", options->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  add_source_option(cmd, options->sources);
  add_method_option(cmd, options->method);
  cmd->add_option("-o,--out", options->out,
                  "Write the distances to FILE.npy (NumPy float64, shape (#V,)) or FILE.csv (one\n"
                  "value a line) instead of printing them one a line; written atomically");
  cmd->callback([options, &limits]() { run(*options, limits); });
}

}  // namespace gics::cli
