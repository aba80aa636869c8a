// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"

#include "gics/app/output_paths.h"
#include "gics/core/mesh/decimation.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <iostream>
#include <memory>

namespace gics::cli {
namespace {

struct DecimateCommand {
  std::string mesh;
  int vertices = 0;
  std::string out;
  bool allow_flips = false;
};

void run(const DecimateCommand& c, const app::WorkLimits& limits) {
  const std::filesystem::path out = c.out;
  if (out.extension() != ".off")
    throw InvalidArgument("--out: " + c.out + " must end in .off (the mesh is written as OFF)");
  app::check_output_file(out);
  app::check_output_file(vertex_map_path(out));
  const Mesh mesh = app::load_input_mesh(limits, c.mesh).mesh;
  const Decimation d = decimate(mesh, c.vertices, {.prevent_normal_flips = !c.allow_flips});
  // The mesh and its map together or not at all: a mesh without its map would be read by
  // `gics stability` against a stale map of an earlier run.
  write_files_atomically(
      {{out, [&](std::ostream& s) { write_off(s, d.mesh); }},
       {vertex_map_path(out), [&](std::ostream& s) { write_vertex_map(s, d.vertex_map); }}});
  if (d.mesh.n_vertices() > c.vertices)
    std::cerr << "gics: warning: no legal collapse left at " << d.mesh.n_vertices()
              << " vertices (asked for " << c.vertices << ")\n";
  std::cout << d.mesh.n_vertices() << " vertices, " << d.mesh.n_faces() << " faces: " << c.out
            << ", vertex map " << vertex_map_path(out).string() << '\n';
}

}  // namespace

void add_decimate_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<DecimateCommand>();
  CLI::App* cmd = app.add_subcommand(
      "decimate",
      "Decimates MESH to N vertices with OpenMesh's Decimater (quadric error, half-edge\n"
      "collapses): surviving vertices keep their positions. Writes FILE.off and FILE.vmap beside\n"
      "it: line k holds the 1-based id in MESH of output vertex k-1 (the .vts format), which\n"
      "'gics stability' reads.");
  cmd->add_option("mesh", c->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  cmd->add_option("-n,--vertices", c->vertices, "Target vertex count N (>= 4)")->required();
  cmd->add_option("-o,--out", c->out, "Output FILE.off")->required();
  cmd->add_flag("--allow-flips", c->allow_flips,
                "Also allow collapses that flip a face normal (off: ModNormalFlipping)");
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
