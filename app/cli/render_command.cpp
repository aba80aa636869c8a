// SPDX-License-Identifier: MIT
// `gics render`: the scene the viewer would show, rendered headless (EGL) into a PNG.
#include "cli_common.h"
#include "commands.h"
#include "progress_bar.h"

#include "gics/app/source_view.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/error.h"
#include "gics/render/context.h"
#include "gics/render/renderer.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

namespace gics::cli {
namespace {

struct RenderCommand {
  std::vector<std::string> meshes;
  std::vector<std::string> sources;
  std::vector<std::string> show;
  std::vector<std::string> scalars;
  SignatureFlags flags;
  std::string colormap = "viridis";
  std::string range;
  std::string size = "1280x720";
  int supersample = 2;
  bool transparent = false;
  bool no_overlays = false;
  bool flat = false;
  std::string camera;
  std::string view;
  bool orthographic = false;
  int columns = 0;
  bool own_scale = false;
  int best = 1;
  std::string gl = "auto";
  std::string cache_dir;
  bool no_cache = false;
  std::string out;
};

const std::set<std::string> kLayers = {"field", "signature-distance", "isolines", "curves",
                                       "wireframe"};

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || (in >> rest) || w <= 0 || h <= 0)
    throw InvalidArgument("--size '" + text + "': expected WIDTHxHEIGHT, e.g. 1920x1080");
  return {w, h};
}

std::vector<float> parse_floats(const std::string& text, std::size_t count,
                                const std::string& flag) {
  std::vector<float> values;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stof(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InvalidArgument(flag + " '" + text + "': '" + item + "' is not a number");
    }
  }
  if (values.size() != count)
    throw InvalidArgument(flag + " '" + text + "': expected " + std::to_string(count) +
                          " comma-separated numbers");
  return values;
}

std::set<std::string> layers_of(const RenderCommand& c, bool has_source, std::size_t n_meshes) {
  std::set<std::string> layers;
  for (const std::string& item : c.show) {
    std::istringstream in(item);
    std::string layer;
    while (std::getline(in, layer, ','))
      if (!layer.empty()) {
        if (!kLayers.contains(layer))
          throw InvalidArgument(
              "--show '" + layer +
              "': expected field, signature-distance, isolines, curves or wireframe");
        layers.insert(layer);
      }
  }
  if (layers.empty() && has_source) {
    // What the viewer shows after a click: the field and its contours on one shape; the
    // descriptor-distance heatmap across several.
    if (n_meshes == 1)
      layers = {"field", "isolines", "curves"};
    else
      layers = {"signature-distance", "curves"};
  }
  const bool needs_source = layers.contains("field") || layers.contains("signature-distance") ||
                            layers.contains("isolines") || layers.contains("curves");
  if (needs_source && !has_source)
    throw InvalidArgument("--show field, signature-distance, isolines and curves need a --source");
  if (layers.contains("field") && layers.contains("signature-distance"))
    throw InvalidArgument(
        "--show field and signature-distance both colour the surface: choose one");
  if (layers.contains("isolines") && layers.contains("signature-distance"))
    throw InvalidArgument(
        "--show isolines are drawn on the geodesic field, which signature-distance replaces: use "
        "curves for the contours");
  return layers;
}

