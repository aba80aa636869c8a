// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "progress_bar.h"

#include "gics/core/signature/sampled_map.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace gics::cli {

CLI::Option* add_threads_option(CLI::App* cmd, int& threads) {
  return cmd
      ->add_option("-j,--threads", threads,
                   "Worker threads (0: one per core; more than one per core are capped)")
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

void add_signature_flags(CLI::App* cmd, app::SignatureFlags& flags) {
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

void add_work_limit_options(CLI::App& top, app::WorkLimits& limits) {
  limits.read.limit_option = "--max-faces";  // what the readers' refusals tell the user to raise
  top.add_option("--max-faces", limits.read.max_faces,
                 "Refuse mesh files that declare more faces (or vertices) than this, before "
                 "reading them")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  top.add_option("--max-memory", limits.max_memory,
                 "Refuse work whose estimated memory exceeds SIZE (e.g. 8G, 512M; default: half "
                 "the physical memory), checked before the work starts")
      ->transform(CLI::AsSizeValue(false));
}

// The help text below names the defaults.
static_assert(kSampledMapFrom == 20'000 && kSampledMapSamples == 2'000,
              "update the --map-samples help text");

CLI::Option* add_map_samples_option(CLI::App* cmd, std::string& value) {
  return cmd
      ->add_option("--map-samples", value,
                   "Vertices whose descriptors the map is computed from: auto (2000 "
                   "farthest-point\nsamples on targets of 20000 vertices or more, else all), all, "
                   "or a count. A\nsampled map is exact at the samples and around the 64 best, "
                   "interpolated\nelsewhere (docs/RESULTS.md section 6)")
      ->capture_default_str();
}

void add_render_scene_options(CLI::App* cmd, app::RenderSceneOptions& c) {
  cmd->add_option("meshes", c.meshes, "Mesh files; the source lies on the first")->required();
  cmd->add_option("--show", c.show,
                  "Layers, comma-separated or repeated: field, signature-distance, isolines, "
                  "curves, wireframe");
  add_source_option(cmd, c.sources)->required(false);
  cmd->add_option(
      "--scalar", c.scalars,
      "Colour each mesh by per-vertex values from a .npy (one file per mesh, in order), e.g. the\n"
      "per-vertex output of 'gics stability'");
  // The viewer's default: the heatmap needs every vertex's signature, ~100x slower with exact.
  c.flags.method = "heat";
  add_signature_flags(cmd, c.flags);
  cmd->add_option("--colormap", c.colormap, "viridis, magma, coolwarm, turbo or grey")
      ->capture_default_str();
  cmd->add_option("--range", c.range,
                  "MIN,MAX of the colour scale (default: the finite range, shared by all shapes)");
  cmd->add_option("--up", c.up,
                  "Axis of the meshes drawn upward: +x, -x, +y, -y, +z, -z, or auto: per mesh, +y\n"
                  "or +z, whichever has the widest lowest 2% slab (shapes stand on their feet;\n"
                  "+y for spot and bob, +z for TOSCA)")
      ->capture_default_str();
  cmd->add_option("--isolines", c.isolines,
                  "Isocontours drawn: a count, at signature radii spread evenly in radius, or all\n"
                  "(every signature radius)")
      ->capture_default_str();
  cmd->add_option("--line-width", c.line_width,
                  "Width of isocontours and isolines in pixels (at 1280x720; exports scale it)")
      ->capture_default_str();
  cmd->add_flag("--flat", c.flat, "Flat shading");
  cmd->add_option("--columns", c.columns, "Grid columns (default: the largest cells)");
  cmd->add_flag("--own-scale", c.own_scale,
                "Frame each shape in its own cell (per-cell cameras) instead of one shared scale");
  cmd->add_option("--best", c.best, "Best matches marked on each shape for signature-distance")
      ->capture_default_str();
  cmd->add_option("--cache-dir", c.cache_dir, "Descriptor cache folder (default: the user cache)");
  cmd->add_flag("--no-cache", c.no_cache,
                "Compute descriptors without reading or writing the cache");
  add_map_samples_option(cmd, c.map_samples);
}

app::RenderScene build_render_scene(const app::RenderSceneOptions& o,
                                    const app::WorkLimits& limits) {
  app::SceneInput input = app::load_scene_input(o, limits);
  std::vector<std::string> labels;
  for (const std::string& name : input.names)
    labels.push_back(std::filesystem::path(name).filename().string());
  // One bar a mesh, labelled with its file name; the first one makes Ctrl-C cancel.
  const app::MeshProgress bars = [&labels](std::size_t mesh) -> Progress {
    install_interrupt_handler();
    auto bar = std::make_shared<ProgressBar>(labels[mesh]);
    return [bar](double f) { return bar->update(f); };
  };
  return app::build_render_scene(o, std::move(input), limits, bars);
}

}  // namespace gics::cli
