// SPDX-License-Identifier: MIT
// gics.render(): the scene of `gics render` (gics/app/render_scene.h), headless, into an RGBA
// array.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/app/render_scene.h"
#include "gics/core/support/error.h"
#include "gics/render/context.h"
#include "gics/render/renderer.h"

#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

namespace gics::python {
namespace {

std::vector<std::string> layers_of(py::handle show) {
  if (show.is_none()) return {};
  if (py::isinstance<py::str>(show)) return {show.cast<std::string>()};
  return show.cast<std::vector<std::string>>();
}

std::string join_floats(const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << values[i];
  return out.str();
}

}  // namespace

void bind_render(py::module_& m) {
  m.def(
      "render",
      [](py::handle meshes_in, py::object source, py::object names, py::object scalars,
         std::string scalar_label, py::object show, std::pair<int, int> size, int supersample,
         py::object scale, bool transparent, bool overlays, std::string view, py::object camera,
         bool orthographic, std::string colormap, py::object range, std::string up,
         py::object isolines, float line_width, bool flat, int columns, bool own_scale, int best,
         int samples, double ls, py::handle sampling, bool normalized, double cone_radius,
         std::string method, py::object cache_dir, py::object map_samples, std::string gl,
         py::object progress) {
        app::RenderSceneOptions o;
        o.map_samples = py::str(map_samples).cast<std::string>();
        o.show = layers_of(show);
        o.colormap = colormap;
        if (!range.is_none()) o.range = join_floats(range.cast<std::vector<double>>());
        o.up = up;
        o.isolines = py::str(isolines).cast<std::string>();
        o.line_width = line_width;
        o.flat = flat;
        o.columns = columns;
        o.own_scale = own_scale;
        if (best < 0 || best > 1000) throw InvalidArgument("best must be 0 to 1000 matches");
        o.best = best;
        o.flags.samples = samples;
        o.flags.ls = ls;
        o.flags.normalized = normalized;
        o.flags.cone_radius = cone_radius;
        o.flags.method = method;
        const SignatureOptions checked =
            signature_options(samples, ls, sampling, normalized, cone_radius);
        o.flags.sampling = py::isinstance<py::str>(sampling)
                               ? sampling.cast<std::string>()
                               : "pow:" + std::to_string(checked.sampling.exponent);
        const std::filesystem::path cache = cache_dir_of(cache_dir);
        o.no_cache = cache.empty();
        o.cache_dir = cache.string();

        const auto [width, height] = size;
        if (width < 1 || height < 1 || width > app::kMaxImageSide || height > app::kMaxImageSide)
          throw InvalidArgument("size must be (width, height), each 1 to " +
                                std::to_string(app::kMaxImageSide) + " pixels");
        if (supersample < 1 || supersample > 8) throw InvalidArgument("supersample must be 1 to 8");
        const app::WorkLimits limits = python_limits();
        app::check_image_memory(limits, width, height, supersample);
        float pixel_scale = render::figure_scale(width, height);
        if (!scale.is_none() &&
            !(py::isinstance<py::str>(scale) && scale.cast<std::string>() == "auto")) {
          pixel_scale = scale.cast<float>();
          if (!(pixel_scale >= 0.1f && pixel_scale <= 20.0f))
            throw InvalidArgument("scale must be 'auto' or 0.1 to 20");
        }
        std::string camera_text;
        if (!camera.is_none()) camera_text = join_floats(camera.cast<std::vector<double>>());
        const render::ContextBackend backend = render::parse_context_backend(gl);

        app::SceneInput input;
        std::vector<std::shared_ptr<PyMesh>> meshes;
        if (py::isinstance<PyMesh>(meshes_in))
          meshes.push_back(meshes_in.cast<std::shared_ptr<PyMesh>>());
        else
          for (py::handle item : meshes_in) meshes.push_back(mesh_of(item));
        std::vector<std::string> given_names =
            names.is_none() ? std::vector<std::string>{} : names.cast<std::vector<std::string>>();
        if (!given_names.empty() && given_names.size() != meshes.size())
          throw InvalidArgument("names: give one per mesh (" + std::to_string(meshes.size()) + ")");
        for (std::size_t i = 0; i < meshes.size(); ++i) {
          input.meshes.push_back(*meshes[i]);
          input.names.push_back(given_names.empty() ? meshes[i]->name : given_names[i]);
        }
        if (!scalars.is_none()) {
          // One array for one mesh may be given as itself, not as a list of one.
          const bool one_array = py::isinstance<py::array>(scalars) &&
                                 py::reinterpret_borrow<py::array>(scalars).ndim() == 1;
          py::list per_mesh = one_array ? py::list() : py::list(scalars);
          if (one_array) per_mesh.append(scalars);
          if (per_mesh.size() != meshes.size())
            throw InvalidArgument("scalars: give one 1-D array per mesh (" +
                                  std::to_string(meshes.size()) + "), got " +
                                  std::to_string(per_mesh.size()));
          for (py::handle s : per_mesh) {
            const auto a =
                py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(s);
            if (!a || a.ndim() != 1) throw InvalidArgument("scalars: one 1-D array per mesh");
            input.scalars.emplace_back(Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0)));
          }
          input.scalar_label = scalar_label;
        }
        if (!source.is_none()) {
          input.source = to_source(source);
          // As the CLI names it: "v:12", "f:3:0.2,0.3", ... ("(source set)" for several).
          std::string label = py::repr(py::cast(*input.source)).cast<std::string>();
          if (label.starts_with("gics.Source(") && label.ends_with(")"))
            label = label.substr(12, label.size() - 13);
          input.source_label = input.source->elements.size() == 1 ? label : "(source set)";
        }

        std::vector<std::uint8_t> rgba = run_long(progress, [&](const Progress& p) {
          // The descriptors' progress over all meshes: mesh i covers [i/n, (i+1)/n].
          const double n = static_cast<double>(input.meshes.size());
          const app::MeshProgress per_mesh = [&p, n](std::size_t i) -> Progress {
            if (!p) return {};
            return [&p, i, n](double f) { return p((static_cast<double>(i) + f) / n); };
          };
          app::RenderScene rendered =
              app::build_render_scene(o, std::move(input), limits, per_mesh);
          render::Scene& scene = rendered.scene;
          scene.overlays.enabled = overlays;
          const render::CellRect cell =
              render::Renderer::cell_rect(scene, width, height, 0, pixel_scale);
          app::frame_cameras(
              rendered,
              static_cast<float>(cell.width) / static_cast<float>(std::max(cell.height, 1)), view,
              camera_text, orthographic);
          const auto context = render::create_context(backend);
          render::Renderer renderer;
          const render::ExportOptions options{width,       height,   supersample,
                                              transparent, overlays, pixel_scale};
          return std::move(renderer.render_image(scene, options).rgba);
        });
        auto array = to_numpy(std::move(rgba));
        return array.reshape(
            {static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t{4}});
      },
      py::arg("meshes"), py::arg("source") = py::none(), py::kw_only(),
      py::arg("names") = py::none(), py::arg("scalars") = py::none(), py::arg("scalar_label") = "",
      py::arg("show") = py::none(), py::arg("size") = std::pair<int, int>{1280, 720},
      py::arg("supersample") = 2, py::arg("scale") = "auto", py::arg("transparent") = false,
      py::arg("overlays") = true, py::arg("view") = "", py::arg("camera") = py::none(),
      py::arg("orthographic") = false, py::arg("colormap") = "viridis",
      py::arg("range") = py::none(), py::arg("up") = "auto", py::arg("isolines") = 14,
      py::arg("line_width") = 2.0f, py::arg("flat") = false, py::arg("columns") = 0,
      py::arg("own_scale") = false, py::arg("best") = 1, GICS_SIGNATURE_KWARGS,
      py::arg("method") = "heat", py::arg("cache_dir") = py::none(),
      py::arg("map_samples") = "auto", py::arg("gl") = "auto", py::arg("progress") = py::none(),
      R"doc(
Renders what `gics render` draws into an (height, width, 4) uint8 RGBA array, headless (EGL).

meshes: a Mesh or a list of them, one grid cell each, upright (`up`: auto, +y, -z, ...).
source: on the first mesh; by default one mesh shows its geodesic field and isocontours, several
show the D_GICS heatmap to the source's signature on every mesh, best matches marked.
show: layers ("field", "signature-distance", "isolines", "curves", "wireframe").
scalars: one per-vertex array per mesh to colour by (colormap, range=(min, max)); for one mesh
the array itself.
size=(width, height); scale: "auto" (text and lines proportional to the image) or a factor;
view: front, back, left, right, top, bottom; camera=(azimuth, elevation, distance).
method: the geodesics, "heat" as in `gics render` (work over every vertex defaults to heat, one
field to exact: the package's rule); method="exact" makes the heatmap's all-vertex descriptors
exact, minutes per shape the first time. cache_dir: None (the default: nothing is written) to
compute those descriptors without a cache, True for the user cache that `gics` shares, or a
folder. map_samples: "auto" (heatmaps of meshes of 20000 vertices
or more from 2000 farthest-point samples, see gics.SampledTarget), "all" or a count.)doc");
}

}  // namespace gics::python
