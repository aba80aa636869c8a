// SPDX-License-Identifier: MIT
#include "gics/app/render_scene.h"

#include "gics/app/output_paths.h"
#include "gics/app/source_view.h"
#include "gics/app/target_map.h"

#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace gics::app {
namespace {

const std::set<std::string> kLayers = {"field", "signature-distance", "isolines", "curves",
                                       "wireframe"};

std::set<std::string> layers_of(const RenderSceneOptions& c, bool has_source,
                                std::size_t n_meshes) {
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
    // What the viewer shows after a click: the field and its isocontours on one shape; the
    // descriptor-distance heatmap across several.
    if (n_meshes == 1)
      layers = {"field", "curves"};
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

int parse_isolines(const std::string& text) {
  if (text == "all") return 0;
  try {
    std::size_t used = 0;
    const int n = std::stoi(text, &used);
    if (used == text.size() && n >= 1 && n <= 1000) return n;
  } catch (const std::exception&) {
  }
  throw InvalidArgument("--isolines '" + text + "': expected a count from 1 to 1000, or all");
}

/// Throws InvalidArgument on an option that needs no mesh to be refused.
void check_scene_options(const RenderSceneOptions& c) {
  render::parse_colormap(c.colormap);
  if (!(c.line_width > 0.0f) || c.line_width > 100.0f)
    throw InvalidArgument("--line-width must be in (0, 100] pixels");
  if (c.columns < 0) throw InvalidArgument("--columns must not be negative");
  parse_isolines(c.isolines);
  if (c.up != "auto") render::parse_up_axis(c.up);
  to_signature_options(c.flags);
  parse_method(c.flags.method);
  map_samples_for(c.map_samples, 1);
}

}  // namespace

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || (in >> rest) || w <= 0 || h <= 0)
    throw InvalidArgument("--size '" + text + "': expected WIDTHxHEIGHT, e.g. 1920x1080");
  if (w > kMaxImageSide || h > kMaxImageSide)
    throw InvalidArgument("--size '" + text + "': at most " + std::to_string(kMaxImageSide) +
                          " pixels a side");
  return {w, h};
}

void check_image_memory(const WorkLimits& limits, int width, int height, int supersample) {
  const double pixels = static_cast<double>(width) * height;
  const double s2 = static_cast<double>(supersample) * supersample;
  // RGBA8: the supersampled frame on the GPU and its copy read back, then the image itself.
  check_memory(limits, 4.0 * pixels * (2.0 * s2 + 1.0),
               "an image of " + std::to_string(width) + "x" + std::to_string(height) +
                   " with supersampling " + std::to_string(supersample));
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
      if (used != item.size() || !std::isfinite(values.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InvalidArgument(flag + " '" + text + "': '" + item + "' is not a number");
    }
  }
  if (values.size() != count)
    throw InvalidArgument(flag + " '" + text + "': expected " + std::to_string(count) +
                          " comma-separated numbers");
  return values;
}

void check_render_outputs(const std::string& png, const std::string& plot_svg) {
  const std::filesystem::path out(png);
  if (out.extension() != ".png" && out.extension() != ".PNG")
    throw InvalidArgument(png + ": the output must be a .png file");
  if (!plot_svg.empty() && std::filesystem::path(plot_svg).extension() != ".svg")
    throw InvalidArgument(plot_svg + ": --plot-svg must name a .svg file");
  check_output_file(out);
  if (!plot_svg.empty()) check_output_file(plot_svg);
}

SceneInput load_scene_input(const RenderSceneOptions& c, const WorkLimits& limits) {
  check_scene_options(c);  // before the meshes are read
  if (!c.scalars.empty() && c.scalars.size() != c.meshes.size())
    throw InvalidArgument("--scalar: give one file per mesh (" + std::to_string(c.meshes.size()) +
                          ")");
  check_source_files(c.sources);
  SceneInput input;
  for (const auto& path : c.meshes) {
    input.meshes.push_back(load_input_mesh(limits, path).mesh);
    input.names.push_back(path);
  }
  for (std::size_t i = 0; i < c.scalars.size(); ++i) {
    Eigen::VectorXd v = read_npy_vector(c.scalars[i]);
    if (v.size() != input.meshes[i].n_vertices())
      throw InvalidArgument(c.scalars[i] + ": " + std::to_string(v.size()) + " values for " +
                            c.meshes[i] + " with " + std::to_string(input.meshes[i].n_vertices()) +
                            " vertices");
    input.scalars.push_back(std::move(v));
  }
  if (!c.scalars.empty()) input.scalar_label = std::filesystem::path(c.scalars[0]).stem().string();
  if (!c.sources.empty()) {
    input.source = parse_sources(c.sources, input.meshes[0]);
    input.source_label = c.sources.size() == 1 ? c.sources[0] : "(source set)";
  }
  return input;
}

