// SPDX-License-Identifier: MIT
#include "cli_common.h"

#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/error.h"

#include <cstdio>
#include <string>

namespace gics::cli {

BuiltMesh load_input_mesh(const WorkLimits& limits, const std::string& path,
                          const BuildOptions& options) {
  return load_mesh(path, options, limits.read);
}

double descriptor_bytes(double rows, int samples) {
  return rows * (8.0 * samples + 16.0);
}

CLI::Option* add_threads_option(CLI::App* cmd, int& threads) {
  return cmd
      ->add_option("-j,--threads", threads,
                   "Worker threads (0: one per core; more than 4 per core are capped)")
      ->check(CLI::Validator(
          [](const std::string& value) {
            return value.starts_with('-') ? "-j " + value + ": expected 0 (one per core) or more"
                                          : std::string();
          },
          "", "non-negative"))
      ->capture_default_str();
}

CLI::Option* add_source_option(CLI::App* cmd, std::vector<std::string>& specs) {
  return cmd
      ->add_option(
          "-s,--source", specs,
          "Source; repeat for a set source (the distance to the nearest of them).\n"
          "  v:VERTEX          a vertex, e.g. v:123 (0-based)\n"
          "  f:FACE:B0,B1      a point inside a face by barycentrics, B2 = 1 - B0 - B1,\n"
          "                    e.g. f:77:0.2,0.3\n"
          "  poly:FILE         a polyline on the surface: one point a line, either\n"
          "                    'FACE B0 B1' or 'v:VERTEX'; consecutive points share a face;\n"
          "                    '#' starts a comment; a regular file of at most " +
              std::to_string(kMaxPolylineFileBytes >> 20) + " MiB")
      ->required()
      ->allow_extra_args(false)  // one value per --source, so the mesh may follow it
      ->take_all();
}

Source parse_sources(const std::vector<std::string>& specs, const Mesh& mesh) {
  Source source;
  for (const std::string& spec : specs)
    for (SourceElement& element : parse_source(spec, mesh).elements)
      source.elements.push_back(std::move(element));
  return source;
}

void check_source_files(const std::vector<std::string>& specs) {
  for (const std::string& spec : specs)
    if (spec.starts_with("poly:") && spec.size() > 5) check_polyline_file(spec.substr(5));
}

void add_signature_flags(CLI::App* cmd, SignatureFlags& flags) {
  cmd->add_option("-n,--samples", flags.samples,
                  "Number of radii n, 1 to " + std::to_string(SignatureOptions::kMaxSamples))
      ->capture_default_str();
  cmd->add_option("--sampling", flags.sampling,
                  "Radius sampling function f: x, x2, x4 or pow:P (f(x) = x^P); r_i = f(i l_s/n)\n"
                  "d_max / f(l_s)")
      ->capture_default_str();
  cmd->add_option("--ls", flags.ls, "Sampling domain [0, l_s]")->capture_default_str();
  cmd->add_flag(
      "--normalized", flags.normalized,
      "Divide radii and lengths by d_max (scale invariant; the paper uses absolute lengths)");
  char chosen[32];
  std::snprintf(chosen, sizeof chosen, "%g", kDefaultConeRadius);
  std::string cone_help =
      "Below C mean edge lengths, take the isocurve length as theta*r, theta the\n"
      "source's cone angle (its angle sum), instead of the field's level-set polygon:\n"
      "the surface's length, not the triangulation's. 0 = off (the paper's GICS); ";
  cone_help += chosen;
  cone_help +=
      " is the\nvalue chosen for remeshed shapes (docs/RESULTS.md section 8). Point and vertex\n"
      "sources (polylines and sets have no cone: their lengths are kept)";
  cmd->add_option("--cone-radius", flags.cone_radius, cone_help)->capture_default_str();
  add_method_option(cmd, flags.method);
}

CLI::Option* add_method_option(CLI::App* cmd, std::string& method) {
  const std::string help =
      method == "heat"
          ? "Geodesic method: heat (Crane et al. 2013; the default here, because this command\n"
            "solves one field per vertex of whole shapes: seconds with heat, minutes with exact\n"
            "on 7k vertices), exact (polyhedral geodesics by window propagation, the paper's\n"
            "choice), fmm (fast marching), dijkstra (edge graph, a lower-quality "
            "baseline)"
          : "Geodesic method: exact (the default: polyhedral geodesics by window propagation,\n"
            "the paper's choice; tens of milliseconds on 7k vertices), heat (Crane et al. 2013:\n"
            "~100x faster, ~2% mean error), fmm (fast marching), dijkstra (edge graph, a\n"
            "lower-quality baseline)";
  return cmd->add_option("-m,--method", method, help)->capture_default_str();
}

SignatureOptions to_signature_options(const SignatureFlags& flags) {
  SignatureOptions o;
  o.samples = flags.samples;
  o.ls = flags.ls;
  o.normalized = flags.normalized;
  o.cone_radius = flags.cone_radius;
  try {
    o.sampling = parse_sampling(flags.sampling);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("--") + e.what());  // "--sampling: ..."
  }
  signature_radii(1.0, o);  // validates n and l_s now, before any work
  return o;
}

}  // namespace gics::cli
