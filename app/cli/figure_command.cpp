// SPDX-License-Identifier: MIT
// `gics figure`: the render preset for a paper: shapes in a row, upright and facing the source,
// the signature plot in its own panel, one colorbar, text at 8 pt for the given width and dpi.
#include "cli_common.h"
#include "commands.h"

#include "gics/app/render_scene.h"
#include "gics/core/support/error.h"
#include "gics/render/context.h"
#include "gics/render/renderer.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

namespace gics::cli {
namespace {

struct FigureCommand {
  app::RenderSceneOptions scene;
  double width_mm = 170.0;
  double dpi = 300.0;
  double font_pt = 8.0;
  int supersample = 2;
  bool transparent = false;
  std::string plot_svg;
  std::string gl = "auto";
  std::string out;
};

// Width over height of the shapes' union as the shared camera shows them.
float projected_aspect(const render::Scene& scene) {
  const glm::mat4 view = scene.camera.view_matrix();
  float x = 0.0f, y = 0.0f;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const render::ShapeView& s = *scene.shapes[i];
    const Eigen::Matrix3f r = render::up_rotation(s.up);
    const glm::mat3 turn(view);
    for (Eigen::Index v = 0; v < s.positions().rows(); ++v) {
      const Eigen::Vector3f p = r * (s.positions().row(v).transpose() - s.center());
      const glm::vec3 c = turn * glm::vec3(p.x(), p.y(), p.z());
      x = std::max(x, std::abs(c.x));
      y = std::max(y, std::abs(c.y));
    }
  }
  return y > 0.0f ? std::clamp(x / y, 0.5f, 2.0f) : 1.0f;
}

void run(const FigureCommand& c, const app::WorkLimits& limits) {
  if (!(c.width_mm >= 10.0 && c.width_mm <= 2000.0))
    throw InvalidArgument("--width-mm must be 10 to 2000");
  if (!(c.dpi >= 50.0 && c.dpi <= 2400.0)) throw InvalidArgument("--dpi must be 50 to 2400");
  if (!(c.font_pt >= 4.0 && c.font_pt <= 24.0)) throw InvalidArgument("--font-pt must be 4 to 24");
  if (c.supersample < 1 || c.supersample > 4) throw InvalidArgument("--supersample must be 1 to 4");
  app::check_render_outputs(c.out, c.plot_svg);
  const std::filesystem::path out(c.out);
  const render::ContextBackend backend = render::parse_context_backend(c.gl);
  const int width = static_cast<int>(std::lround(c.width_mm / 25.4 * c.dpi));
  if (width > app::kMaxImageSide)
    throw InvalidArgument("--width-mm at --dpi gives " + std::to_string(width) +
                          " pixels, more than " + std::to_string(app::kMaxImageSide) +
                          ": lower one of them");
  // The least height the layout below may choose: what is refused here is refused at once.
  app::check_image_memory(limits, width, std::max(16, width / 12), c.supersample);
  // Text of font_pt points at the given resolution.
  const float scale = static_cast<float>(c.font_pt / 72.0 * c.dpi) / render::kFontPixels;

  app::RenderSceneOptions options = c.scene;
  if (options.columns == 0) options.columns = static_cast<int>(options.meshes.size());
  app::RenderScene rendered = build_render_scene(options, limits);
  render::Scene& scene = rendered.scene;
  app::frame_cameras(rendered, 1.0f, "", "", false);
  // The height at which each cell has the shapes' projected aspect (the cell's aspect falls as
  // the height grows).
  const float target = projected_aspect(scene);
  int lo = std::max(16, width / 12), hi = std::max(lo + 1, 2 * width);
  for (int k = 0; k < 40 && hi - lo > 1; ++k) {
    const int mid = (lo + hi) / 2;
    const render::CellRect cell = render::Renderer::cell_rect(scene, width, mid, 0, scale);
    const float aspect =
        static_cast<float>(cell.width) / static_cast<float>(std::max(cell.height, 1));
    (aspect > target ? lo : hi) = mid;
  }
  const int height = std::min(hi, app::kMaxImageSide);
  app::check_image_memory(limits, width, height, c.supersample);
  const render::CellRect cell = render::Renderer::cell_rect(scene, width, height, 0, scale);
  app::frame_cameras(rendered,
                     static_cast<float>(cell.width) / static_cast<float>(std::max(cell.height, 1)),
                     "", "", false);

  const auto context = render::create_context(backend);
  render::Renderer renderer;
  const render::Image image =
      renderer.render_image(scene, {width, height, c.supersample, c.transparent, true, scale});
  render::write_png(image, out);
  if (!c.plot_svg.empty())
    app::write_plot_svg(rendered, c.plot_svg, 80.0, 55.0);  // a column's width
  std::cerr << "gics: wrote " << c.out << " (" << width << "x" << height << " px, " << c.width_mm
            << " mm at " << c.dpi << " dpi, " << context->backend_name() << ")"
            << (c.plot_svg.empty() ? "" : " and " + c.plot_svg) << "\n";
}

}  // namespace

void add_figure_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<FigureCommand>();
  CLI::App* cmd = app.add_subcommand(
      "figure",
      "A figure for a paper: the meshes in one row, upright and turned so the source faces the\n"
      "viewer, the descriptor-distance heatmap (one mesh: the geodesic field) with 14\n"
      "isocontours on the first, best matches marked, the signature plot in a panel at the right\n"
      "and one colorbar below. Sized for print: --width-mm at --dpi, text at --font-pt; the\n"
      "height follows the shapes.");
  add_render_scene_options(cmd, c->scene);
  cmd->get_option("--source")->required();
  cmd->add_option("--width-mm", c->width_mm, "Figure width in millimetres (170: a page)")
      ->capture_default_str();
  cmd->add_option("--dpi", c->dpi, "Resolution in dots per inch")->capture_default_str();
  cmd->add_option("--font-pt", c->font_pt, "Text size in points")->capture_default_str();
  cmd->add_option("--supersample", c->supersample, "Render at this multiple and average down (1-4)")
      ->capture_default_str();
  cmd->add_flag("--transparent", c->transparent, "Transparent background (alpha 0)");
  cmd->add_option("--plot-svg", c->plot_svg, "Also write the signature plot as SVG (vectors)");
  cmd->add_option("--gl", c->gl, "OpenGL context: auto, egl or glfw")->capture_default_str();
  cmd->add_option("-o,--out", c->out, "Output PNG (written atomically)")->required();
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