RenderScene build_render_scene(const RenderSceneOptions& c, SceneInput input,
                               const WorkLimits& limits, const MeshProgress& progress) {
  check_scene_options(c);
  const render::Colormap colormap = render::parse_colormap(c.colormap);
  const std::vector<Mesh>& meshes = input.meshes;
  if (input.names.size() != meshes.size())
    throw InvalidArgument("give one name per mesh (" + std::to_string(meshes.size()) + ")");
  if (meshes.empty()) throw InvalidArgument("no mesh to render");
  if (!input.scalars.empty() && input.scalars.size() != meshes.size())
    throw InvalidArgument("scalars: give one per mesh (" + std::to_string(meshes.size()) + ")");
  const int isolines = parse_isolines(c.isolines);
  const bool auto_up = c.up == "auto";
  const render::UpAxis up = auto_up ? render::UpAxis::pos_y : render::parse_up_axis(c.up);
  const SignatureOptions options = to_signature_options(c.flags);
  const Method method = parse_method(c.flags.method);

  const bool has_source = input.source.has_value();
  const std::set<std::string> layers = layers_of(c, has_source, meshes.size());
  std::vector<int> map_samples(meshes.size(), 0);  // per mesh: 0 for the full map
  if (layers.contains("signature-distance"))
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      map_samples[i] = map_samples_for(c.map_samples, meshes[i].n_vertices());
      check_memory(
          limits, target_map_bytes(meshes[i].n_vertices(), map_samples[i], options.samples),
          "descriptors of " + input.names[i] + " (" + std::to_string(meshes[i].n_vertices()) +
              " vertices x " + std::to_string(options.samples) + " samples)");
    }

  RenderScene out;
  render::Scene& scene = out.scene;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    auto shape = std::make_shared<render::ShapeView>(
        std::filesystem::path(input.names[i]).stem().string(), meshes[i]);
    shape->up = auto_up ? render::guess_up_axis(shape->positions()) : up;
    scene.shapes.push_back(std::move(shape));
  }
  scene.scalar.colormap = colormap;
  scene.scalar.isoline_width_px = c.line_width;
  scene.curve_width_px = c.line_width;
  scene.curve_outline_px = 0.6f;
  scene.wireframe = layers.contains("wireframe");
  scene.flat_shading = c.flat;
  scene.columns = c.columns;
  scene.shared_camera = !c.own_scale;

  std::vector<Eigen::VectorXd> fields;  // what colours each shape, for one shared range
  if (!input.scalars.empty()) {
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      Eigen::VectorXd& v = input.scalars[i];
      if (v.size() != meshes[i].n_vertices())
        throw InvalidArgument("scalars of " + input.names[i] + ": " + std::to_string(v.size()) +
                              " values for " + std::to_string(meshes[i].n_vertices()) +
                              " vertices");
      scene.shapes[i]->set_scalar(to_float(v));
      fields.push_back(std::move(v));
    }
    scene.overlays.colorbar_label = input.scalar_label;
  }
  if (has_source) {
    const Source& source = *input.source;
    validate(source, meshes[0]);
    const auto solver = make_solver(meshes[0], method);
    const SourceView view = compute_source_view(meshes[0], *solver, source, options, isolines);
    render::ShapeView& shape = *scene.shapes[0];
    out.facing = render::up_rotation(shape.up) * source_normal(meshes[0], source).cast<float>();
    shape.set_markers(view.markers);
    const char* unit = options.normalized ? "" : " (mesh units)";
    if (layers.contains("curves")) {
      shape.set_curves(view.curves);
      scene.overlays.plot_marks = view.plot_marks;
    }
    if (layers.contains("field")) {
      shape.set_scalar(to_float(view.field));
      fields.assign(1, view.field);
      scene.overlays.colorbar_label = std::string("geodesic distance") + unit;
    }
    if (layers.contains("isolines")) {
      // Isolines live on the field; without the field layer the surface keeps its base colour.
      if (!layers.contains("field")) {
        shape.set_scalar(to_float(view.field));
        scene.scalar.colors = false;
      }
      scene.scalar.isolines = true;
      for (std::size_t i = 0; i < view.contour_radii.size() && i < 128; ++i)
        scene.scalar.isoline_levels.push_back(static_cast<float>(view.contour_radii[i]));
    }
    if (layers.contains("signature-distance")) {
      fields.clear();
      DescriptorOptions d_options;
      d_options.signature = options;
      const std::filesystem::path cache =
          c.cache_dir.empty() ? default_cache_dir() : std::filesystem::path(c.cache_dir);
      for (std::size_t i = 0; i < meshes.size(); ++i) {
        const auto target_solver = make_solver(meshes[i], method);
        const std::filesystem::path target_cache = c.no_cache ? std::filesystem::path() : cache;
        Progress mesh_progress = progress ? progress(i) : Progress();
        d_options.progress = mesh_progress;
        Eigen::VectorXd distances = target_distance_map(view.signature, *target_solver, d_options,
                                                        map_samples[i], target_cache);
        d_options.progress = nullptr;
        mesh_progress = nullptr;  // the mesh is done: a bar finishes its line
        scene.shapes[i]->set_scalar(to_float(distances));
        std::vector<render::Marker> markers = best_match_markers(meshes[i], distances, c.best);
        if (i == 0) markers.insert(markers.end(), view.markers.begin(), view.markers.end());
        scene.shapes[i]->set_markers(std::move(markers));
        fields.push_back(std::move(distances));
      }
      scene.overlays.colorbar_label = "D_GICS to the source";
    }
    scene.overlays.plot = true;
    scene.overlays.plot_title =
        "GICS signature of " + scene.shapes[0]->name() + " " + input.source_label;
    scene.overlays.plot_x_label = radius_axis_label(options.normalized);
    scene.overlays.plot_y_label = length_axis_label(options.normalized);
    scene.overlays.plot_series = {signature_series(view.signature, "")};
    out.plot.title = scene.overlays.plot_title;
    out.plot.x_label = scene.overlays.plot_x_label;
    out.plot.y_label = scene.overlays.plot_y_label;
    out.plot.marks = scene.overlays.plot_marks;
  }
  scene.scalar.min = 0.0f;
  scene.scalar.max = static_cast<float>(finite_max(fields));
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
  return out;
}

