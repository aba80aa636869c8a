// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"
#include "curve_files.h"
#include "progress_bar.h"

#include "gics/app/output_paths.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/geodesic_path.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace gics::cli {
namespace {

struct PathCommand {
  std::string mesh;
  std::vector<std::string> sources;
  std::vector<std::string> targets;
  std::string method = "exact";
  std::string out;
};

/// One traced path with what the outputs say of it.
struct TracedPath {
  std::string target;  ///< the -t text
  GeodesicPath path;
  Eigen::MatrixX3d positions;
  double straight = 0.0;  ///< |last - first|: the straight-line distance between the ends
  double ratio() const { return straight > 0.0 ? path.length / straight : 1.0; }
};

/// A target in the point syntax of -s (v:VERTEX or f:FACE:B0,B1), its errors naming it.
SurfacePoint parse_target(const std::string& spec, const Mesh& mesh) {
  if (!spec.starts_with("v:") && !spec.starts_with("f:"))
    throw InvalidArgument("bad target '" + spec + "': expected v:VERTEX or f:FACE:B0,B1");
  Source s;
  try {
    s = parse_source(spec, mesh);
  } catch (const InvalidArgument& e) {
    const std::string what = e.what(), quoted = "source '" + spec + "': ";
    if (what.starts_with(quoted))
      throw InvalidArgument("target '" + spec + "': " + what.substr(quoted.size()));
    throw InvalidArgument("bad target '" + spec + "': expected v:VERTEX or f:FACE:B0,B1");
  }
  if (const int* v = std::get_if<int>(&s.elements.front())) return vertex_point(mesh, *v);
  return std::get<SurfacePoint>(s.elements.front());
}

/// A path of one point (a target on the source) written as a segment of length 0, so that
/// every output holds a valid polyline.
std::vector<SurfacePoint> polyline_points(const GeodesicPath& p) {
  std::vector<SurfacePoint> points = p.points;
  if (points.size() == 1) points.push_back(points.front());
  return points;
}

std::string summary(const TracedPath& t) {
  return t.target + ": length " + format_value(t.path.length) + ", straight-line " +
         format_value(t.straight) + ", ratio " + format_value(t.ratio()) + ", " +
         std::to_string(t.path.points.size()) +
         (t.path.points.size() == 1 ? " point, " : " points, ") +
         (t.path.exact ? "exact" : "approximate (descent of the field)");
}

/// OBJ: per path an 'o' name, its "v" lines and one 'l' polyline, source to target.
void write_obj(std::ostream& out, const std::vector<TracedPath>& paths) {
  out << "# gics path: one 'l' polyline a target, from the source to the target\n";
  std::size_t base = 1;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const TracedPath& t = paths[i];
    out << "# " << summary(t) << "\no path_" << i << '\n';
    for (Eigen::Index k = 0; k < t.positions.rows(); ++k)
      out << "v " << format_value(t.positions(k, 0)) << ' ' << format_value(t.positions(k, 1))
          << ' ' << format_value(t.positions(k, 2)) << '\n';
    const auto n = static_cast<std::size_t>(t.positions.rows());
    out << 'l';
    for (std::size_t k = 0; k < n; ++k) out << ' ' << base + k;
    if (n == 1) out << ' ' << base;
    out << '\n';
    base += n;
  }
}

/// The poly:FILE source syntax: `gics geodesic -s poly:FILE` reads the path back.
void write_poly(std::ostream& out, const TracedPath& t) {
  out << "# gics path to " << summary(t) << '\n';
  write_poly_points(out, polyline_points(t.path));
}

std::string to_json_text(const std::vector<TracedPath>& paths, const PathCommand& c,
                         Method method) {
  nlohmann::json list = nlohmann::json::array();
  for (const TracedPath& t : paths) {
    nlohmann::json positions = nlohmann::json::array(), faces = nlohmann::json::array(),
                   bary = nlohmann::json::array();
    for (Eigen::Index k = 0; k < t.positions.rows(); ++k)
      positions.push_back({t.positions(k, 0), t.positions(k, 1), t.positions(k, 2)});
    for (const SurfacePoint& p : t.path.points) {
      faces.push_back(p.face);
      bary.push_back({p.bary[0], p.bary[1], p.bary[2]});
    }
    list.push_back(
        {{"target", t.target},
         {"length", t.path.length},
         {"exact", t.path.exact},
         {"straight_line", t.straight},
         {"ratio", t.ratio()},
         {"points", {{"positions", positions}, {"faces", faces}, {"barycentric", bary}}}});
  }
  const nlohmann::json j = {{"mesh", c.mesh},
                            {"sources", c.sources},
                            {"method", std::string(to_string(method))},
                            {"paths", list}};
  return j.dump(1) + "\n";
}

