// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"

#include "gics/app/output_paths.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/exact_isocontours.h"
#include "gics/core/signature/isocontour.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <memory>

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

/// OBJ: "v" lines, then one "l" polyline per curve (a closed curve repeats its first vertex).
void write_obj(std::ostream& out, const Isocontours& c, const std::string& what) {
  out << "# gics isocontours: radius " << c.radius << ", " << c.components() << " curves, length "
      << c.length << ", " << what << "\n";
  for (const auto& curve : c.curves)
    for (const auto& p : curve.points) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  size_t base = 1;
  for (const auto& curve : c.curves) {
    out << 'l';
    for (size_t i = 0; i < curve.points.size(); ++i) out << ' ' << base + i;
    if (curve.closed) out << ' ' << base;
    out << '\n';
    base += curve.points.size();
  }
}

/// PLY (ASCII): vertices and an edge element.
void write_ply(std::ostream& out, const Isocontours& c, const std::string& what) {
  size_t vertices = 0, edges = 0;
  for (const auto& curve : c.curves) {
    vertices += curve.points.size();
    edges += curve.points.size() - (curve.closed ? 0 : 1);
  }
  out << "ply\nformat ascii 1.0\ncomment gics isocontours radius " << c.radius << ", " << what
      << "\nelement vertex " << vertices
      << "\nproperty double x\nproperty double y\nproperty double z\nelement edge " << edges
      << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const auto& curve : c.curves)
    for (const auto& p : curve.points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  size_t base = 0;
  for (const auto& curve : c.curves) {
    const size_t n = curve.points.size();
    for (size_t i = 0; i + 1 < n; ++i) out << base + i << ' ' << base + i + 1 << '\n';
    if (curve.closed && n > 1) out << base + n - 1 << ' ' << base << '\n';
    base += n;
  }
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
  write_file_atomically(c.out, [&](std::ostream& out) {
    out.precision(17);
    if (ext == ".obj")
      write_obj(out, contours, what);
    else
      write_ply(out, contours, what);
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