void run(const RenderCommand& c) {
  const auto [width, height] = parse_size(c.size);
  if (c.supersample < 1 || c.supersample > 8) throw InvalidArgument("--supersample must be 1 to 8");
  const render::Colormap colormap = render::parse_colormap(c.colormap);
  const render::ContextBackend backend = render::parse_context_backend(c.gl);
  const std::filesystem::path out(c.out);
  if (out.extension() != ".png" && out.extension() != ".PNG")
    throw InvalidArgument(c.out + ": the output must be a .png file");
  if (!c.scalars.empty() && c.scalars.size() != c.meshes.size())
    throw InvalidArgument("--scalar: give one file per mesh (" + std::to_string(c.meshes.size()) +
                          ")");

  std::vector<Mesh> meshes;
  for (const auto& path : c.meshes) meshes.push_back(load_mesh(path).mesh);
  const bool has_source = !c.sources.empty();
  const std::set<std::string> layers = layers_of(c, has_source, meshes.size());
  const SignatureOptions options = to_signature_options(c.flags);
  const Method method = parse_method(c.flags.method);

  render::Scene scene;
  for (std::size_t i = 0; i < meshes.size(); ++i)
    scene.shapes.push_back(std::make_shared<render::ShapeView>(
        std::filesystem::path(c.meshes[i]).stem().string(), meshes[i]));
  scene.scalar.colormap = colormap;
  scene.wireframe = layers.contains("wireframe");
  scene.flat_shading = c.flat;
  scene.columns = c.columns;
  scene.overlays.enabled = !c.no_overlays;

  std::vector<Eigen::VectorXd> fields;  // what colours each shape, for one shared range
  if (!c.scalars.empty()) {
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      Eigen::VectorXd v = read_npy_vector(c.scalars[i]);
      if (v.size() != meshes[i].n_vertices())
        throw InvalidArgument(c.scalars[i] + ": " + std::to_string(v.size()) + " values for " +
                              c.meshes[i] + " with " + std::to_string(meshes[i].n_vertices()) +
                              " vertices");
      scene.shapes[i]->set_scalar(app::to_float(v));
      fields.push_back(std::move(v));
    }
    scene.overlays.colorbar_label = std::filesystem::path(c.scalars[0]).stem().string();
  }
  if (has_source) {
    const Source source = parse_sources(c.sources, meshes[0]);
    const auto solver = make_solver(meshes[0], method);
    const app::SourceView view = app::compute_source_view(meshes[0], *solver, source, options);
    render::ShapeView& shape = *scene.shapes[0];
    shape.set_markers(view.markers);
    if (layers.contains("curves")) shape.set_curves(view.curves);
    if (layers.contains("field")) {
      shape.set_scalar(app::to_float(view.field));
      fields.assign(1, view.field);
      scene.overlays.colorbar_label = "geodesic distance";
    }
    if (layers.contains("isolines")) {
      // Isolines live on the field; without the field layer the surface keeps its base colour.
      if (!layers.contains("field")) {
        shape.set_scalar(app::to_float(view.field));
        scene.scalar.colors = false;
      }
      scene.scalar.isolines = true;
      const double scale = options.normalized ? view.signature.dmax : 1.0;
      for (Eigen::Index i = 0; i < view.signature.radii.size() && i < 128; ++i)
        scene.scalar.isoline_levels.push_back(static_cast<float>(view.signature.radii[i] * scale));
    }
    if (layers.contains("signature-distance")) {
      install_interrupt_handler();
      fields.clear();
      DescriptorOptions d_options;
      d_options.signature = options;
      const std::filesystem::path cache =
          c.cache_dir.empty() ? default_cache_dir() : std::filesystem::path(c.cache_dir);
      for (std::size_t i = 0; i < meshes.size(); ++i) {
        const auto target_solver = make_solver(meshes[i], method);
        Descriptors d;
        {
          ProgressBar bar(std::filesystem::path(c.meshes[i]).filename().string());
          d_options.progress = bar.callback();
          d = c.no_cache ? compute_descriptors(*target_solver, {}, d_options)
                         : cached_descriptors(*target_solver, d_options, cache);
        }
        Eigen::VectorXd distances = distance_map(view.signature, d);
        scene.shapes[i]->set_scalar(app::to_float(distances));
        std::vector<render::Marker> markers = app::best_match_markers(meshes[i], distances, c.best);
        if (i == 0) markers.insert(markers.begin(), view.markers.begin(), view.markers.end());
        scene.shapes[i]->set_markers(std::move(markers));
        fields.push_back(std::move(distances));
      }
      scene.overlays.colorbar_label = "D_GICS to the source";
    }
    scene.overlays.plot = true;
    scene.overlays.plot_title = "signature";
    scene.overlays.plot_x_label = "radius";
    scene.overlays.plot_y_label = "length";
    scene.overlays.plot_series = {app::signature_series(view.signature, scene.shapes[0]->name())};
  }
  scene.scalar.min = 0.0f;
  scene.scalar.max = static_cast<float>(app::finite_max(fields));
  if (!fields.empty()) {
    // Fields from files may be negative: span their finite range.
    double lo = 0.0;
    for (const auto& f : fields)
      for (double v : f)
        if (std::isfinite(v)) lo = std::min(lo, v);
    scene.scalar.min = static_cast<float>(lo);
  }
  if (!(scene.scalar.max > scene.scalar.min)) scene.scalar.max = scene.scalar.min + 1.0f;
  if (!c.range.empty()) {
    const auto r = parse_floats(c.range, 2, "--range");
    if (!(r[1] > r[0])) throw InvalidArgument("--range '" + c.range + "': MAX must exceed MIN");
    scene.scalar.min = r[0];
    scene.scalar.max = r[1];
  }

  const render::CellRect cell = render::Renderer::cell_rect(scene, width, height, 0);
  const float aspect =
      static_cast<float>(cell.width) / static_cast<float>(std::max(cell.height, 1));
  scene.fit_all(aspect);
  if (!c.view.empty()) scene.camera.set_view(render::parse_standard_view(c.view));
  if (!c.camera.empty()) {
    const auto v = parse_floats(c.camera, 3, "--camera");
    float radius = 0.0f;
    for (const auto& s : scene.shapes) radius = std::max(radius, s->radius());
    scene.camera = render::Camera::from_spherical(v[0], v[1], 1.0f);
    scene.camera.fit(glm::vec3(0.0f), radius, aspect);  // the framed radius sets the clip planes
    scene.camera.zoom(v[2] * radius / scene.camera.distance());
  }
  scene.camera.set_orthographic(c.orthographic);
  scene.shared_camera = !c.own_scale;
  for (std::size_t i = 0; i < scene.cell_cameras.size(); ++i) {
    // Per-cell cameras keep the shared view's direction and relative distance.
    render::Camera& cell_camera = scene.cell_cameras[i];
    const float relative = scene.camera.distance() / scene.camera.radius();
    cell_camera = scene.camera;
    cell_camera.fit(glm::vec3(0.0f), scene.shapes[i]->radius(), aspect);
    cell_camera.zoom(relative * scene.shapes[i]->radius() / cell_camera.distance());
  }

  const auto context = render::create_context(backend);
  render::Renderer renderer;
  const render::Image image =
      renderer.render_image(scene, {width, height, c.supersample, c.transparent, !c.no_overlays});
  render::write_png(image, out);
  std::cerr << "gics: wrote " << c.out << " (" << width << "x" << height << ", "
            << context->backend_name() << ")\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto c = std::make_shared<RenderCommand>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render the scene the viewer would show into a PNG, headless (EGL; a hidden GLFW window as\n"
      "fallback). One shape per grid cell. With a source (on the first mesh), by default: the\n"
      "geodesic field, its isolines and isocontour curves at the signature radii for one mesh; "
      "the\n"
      "descriptor-distance heatmap (D_GICS) on every mesh for several, best matches marked.\n"
      "The signature plot, colorbar and shape names are drawn as overlays.");
  cmd->add_option("meshes", c->meshes, "Mesh files; the source lies on the first")->required();
  add_source_option(cmd, c->sources)->required(false);
  cmd->add_option("--show", c->show,
                  "Layers, comma-separated or repeated: field, signature-distance, isolines, "
                  "curves, wireframe");
  cmd->add_option(
      "--scalar", c->scalars,
      "Colour each mesh by per-vertex values from a .npy (one file per mesh, in order), e.g. the\n"
      "per-vertex output of 'gics stability'");
  // The viewer's default: the heatmap needs every vertex's signature, ~100x slower with exact.
  c->flags.method = "heat";
  add_signature_flags(cmd, c->flags);
  cmd->add_option("--colormap", c->colormap, "viridis, magma, coolwarm, turbo or grey")
      ->capture_default_str();
  cmd->add_option("--range", c->range,
                  "MIN,MAX of the colour scale (default: the finite range, shared by all shapes)");
  cmd->add_option("--size", c->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--supersample", c->supersample, "Render at this multiple and average down (1-8)")
      ->capture_default_str();
  cmd->add_flag("--transparent", c->transparent, "Transparent background (alpha 0)");
  cmd->add_flag("--no-overlays", c->no_overlays, "No colorbar, labels or plot");
  cmd->add_flag("--flat", c->flat, "Flat shading");
  cmd->add_option(
      "--camera", c->camera,
      "AZIMUTH,ELEVATION,DISTANCE: degrees about +y and above the xz-plane; distance in units of\n"
      "the largest shape's bounding radius (about 3.6 frames it)");
  cmd->add_option("--view", c->view, "Standard view: front, back, left, right, top, bottom");
  cmd->add_flag("--orthographic", c->orthographic, "Orthographic projection");
  cmd->add_option("--columns", c->columns, "Grid columns (default: ceil(sqrt(#meshes)))");
  cmd->add_flag("--own-scale", c->own_scale,
                "Frame each shape in its own cell (per-cell cameras) instead of one shared scale");
  cmd->add_option("--best", c->best, "Best matches marked on each shape for signature-distance")
      ->capture_default_str();
  cmd->add_option("--gl", c->gl, "OpenGL context: auto, egl or glfw")->capture_default_str();
  cmd->add_option("--cache-dir", c->cache_dir, "Descriptor cache folder (default: the user cache)");
  cmd->add_flag("--no-cache", c->no_cache,
                "Compute descriptors without reading or writing the cache");
  cmd->add_option("-o,--out", c->out, "Output PNG (written atomically)")->required();
  cmd->callback([c]() { run(*c); });
}

}  // namespace gics::cli
