// SPDX-License-Identifier: MIT
// The GICS signature, its distance, all-vertex descriptors and their files, distance maps,
// isocontours and the signatures of curves.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/signature/curve_signature.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/signature/isocontour.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>

namespace gics::python {
namespace {

RadiusMatching parse_matching(const std::string& name) {
  if (name == "absolute") return RadiusMatching::absolute;
  if (name == "relative") return RadiusMatching::relative;
  throw InvalidArgument("matching '" + name + "': expected absolute or relative");
}

Eigen::VectorXd field_of(const PyMesh& mesh, py::handle field_in) {
  const auto f = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(field_in);
  if (!f || f.ndim() != 1 || f.shape(0) != mesh.n_vertices())
    throw InvalidArgument("field must be a 1-D array of one value per vertex (" +
                          std::to_string(mesh.n_vertices()) + ")");
  return Eigen::Map<const Eigen::VectorXd>(f.data(), f.shape(0));
}

py::dict options_dict(const SignatureOptions& o) {
  py::dict d;
  d["samples"] = o.samples;
  d["ls"] = o.ls;
  d["sampling"] = o.sampling.name;
  d["normalized"] = o.normalized;
  d["cone_radius"] = o.cone_radius;
  return d;
}

std::vector<Signature> signatures_of(py::iterable items) {
  std::vector<Signature> out;
  for (py::handle item : items) out.push_back(item.cast<Signature>());
  return out;
}

}  // namespace

void bind_signature(py::module_& m) {
  py::class_<Signature>(m, "Signature",
                        "A GICS signature: isocontour lengths at n radii of one source's field.")
      .def_readonly("radii", &Signature::radii, "(n,) radii, ascending; the last is d_max.")
      .def_readonly("lengths", &Signature::lengths, "(n,) isocontour lengths l(r_i).")
      .def_readonly("components", &Signature::components,
                    "(n,) isocontour components c(r_i), or empty when not counted.")
      .def_readonly("dmax", &Signature::dmax, "Largest finite distance of the field.")
      .def("__len__", [](const Signature& s) { return s.radii.size(); })
      .def("__repr__", [](const Signature& s) {
        return "<gics.Signature: " + std::to_string(s.radii.size()) + " samples, d_max " +
               std::to_string(s.dmax) + ">";
      });

  m.def(
      "signature",
      [](py::handle mesh_or_solver, py::object source, py::object field, int samples, double ls,
         py::handle sampling, bool normalized, double cone_radius, bool components,
         const std::string& method, double cone_angle) {
        const SignatureOptions o =
            signature_options(samples, ls, sampling, normalized, cone_radius, components);
        if (source.is_none() == field.is_none())
          throw InvalidArgument("give either a source or a field (not both)");
        if (!field.is_none()) {
          const std::shared_ptr<PyMesh> mesh = mesh_of(mesh_or_solver);
          const Eigen::VectorXd f = field_of(*mesh, field);
          py::gil_scoped_release release;
          return signature(*mesh, f, o, cone_angle);
        }
        const std::shared_ptr<BoundSolver> solver = solver_of(mesh_or_solver, method);
        const Source s = to_source(source);
        py::gil_scoped_release release;
        return signature(*solver->solver, s, o);
      },
      py::arg("mesh"), py::arg("source") = py::none(), py::kw_only(), py::arg("field") = py::none(),
      GICS_SIGNATURE_KWARGS, py::arg("components") = true, py::arg("method") = "exact",
      py::arg("cone_angle") = 0.0, R"doc(
The GICS of a source (or of a given per-vertex field): isocontour lengths at n radii
r_i = f(i l_s / n) d_max / f(l_s), f the sampling ("x", "x2", "x4", "pow:P" or an exponent).

mesh: a gics.Mesh (a solver of `method` is made) or a gics.GeodesicSolver (its method is used).
normalized=True divides radii and lengths by d_max (scale invariant; the paper does not).
cone_radius=C > 0: below C mean edge lengths the length is theta*r, theta the source's cone angle
(its angle sum), not the field's level-set polygon (the "r" variants, gics:x4r; issue 19). With
field= the source is unknown: give its cone angle as cone_angle=.)doc");

  m.def(
      "signature_radii",
      [](double dmax, int samples, double ls, py::handle sampling, bool normalized,
         double cone_radius) {
        return signature_radii(dmax,
                               signature_options(samples, ls, sampling, normalized, cone_radius));
      },
      py::arg("dmax"), py::kw_only(), GICS_SIGNATURE_KWARGS,
      "The n radii of a signature for a given d_max.");

  m.def(
      "signature_distance",
      [](const Signature& x, const Signature& y, const std::string& matching, bool directed) {
        const RadiusMatching mt = parse_matching(matching);
        return directed ? signature_distance_directed(x, y, mt) : signature_distance(x, y, mt);
      },
      py::arg("x"), py::arg("y"), py::kw_only(), py::arg("matching") = "absolute",
      py::arg("directed") = false, R"doc(
D_GICS(x, y) = (D_g(x, y) + D_g(y, x)) / 2, D_g the sum of |l_x - l_y| / |l_x + l_y| over the
compared samples (METHOD.md). matching="absolute" reads y at x's radii (the paper's);
"relative" compares sample i with sample i (equal n). directed=True returns D_g(x, y).)doc");

