// SPDX-License-Identifier: MIT
// Applications of the paper's §6: curvatures and crest lines, soft maps with D_GICS as the
// compatibility term.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/applications/crest_lines.h"
#include "gics/core/applications/curvature.h"
#include "gics/core/applications/soft_map.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

namespace gics::python {

void bind_applications(py::module_& m) {
  m.def(
      "principal_curvatures",
      [](const PyMesh& mesh, int smoothing) {
        CurvatureOptions o;
        o.smoothing = smoothing;
        check_curvature_options(o);
        const Curvature c = [&] {
          py::gil_scoped_release release;
          return principal_curvatures(mesh, o);
        }();
        py::dict d;
        d["normals"] = c.normals;
        d["k_max"] = c.k_max;
        d["k_min"] = c.k_min;
        d["d_max"] = c.d_max;
        d["d_min"] = c.d_min;
        d["mean"] = c.mean();
        d["gaussian"] = c.gaussian();
        return d;
      },
      py::arg("mesh"), py::kw_only(), py::arg("smoothing") = 0,
      "Per-vertex principal curvatures and directions (Rusinkiewicz 2004): a dict of normals,\n"
      "k_max, k_min, d_max, d_min, mean and gaussian; outward normals give a sphere +1/R.");

  py::class_<CrestLine>(m, "CrestLine", "A ridge or valley traced on the surface.")
      .def_property_readonly(
          "type", [](const CrestLine& c) { return std::string(to_string(c.type)); },
          "ridge or valley.")
      .def_property_readonly(
          "positions",
          [](const CrestLine& c) {
            Eigen::MatrixX3d p(static_cast<Eigen::Index>(c.positions.size()), 3);
            for (std::size_t i = 0; i < c.positions.size(); ++i)
              p.row(static_cast<Eigen::Index>(i)) = c.positions[i].transpose();
            return p;
          },
          "(k, 3) points in space.")
      .def_readonly("points", &CrestLine::points, "The points as gics.SurfacePoint.")
      .def_readonly("strength", &CrestLine::strength, "Integral of |k| along the line.")
      .def_readonly("length", &CrestLine::length, "Length in mesh units.")
      .def_readonly("closed", &CrestLine::closed, "Whether the last point repeats the first.")
      .def_property_readonly("source", &CrestLine::source,
                             "The line as a geodesic source (a polyline), for its signature.")
      .def("__repr__", [](const CrestLine& c) {
        return "<gics.CrestLine " + std::string(to_string(c.type)) + ": " +
               std::to_string(c.points.size()) + " points, length " + std::to_string(c.length) +
               ">";
      });
  m.def(
      "crest_lines",
      [](const PyMesh& mesh, bool ridges, bool valleys, double threshold, double min_length,
         int smoothing) {
        CrestLineOptions o;
        o.ridges = ridges;
        o.valleys = valleys;
        o.threshold = threshold;
        o.min_length = min_length;
        o.curvature.smoothing = smoothing;
        check_curvature_options(o.curvature);
        py::gil_scoped_release release;
        return crest_lines(mesh, o).lines;
      },
      py::arg("mesh"), py::kw_only(), py::arg("ridges") = true, py::arg("valleys") = true,
      py::arg("threshold") = 1.0, py::arg("min_length") = 0.0, py::arg("smoothing") = 1,
      "Crest lines (Yoshizawa et al. 2005): ridges first, then valleys, each by decreasing\n"
      "strength; lines weaker than `threshold` (integral of |k|, dimensionless) or shorter than\n"
      "min_length (0: five mean edge lengths) are dropped.");

  m.def(
      "compatibility_matrix",
      [](const PyMesh& a, const PyMesh& b, const std::string& kind, int samples, double ls,
         py::handle sampling, bool normalized, double cone_radius, const std::string& method,
         int threads, py::object progress) {
        CompatibilityOptions o;
        o.kind = parse_compatibility(kind);
        o.signature = signature_options(samples, ls, sampling, normalized, cone_radius);
        o.method = parse_method(method);
        o.threads = checked_threads(threads);
        return run_long(progress, [&](const Progress& p) {
          o.progress = p;
          return compatibility_matrix(a, b, o);
        });
      },
      py::arg("a"), py::arg("b"), py::kw_only(), py::arg("kind") = "gics", GICS_SIGNATURE_KWARGS,
      py::arg("method") = "heat", py::arg("threads") = 0, py::arg("progress") = py::none(),
      "(#Va, #Vb) descriptor distances between every vertex of a and of b (kind gics or wks).");

  m.def(
      "soft_map",
      [](const PyMesh& a, const PyMesh& b, const Eigen::MatrixXd& compatibility, double gamma,
         double t_factor, int max_iterations, double tolerance,
         std::vector<std::pair<int, int>> landmarks, double landmark_weight, int max_vertices,
         py::object progress) {
        SoftMapOptions o;
        o.gamma = gamma;
        o.t_factor = t_factor;
        o.max_iterations = max_iterations;
        o.tolerance = tolerance;
        for (const auto& [s, t] : landmarks) o.landmarks.push_back({s, t});
        o.landmark_weight = landmark_weight;
        o.max_vertices = max_vertices;
        const SoftMap map = run_long(progress, [&](const Progress& p) {
          o.progress = p;
          return soft_map(a, b, compatibility, o);
        });
        py::dict d;
        d["probabilities"] = map.probabilities;
        d["source_mass"] = map.source_mass;
        d["target_mass"] = map.target_mass;
        d["iterations"] = map.iterations;
        d["marginal_error"] = map.marginal_error;
        return d;
      },
      py::arg("a"), py::arg("b"), py::arg("compatibility"), py::kw_only(), py::arg("gamma") = 0.05,
      py::arg("t_factor") = 1.0, py::arg("max_iterations") = 2000, py::arg("tolerance") = 1e-6,
      py::arg("landmarks") = std::vector<std::pair<int, int>>{}, py::arg("landmark_weight") = 1.0,
      py::arg("max_vertices") = 3000, py::arg("progress") = py::none(), R"doc(
A soft map from a to b by entropic optimal transport with heat-kernel convolutions (Solomon et
al. 2015), `compatibility` (#Va, #Vb) its cost (compatibility_matrix). Returns
{"probabilities" (rows sum to 1), "source_mass", "target_mass", "iterations",
"marginal_error"}. landmarks: (source vertex, target vertex) pairs.)doc");
}

}  // namespace gics::python