void run(const PathCommand& c, const app::WorkLimits& limits) {
  const Method method = parse_method(c.method);  // before loading: bad names fail fast
  const std::string ext = std::filesystem::path(c.out).extension().string();
  if (!c.out.empty()) {  // before the solve
    if (ext != ".obj" && ext != ".poly" && ext != ".json")
      throw InvalidArgument(c.out + ": paths are written as .obj, .poly or .json");
    if (ext == ".poly" && c.targets.size() > 1)
      throw InvalidArgument(c.out + ": a .poly file holds one polyline, and " +
                            std::to_string(c.targets.size()) +
                            " targets were given (write .obj or .json, or one -t a run)");
    app::check_output_file(c.out);
  }
  app::check_source_files(c.sources);
  const Mesh mesh = app::load_input_mesh(limits, c.mesh).mesh;
  const Source source = app::parse_sources(c.sources, mesh);
  std::vector<SurfacePoint> targets;
  for (const std::string& t : c.targets) targets.push_back(parse_target(t, mesh));
  if (method == Method::exact)
    app::check_memory(limits, ExactSolver::estimated_field_bytes(mesh.n_vertices()),
                      "exact paths on " + std::to_string(mesh.n_vertices()) +
                          " vertices (every window of the solve is kept)");
  const auto solver = make_solver(mesh, method);
  install_interrupt_handler();
  std::vector<GeodesicPath> traced;
  {
    ProgressBar bar(std::string(to_string(method)) + " field");
    traced = geodesic_paths(*solver, source, targets, bar.callback());
  }
  std::vector<TracedPath> paths;
  for (std::size_t i = 0; i < traced.size(); ++i) {
    if (!traced[i].reachable())
      throw InvalidArgument("target '" + c.targets[i] +
                            "' is unreachable from the source (another component); nothing "
                            "was written");
    TracedPath t{c.targets[i], std::move(traced[i]), {}, 0.0};
    t.positions = path_positions(mesh, t.path);
    t.straight = (t.positions.row(t.positions.rows() - 1) - t.positions.row(0)).norm();
    paths.push_back(std::move(t));
  }
  if (!c.out.empty())
    write_file_atomically(c.out, [&](std::ostream& out) {
      if (ext == ".obj")
        write_obj(out, paths);
      else if (ext == ".poly")
        write_poly(out, paths.front());
      else
        out << to_json_text(paths, c, method);
    });
  std::string text;
  for (const TracedPath& t : paths) text += summary(t) + '\n';
  std::fwrite(text.data(), 1, text.size(), stdout);
}

}  // namespace

void add_path_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<PathCommand>();
  CLI::App* cmd = app.add_subcommand(
      "path",
      "The shortest path on the surface from a source to each target, one line a target on\n"
      "stdout: its length, the straight-line distance between its ends and their ratio. With\n"
      "--method exact a shortest path traced through the exact solve (its length is the exact\n"
      "distance); with heat, fmm or dijkstra an approximation by descent of that field. An\n"
      "unreachable target (another component) is an error, and nothing is written.");
  cmd->add_option("mesh", c->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  add_source_option(cmd, c->sources);
  cmd->add_option("-t,--target", c->targets,
                  "Target; repeat for several paths from one solve.\n"
                  "  v:VERTEX          a vertex, e.g. v:123 (0-based)\n"
                  "  f:FACE:B0,B1      a point inside a face by barycentrics, B2 = 1 - B0 - B1")
      ->required()
      ->allow_extra_args(false)
      ->take_all();
  add_method_option(cmd, c->method);
  cmd->add_option("-o,--out", c->out,
                  "Write the paths (atomically) to FILE.obj ('v' lines and one 'l' polyline a\n"
                  "target), FILE.poly (one path, in the poly:FILE syntax of -s: a geodesic\n"
                  "becomes a source; one -t only) or FILE.json (per target: target, length,\n"
                  "exact, straight_line, ratio and the points' positions, faces and\n"
                  "barycentric coordinates)");
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