  py::class_<Descriptors>(m, "Descriptors", R"doc(
Signatures of many vertices of one shape: `lengths` is the (#vertices, n) float32 matrix (row k
describes vertices[k]), `dmax` each row's d_max, `unit_radii` the radii for d_max = 1.)doc")
      .def_property_readonly(
          "vertices", [](const Descriptors& d) { return to_numpy(std::vector<int>(d.vertices)); },
          "Described vertex ids, ascending.")
      .def_readonly("lengths", &Descriptors::lengths, "(#vertices, n) float32 lengths.")
      .def_readonly("dmax", &Descriptors::dmax, "(#vertices,) d_max of each row.")
      .def_readonly("unit_radii", &Descriptors::unit_radii,
                    "(n,) radii for d_max = 1: row k's radii are unit_radii * dmax[k] (unit_radii\n"
                    "alone when normalized).")
      .def_property_readonly(
          "method", [](const Descriptors& d) { return std::string(to_string(d.method)); },
          "The geodesic method of the fields.")
      .def_readonly("mesh_checksum", &Descriptors::mesh_checksum,
                    "Mesh.checksum of the described mesh.")
      .def_property_readonly(
          "options", [](const Descriptors& d) { return options_dict(d.options); },
          "The signature options: samples, ls, sampling, normalized.")
      .def("signature", &Descriptors::signature, py::arg("row"),
           "Row `row` as a gics.Signature (without component counts).")
      .def(
          "save",
          [](const Descriptors& d, const std::filesystem::path& path) {
            py::gil_scoped_release release;
            save_descriptors(path, d);
          },
          py::arg("path"),
          "Writes FILE.npy (the matrix) and FILE.json (the rest) together, atomically, as\n"
          "`gics descriptors` does.")
      .def("__len__", [](const Descriptors& d) { return d.vertices.size(); })
      .def("__repr__", [](const Descriptors& d) {
        return "<gics.Descriptors: " + std::to_string(d.vertices.size()) + " vertices x " +
               std::to_string(d.lengths.cols()) + " samples, " + std::string(to_string(d.method)) +
               ">";
      });

  m.def(
      "descriptors",
      [](py::handle mesh_or_solver, py::object vertices, int samples, double ls,
         py::handle sampling, bool normalized, double cone_radius, const std::string& method,
         int threads, py::object batch, py::object cache_dir, py::object progress) {
        DescriptorOptions o;
        o.signature = signature_options(samples, ls, sampling, normalized, cone_radius, false);
        o.threads = threads;
        const std::shared_ptr<BoundSolver> solver = solver_of(mesh_or_solver, method);
        // Cancellation is checked between batches: small ones where each source costs tens of
        // milliseconds, so that Ctrl-C stops within a second; heat's batches are its
        // multi-right-hand-side solves, cheap per source.
        o.batch = batch.is_none() ? (solver->solver->method() == Method::heat ? 32 : 4)
                                  : batch.cast<int>();
        if (o.batch < 1) throw InvalidArgument("batch must be at least 1");
        const std::vector<int> ids = to_vertex_list(vertices, solver->mesh->n_vertices());
        if (!cache_dir.is_none() && !ids.empty())
          throw InvalidArgument("cache_dir caches all-vertex descriptors: give vertices=None");
        const std::filesystem::path cache = cache_dir_of(cache_dir);
        return run_long(progress, [&](const Progress& p) {
          o.progress = p;
          return cache.empty() ? compute_descriptors(*solver->solver, ids, o)
                               : cached_descriptors(*solver->solver, o, cache);
        });
      },
      py::arg("mesh"), py::arg("vertices") = py::none(), py::kw_only(), GICS_SIGNATURE_KWARGS,
      py::arg("method") = "heat", py::arg("threads") = 0, py::arg("batch") = py::none(),
      py::arg("cache_dir") = py::none(), py::arg("progress") = py::none(), R"doc(
GICS descriptors of `vertices` (None: all), as `gics descriptors` computes them: one field per
vertex (method "heat" by default, batched), its signature a row of the float32 matrix.
threads=0 uses one per core; the result depends neither on it nor on batch (sources per solver
call; None: 32 for heat, 4 for the slower methods, so that a cancel takes effect at once). cache_dir: a folder (or True for
the user cache) to read matching all-vertex descriptors from, or to save them into.
progress(fraction) is called as batches finish; returning False raises gics.Cancelled, and
Ctrl-C stops the work within a batch (KeyboardInterrupt).)doc");

  m.def("load_descriptors", &load_descriptors, py::arg("path"),
        "Reads FILE.npy and FILE.json written by Descriptors.save or `gics descriptors`.");
  m.def(
      "merge_descriptors",
      [](const std::vector<const Descriptors*>& parts) {
        py::gil_scoped_release release;
        return merge_descriptors(parts);
      },
      py::arg("parts"), R"doc(
One Descriptors from parts of the same mesh (mesh_checksum), options, method and unit_radii over
disjoint vertex sets, its rows sorted by vertex and copied unchanged: the blocks of a shape
computed apart merge into the matrix that one all-vertex call gives (save() then writes the
files `gics descriptors` writes). Raises InvalidArgument when parts do not match or overlap.)doc");
  m.def(
      "distance_map",
      [](const Signature& source, const Descriptors& target) {
        py::gil_scoped_release release;
        return distance_map(source, target);
      },
      py::arg("source"), py::arg("target"),
      "D_GICS from a signature to every row of `target` (a vertex's own row gives 0).");

  m.def(
      "isocontours",
      [](const PyMesh& mesh, py::handle field_in, double radius, bool closed) {
        const Eigen::VectorXd f = field_of(mesh, field_in);
        const Isocontours c = [&] {
          py::gil_scoped_release release;
          return isocontours(mesh, f, radius);
        }();
        py::list curves;
        for (const IsoCurve& curve : c.curves) {
          Eigen::MatrixX3d points(static_cast<Eigen::Index>(curve.points.size()), 3);
          for (std::size_t i = 0; i < curve.points.size(); ++i)
            points.row(static_cast<Eigen::Index>(i)) = curve.points[i].transpose();
          if (closed)
            curves.append(py::make_tuple(std::move(points), curve.closed));
          else
            curves.append(std::move(points));
        }
        return curves;
      },
      py::arg("mesh"), py::arg("field"), py::arg("radius"), py::kw_only(),
      py::arg("closed") = false, R"doc(
The level set {field = radius} as one (k, 3) array of points per connected component (a closed
loop does not repeat its first point). closed=True gives (points, is_closed) pairs.)doc");

  m.def(
      "isocontour_lengths",
      [](const PyMesh& mesh, py::handle field_in, std::vector<double> radii, bool components) {
        const Eigen::VectorXd f = field_of(mesh, field_in);
        if (!std::is_sorted(radii.begin(), radii.end()))
          throw InvalidArgument("radii must be sorted ascending");
        const LevelSetMeasures r = [&] {
          py::gil_scoped_release release;
          return level_set_measures(mesh, f, radii, components);
        }();
        if (components) return py::object(py::make_tuple(r.lengths, r.components));
        return py::object(py::cast(r.lengths));
      },
      py::arg("mesh"), py::arg("field"), py::arg("radii"), py::kw_only(),
      py::arg("components") = false,
      "Total isocontour length at each radius (ascending), in one sweep; with components=True\n"
      "also the number of components: (lengths, components).");

  m.def(
      "curve_signatures",
      [](py::handle mesh_or_solver, py::iterable curves, int samples, double ls,
         py::handle sampling, bool normalized, double cone_radius, const std::string& method,
         py::object progress) {
        const SignatureOptions o =
            signature_options(samples, ls, sampling, normalized, cone_radius);
        const std::shared_ptr<BoundSolver> solver = solver_of(mesh_or_solver, method);
        std::vector<SurfacePolyline> lines;
        for (py::handle item : curves) {
          const py::object as_source = py::hasattr(item, "source") && !py::isinstance<Source>(item)
                                           ? item.attr("source")
                                           : py::reinterpret_borrow<py::object>(item);
          const Source s = to_source(as_source);
          if (s.elements.size() != 1 || !std::holds_alternative<SurfacePolyline>(s.elements[0]))
            throw InvalidArgument("curve " + std::to_string(lines.size()) +
                                  " is not a single polyline (gics.polyline or a CrestLine)");
          lines.push_back(std::get<SurfacePolyline>(s.elements[0]));
        }
        return run_long(progress, [&](const Progress& p) {
          return curve_signatures(*solver->solver, lines, o, p);
        });
      },
      py::arg("mesh"), py::arg("curves"), py::kw_only(), GICS_SIGNATURE_KWARGS,
      py::arg("method") = "exact", py::arg("progress") = py::none(),
      "The signature of each curve (gics.polyline sources or CrestLines): the GICS of the\n"
      "field whose source is the whole curve (paper §6.1).");

  m.def(
      "signature_distance_matrix",
      [](py::iterable a, py::iterable b) {
        const std::vector<Signature> sa = signatures_of(a), sb = signatures_of(b);
        py::gil_scoped_release release;
        return signature_distance_matrix(sa, sb);
      },
      py::arg("a"), py::arg("b"), "(len(a), len(b)) matrix of D_GICS between signatures.");
}

}  // namespace gics::python
