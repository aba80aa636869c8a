// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"

#include "gics/app/mesh_export.h"
#include "gics/app/output_paths.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/exact_isocontours.h"
#include "gics/core/signature/isocontour.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <memory>
#include <sstream>

namespace gics::cli {
namespace {

struct IsocontoursCommand {
  std::string mesh;
  std::vector<std::string> sources;
  double radius = 0.0;
  std::string method = "exact";
  int subdivide = 8;
  bool linear = false;
  std::string out;
};

std::vector<app::Polyline> polylines(const Isocontours& c) {
  std::vector<app::Polyline> out;
  for (const auto& curve : c.curves) out.push_back({curve.points, curve.closed});
  return out;
}

void run(const IsocontoursCommand& c, const app::WorkLimits& limits) {
  const std::string ext = std::filesystem::path(c.out).extension().string();
  if (ext != ".obj" && ext != ".ply")
    throw InvalidArgument(c.out + ": isocontours are written as .obj or .ply");
  const Method method = parse_method(c.method);
  app::check_output_file(c.out);
  app::check_source_files(c.sources);
  const Mesh mesh = app::load_input_mesh(limits, c.mesh).mesh;
  const Source source = app::parse_sources(c.sources, mesh);
  // With exact geodesics the curves lie on the exact level set unless --linear asks for the
  // piecewise-linear one of the vertex values (the set the signature's lengths measure).
  Isocontours contours;
  std::string what = "piecewise-linear level set of the vertex distances";
  if (method == Method::exact && !c.linear) {
    app::check_memory(limits, ExactSolver::estimated_field_bytes(mesh.n_vertices()),
                      "exact isocontours on " + std::to_string(mesh.n_vertices()) +
                          " vertices (every window of the solve is kept; --linear needs none)");
    ExactIsocontours exact =
        exact_isocontours(mesh, ExactSolver(mesh).solve_field(source), c.radius, c.subdivide);
    contours = std::move(exact.contours);
    what = "on the exact level set, " + std::to_string(c.subdivide) + " segments per face";
    if (exact.unplaced > 0) {
      what += ", ";
      what += std::to_string(exact.unplaced);
      what += " points left on chords";
    }
  } else {
    contours = isocontours(mesh, make_solver(mesh, method)->solve(source).values, c.radius);
  }
  std::ostringstream comment;
  comment.precision(17);
  if (ext == ".obj")
    comment << "gics isocontours: radius " << contours.radius << ", " << contours.components()
            << " curves, length " << contours.length << ", " << what;
  else
    comment << "gics isocontours radius " << contours.radius << ", " << what;
  const std::vector<app::Polyline> curves = polylines(contours);
  write_file_atomically(c.out, [&](std::ostream& out) {
    out << (ext == ".obj" ? app::polylines_obj(curves, comment.str())
                          : app::polylines_ply(curves, comment.str()));
  });
}

}  // namespace

void add_isocontours_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<IsocontoursCommand>();
  CLI::App* cmd = app.add_subcommand(
      "isocontours",
      "The geodesic isocontour {d = R} of a source as polylines (.obj 'l' lines or .ply edges); "
      "with exact geodesics the points lie on the exact level set.");
  cmd->add_option("mesh", c->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  add_source_option(cmd, c->sources);
  cmd->add_option("-r,--radius", c->radius, "Geodesic radius R (mesh units)")
      ->required()
      ->check(CLI::PositiveNumber);
  add_method_option(cmd, c->method);
  cmd->add_option("--subdivide", c->subdivide,
                  "With --method exact: segments per face, their points on the exact level set")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd->add_flag("--linear", c->linear,
                "Write the piecewise-linear level set of the vertex distances (what the "
                "signature measures) instead of the exact one");
  cmd->add_option("-o,--out", c->out, "Output FILE.obj or FILE.ply")->required();
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
