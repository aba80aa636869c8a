// SPDX-License-Identifier: MIT
// `gics render`: the scene the viewer would show, rendered headless (EGL) into a PNG.
#include "cli_common.h"
#include "commands.h"

#include "gics/app/render_scene.h"
#include "gics/core/support/error.h"
#include "gics/render/context.h"
#include "gics/render/renderer.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace gics::cli {
namespace {

struct RenderCommand {
  app::RenderSceneOptions scene;
  std::string size = "1280x720";
  int supersample = 2;
  bool transparent = false;
  bool no_overlays = false;
  std::string camera;
  std::string view;
  bool orthographic = false;
  std::string scale = "auto";
  std::string plot_svg;
  std::string gl = "auto";
  std::string out;
};

void run(const RenderCommand& c, const app::WorkLimits& limits) {
  const auto [width, height] = app::parse_size(c.size);
  if (c.supersample < 1 || c.supersample > 8) throw InvalidArgument("--supersample must be 1 to 8");
  app::check_image_memory(limits, width, height, c.supersample);
  float scale = render::figure_scale(width, height);
  if (c.scale != "auto") {
    scale = app::parse_floats(c.scale, 1, "--scale")[0];
    if (!(scale >= 0.1f && scale <= 20.0f))
      throw InvalidArgument("--scale '" + c.scale + "': expected auto or 0.1 to 20");
  }
  const render::ContextBackend backend = render::parse_context_backend(c.gl);
  app::check_render_outputs(c.out, c.plot_svg);
  const std::filesystem::path out(c.out);

  app::RenderScene rendered = build_render_scene(c.scene, limits);
  render::Scene& scene = rendered.scene;
  scene.overlays.enabled = !c.no_overlays;
  const render::CellRect cell = render::Renderer::cell_rect(scene, width, height, 0, scale);
  app::frame_cameras(rendered,
                     static_cast<float>(cell.width) / static_cast<float>(std::max(cell.height, 1)),
                     c.view, c.camera, c.orthographic);

  const auto context = render::create_context(backend);
  render::Renderer renderer;
  render::ExportOptions options{width, height, c.supersample, c.transparent, !c.no_overlays, scale};
  const render::Image image = renderer.render_image(scene, options);
  render::write_png(image, out);
  if (!c.plot_svg.empty()) app::write_plot_svg(rendered, c.plot_svg, 120.0, 80.0);
  std::cerr << "gics: wrote " << c.out << " (" << width << "x" << height << ", "
            << context->backend_name() << ")" << (c.plot_svg.empty() ? "" : " and " + c.plot_svg)
            << "\n";
}

}  // namespace

void add_render_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<RenderCommand>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render the scene the viewer would show into a PNG, headless (EGL; a hidden GLFW window as\n"
      "fallback). One shape per grid cell, upright (--up). With a source (on the first mesh), by\n"
      "default: the geodesic field and 14 isocontours coloured by radius for one mesh; the\n"
      "descriptor-distance heatmap (D_GICS) on every mesh for several, best matches marked; the\n"
      "camera turned so the source faces the viewer. The signature plot, colorbar and shape\n"
      "names are drawn in panels beside the shapes, never over them. See also 'gics figure'.");
  add_render_scene_options(cmd, c->scene);
  cmd->add_option("--size", c->size,
                  "Image size WIDTHxHEIGHT, at most " + std::to_string(app::kMaxImageSide) +
                      " pixels a side")
      ->capture_default_str();
  cmd->add_option("--supersample", c->supersample, "Render at this multiple and average down (1-8)")
      ->capture_default_str();
  cmd->add_option("--scale", c->scale,
                  "Size of text, lines and markers: auto (proportional to the image, 1 at "
                  "1280x720) or a factor")
      ->capture_default_str();
  cmd->add_flag("--transparent", c->transparent, "Transparent background (alpha 0)");
  cmd->add_flag("--no-overlays", c->no_overlays, "No colorbar, labels or plot");
  cmd->add_option(
      "--camera", c->camera,
      "AZIMUTH,ELEVATION,DISTANCE: degrees about the up axis and above the horizontal plane;\n"
      "distance in units of the largest shape's bounding radius (about 3.6 frames it)");
  cmd->add_option("--view", c->view,
                  "Standard view of the upright shapes: front, back, left, right, top, bottom");
  cmd->add_flag("--orthographic", c->orthographic, "Orthographic projection");
  cmd->add_option("--plot-svg", c->plot_svg, "Also write the signature plot as SVG (vectors)");
  cmd->add_option("--gl", c->gl, "OpenGL context: auto, egl or glfw")->capture_default_str();
  cmd->add_option("-o,--out", c->out, "Output PNG (written atomically)")->required();
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