void frame_cameras(RenderScene& rendered, float aspect, const std::string& view,
                   const std::string& camera, bool orthographic) {
  render::Scene& scene = rendered.scene;
  if (!view.empty())
    scene.camera.set_view(render::parse_standard_view(view));
  else if (rendered.facing.squaredNorm() > 0.0f)
    scene.camera.face({rendered.facing.x(), rendered.facing.y(), rendered.facing.z()});
  scene.camera.set_orthographic(orthographic);
  scene.fit_all(aspect);
  if (!camera.empty()) {
    const auto v = parse_floats(camera, 3, "--camera");
    float radius = 0.0f;
    for (const auto& s : scene.shapes) radius = std::max(radius, s->radius());
    scene.camera = render::Camera::from_spherical(v[0], v[1], 1.0f);
    scene.camera.fit(glm::vec3(0.0f), radius, aspect);  // the framed radius sets the clip planes
    scene.camera.zoom(v[2] * radius / scene.camera.distance());
    scene.camera.set_orthographic(orthographic);
    for (std::size_t i = 0; i < scene.cell_cameras.size(); ++i) {
      // Per-cell cameras keep the given direction and relative distance.
      render::Camera& cell_camera = scene.cell_cameras[i];
      const float relative = scene.camera.distance() / scene.camera.radius();
      cell_camera = scene.camera;
      cell_camera.fit(glm::vec3(0.0f), scene.shapes[i]->radius(), aspect);
      cell_camera.zoom(relative * scene.shapes[i]->radius() / cell_camera.distance());
    }
  }
}

void write_plot_svg(const RenderScene& scene, const std::filesystem::path& path, double width_mm,
                    double height_mm) {
  if (scene.scene.overlays.plot_series.empty())
    throw InvalidArgument("--plot-svg needs a --source: there is no signature to plot");
  PlotSvgOptions o = scene.plot;
  o.width = width_mm;
  o.height = height_mm;
  o.millimetres = true;
  const std::string svg = plot_svg(scene.scene.overlays.plot_series, o);
  write_file_atomically(path, [&](std::ostream& out) { out << svg; });
}

}  // namespace gics::app
