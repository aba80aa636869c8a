// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"
#include "curve_files.h"

#include "gics/app/output_paths.h"
#include "gics/core/applications/crest_lines.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/error.h"

#include <iostream>
#include <memory>

namespace gics::cli {
namespace {

struct CrestLinesCommand {
  std::string mesh;
  double threshold = CrestLineOptions{}.threshold;
  double min_length = 0.0;
  std::string type = "both";
  int smoothing = CrestLineOptions{}.curvature.smoothing;
  std::string out;
};

void run(const CrestLinesCommand& c, const app::WorkLimits& limits) {
  CrestLineOptions options;
  options.threshold = c.threshold;
  options.min_length = c.min_length;
  options.curvature.smoothing = c.smoothing;
  if (c.type == "ridge" || c.type == "valley")
    options.ridges = c.type == "ridge", options.valleys = c.type == "valley";
  else if (c.type != "both")
    throw InvalidArgument("--type '" + c.type + "': expected ridge, valley or both");
  check_curvature_options(options.curvature);
  app::check_output_folder(c.out);
  const Mesh mesh = app::load_input_mesh(limits, c.mesh).mesh;
  const CrestLines lines = crest_lines(mesh, options);
  write_crest_folder(c.out, lines);
  std::cout << lines.count(CrestType::ridge) << " ridges, " << lines.count(CrestType::valley)
            << " valleys written to " << c.out << '\n';
}

}  // namespace

void add_crest_lines_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<CrestLinesCommand>();
  CLI::App* cmd = app.add_subcommand(
      "crest-lines",
      "Ridges and valleys (Yoshizawa, Belyaev, Seidel 2005) as polylines on the surface. DIR gets\n"
      "crest_NNN.poly per curve (readable as a source: -s poly:DIR/crest_000.poly), "
      "crest_lines.obj\n"
      "('l' lines for viewers) and crest_lines.json (type, strength, length per curve).");
  cmd->add_option("mesh", c->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  cmd->add_option("-t,--threshold", c->threshold,
                  "Minimum strength: integral of |curvature| along the line (dimensionless)")
      ->capture_default_str();
  cmd->add_option("--min-length", c->min_length,
                  "Minimum length in mesh units (default: 5 mean edge lengths)");
  cmd->add_option("--type", c->type, "ridge, valley or both")->capture_default_str();
  cmd->add_option("--smoothing", c->smoothing,
                  "Rounds of one-ring curvature-tensor smoothing, 0 to " +
                      std::to_string(CurvatureOptions::kMaxSmoothing))
      ->capture_default_str();
  cmd->add_option("-o,--out", c->out, "Output folder DIR (created)")->required();
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
