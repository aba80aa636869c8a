// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"
#include "progress_bar.h"

#include "gics/app/output_paths.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/support/error.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace gics::cli {
namespace {

struct DescriptorsCommand {
  std::string mesh;
  std::string vertices;
  app::SignatureFlags flags;
  int threads = 0;
  std::string out;
};

void run(const DescriptorsCommand& c, const app::WorkLimits& limits) {
  DescriptorOptions options;
  options.signature = app::to_signature_options(c.flags);
  options.threads = c.threads;
  const Method method = parse_method(c.flags.method);
  if (std::filesystem::path(c.out).extension() != ".npy")
    throw InvalidArgument(c.out + ": descriptor files end in .npy");
  app::check_output_file(c.out);
  app::check_output_file(sidecar_path(c.out));
  const Mesh mesh = app::load_input_mesh(limits, c.mesh).mesh;
  const std::vector<int> vertices =
      c.vertices.empty() ? std::vector<int>{} : parse_vertex_list(c.vertices, mesh.n_vertices());
  const auto rows = static_cast<double>(vertices.empty() ? mesh.n_vertices() : vertices.size());
  app::check_memory(limits, app::descriptor_bytes(rows, options.signature.samples),
                    "descriptors of " + std::to_string(static_cast<long long>(rows)) +
                        " vertices x " + std::to_string(options.signature.samples) + " samples");
  const auto solver = make_solver(mesh, method);
  install_interrupt_handler();
  Descriptors d;
  {
    ProgressBar bar("descriptors");
    options.progress = bar.callback();
    d = compute_descriptors(*solver, vertices, options);
  }
  save_descriptors(c.out, d);
}

}  // namespace

void add_descriptors_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<DescriptorsCommand>();
  CLI::App* cmd = app.add_subcommand(
      "descriptors",
      "Signatures of all vertices (or --vertices) of a mesh: FILE.npy holds the #vertices x n "
      "float32\n"
      "lengths (numpy.load reads it), FILE.json beside it d_max per row, the vertex ids, the "
      "options\n"
      "and the mesh checksum. Progress on stderr; Ctrl-C cancels and writes nothing.");
  cmd->add_option("mesh", c->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  cmd->add_option("--vertices", c->vertices,
                  "Vertex ids and ranges, e.g. 0,5,10-99 (default: all)");
  c->flags.method = "heat";  // one field per vertex: exact would take ~100x longer
  add_signature_flags(cmd, c->flags);
  add_threads_option(cmd, c->threads);
  cmd->add_option("-o,--out", c->out, "Output FILE.npy (and FILE.json)")->required();
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
