// SPDX-License-Identifier: MIT
// The GICS signature, its distance, all-vertex descriptors and their files, distance maps,
// isocontours and the signatures of curves.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/app/work_limits.h"
#include "gics/core/signature/curve_signature.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/signature/isocontour.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cmath>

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
  // +inf marks vertices the source does not reach; a NaN is a mistake, not "unreachable".
  for (py::ssize_t i = 0; i < f.shape(0); ++i)
    if (std::isnan(f.data()[i]))
      throw InvalidArgument("field is NaN at vertex " + std::to_string(i) +
                            " (use inf for vertices the source does not reach)");
  return Eigen::Map<const Eigen::VectorXd>(f.data(), f.shape(0));
}

/// A 1-D float64 array of `what` (copied), finite unless `allow_inf`.
Eigen::VectorXd vector_of(py::handle in, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(in);
  if (!a || a.ndim() != 1) throw InvalidArgument(what + " must be a 1-D array of numbers");
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InvalidArgument(what + "[" + std::to_string(i) + "] is not finite");
  return v;
}

/// A signature from its parts, checked as signature() would make it: n >= 1 radii strictly
/// ascending and non-negative, n finite non-negative lengths, d_max > 0, n counts or none.
Signature make_signature(py::handle radii, py::handle lengths, double dmax, py::handle components) {
  Signature s;
  s.radii = vector_of(radii, "radii");
  s.lengths = vector_of(lengths, "lengths");
  if (s.radii.size() < 1) throw InvalidArgument("a signature needs at least one radius");
  if (s.lengths.size() != s.radii.size())
    throw InvalidArgument("lengths has " + std::to_string(s.lengths.size()) + " values for " +
                          std::to_string(s.radii.size()) + " radii");
  for (Eigen::Index i = 0; i < s.radii.size(); ++i) {
    if (s.radii[i] < 0 || (i > 0 && !(s.radii[i] > s.radii[i - 1])))
      throw InvalidArgument("radii must be non-negative and strictly ascending (radii[" +
                            std::to_string(i) + "])");
    if (s.lengths[i] < 0) throw InvalidArgument("lengths[" + std::to_string(i) + "] is negative");
  }
  if (!(dmax > 0) || !std::isfinite(dmax))
    throw InvalidArgument("dmax must be positive and finite");
  s.dmax = dmax;
  if (!components.is_none()) {
    const std::vector<int> c = to_ids(components, "components");
    if (!c.empty() && static_cast<Eigen::Index>(c.size()) != s.radii.size())
      throw InvalidArgument("components has " + std::to_string(c.size()) + " values for " +
                            std::to_string(s.radii.size()) + " radii");
    s.components = Eigen::Map<const Eigen::VectorXi>(c.data(), static_cast<Eigen::Index>(c.size()));
  }
  return s;
}

/// Descriptors from the state of __getstate__, checked for consistency.
Descriptors descriptors_from_state(const py::tuple& state) {
  if (state.size() != 9) throw InvalidArgument("not a gics.Descriptors state");
  Descriptors d;
  d.vertices = to_ids(state[0], "vertices");
  d.lengths = state[1].cast<Eigen::MatrixXf>();
  d.dmax = state[2].cast<Eigen::VectorXd>();
  d.unit_radii = state[3].cast<Eigen::VectorXd>();
  d.options.samples = state[4].cast<int>();
  d.options.ls = state[5][py::int_(0)].cast<double>();
  d.options.sampling = Sampling::power(state[5][py::int_(1)].cast<double>());
  d.options.normalized = state[5][py::int_(2)].cast<bool>();
  d.options.cone_radius = state[5][py::int_(3)].cast<double>();
  d.options.components = false;
  d.method = parse_method(state[6].cast<std::string>());
  d.mesh_checksum = state[7].cast<std::string>();
  const auto rows = static_cast<Eigen::Index>(d.vertices.size());
  if (d.lengths.rows() != rows || d.dmax.size() != rows || d.lengths.cols() != d.options.samples ||
      d.unit_radii.size() != d.options.samples)
    throw InvalidArgument("not a consistent gics.Descriptors state");
  return d;
}

py::tuple descriptors_state(const Descriptors& d) {
  if (d.options.sampling.function)
    throw InvalidArgument("descriptors with a custom sampling function cannot be pickled");
  return py::make_tuple(to_numpy(std::vector<int>(d.vertices)), d.lengths, d.dmax, d.unit_radii,
                        d.options.samples,
                        py::make_tuple(d.options.ls, d.options.sampling.exponent,
                                       d.options.normalized, d.options.cone_radius),
                        std::string(to_string(d.method)), d.mesh_checksum, 1);
}

/// The signatures of `items`: a Descriptors (every row) or an iterable of Signature.
std::vector<Signature> signatures_or_rows(py::handle items, const char* what) {
  if (py::isinstance<Descriptors>(items)) {
    const Descriptors& d = items.cast<const Descriptors&>();
    std::vector<Signature> out;
    out.reserve(d.vertices.size());
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(d.vertices.size()); ++k)
      out.push_back(d.signature(k));
    return out;
  }
  if (!py::isinstance<py::iterable>(items) || py::isinstance<py::str>(items))
    throw py::type_error(std::string(what) +
                         " must be a gics.Descriptors or an iterable of gics.Signature");
  std::vector<Signature> out;
  for (py::handle item : items) {
    if (!py::isinstance<Signature>(item))
      throw py::type_error(std::string(what) + " must hold gics.Signature objects, got " +
                           std::string(py::str(py::type::of(item).attr("__name__"))));
    out.push_back(item.cast<Signature>());
  }
  return out;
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

}  // namespace

void bind_signature(py::module_& m) {
  py::class_<Signature>(m, "Signature", R"doc(
A GICS signature: isocontour lengths at n radii of one source's field.

Signature(radii, lengths, dmax, components=None) makes one from your own arrays (n radii
strictly ascending, n non-negative lengths, d_max > 0), e.g. to compare a signature computed
elsewhere with gics.signature_distance. Signatures pickle.)doc")
      .def(py::init(&make_signature), py::arg("radii"), py::arg("lengths"), py::arg("dmax"),
           py::arg("components") = py::none())
      .def(py::pickle(
          [](const Signature& s) {
            return py::make_tuple(
                s.radii, s.lengths, s.dmax,
                to_numpy(std::vector<int>(s.components.data(),
                                          s.components.data() + s.components.size())));
          },
          [](const py::tuple& t) {
            if (t.size() != 4) throw InvalidArgument("not a gics.Signature state");
            return make_signature(t[0], t[1], t[2].cast<double>(), t[3]);
          }))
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
         const std::string& method, double cone_angle, py::object progress) {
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
        return run_long(progress, [&](const Progress& p) {
          const DistanceField f = solver->solver->solve(s, p);
          return source_signature(solver->solver->mesh(), f.values, s, o);
        });
      },
      py::arg("mesh"), py::arg("source") = py::none(), py::kw_only(), py::arg("field") = py::none(),
      GICS_SIGNATURE_KWARGS, py::arg("components") = true, py::arg("method") = "exact",
      py::arg("cone_angle") = 0.0, py::arg("progress") = py::none(), R"doc(
The GICS of a source (or of a given per-vertex field): isocontour lengths at n radii
r_i = f(i l_s / n) d_max / f(l_s), f the sampling ("x", "x2", "x4", "pow:P" or an exponent).

mesh: a gics.Mesh (a solver of `method` is made) or a gics.GeodesicSolver (its method is used).
normalized=True divides radii and lengths by d_max (scale invariant; the paper does not).
cone_radius=C > 0: below C mean edge lengths the length is theta*r, theta the source's cone angle
(its angle sum), not the field's level-set polygon (the "r" variants, gics:x4r; issue 19). With
field= the source is unknown: give its cone angle as cone_angle=. progress(fraction) follows the
source's field (the exact method's wavefront: seconds on 100k+ vertices); False cancels.)doc");

  m.def(
      "signature_radii",
      [](double dmax, int samples, double ls, py::handle sampling, bool normalized,
         double cone_radius) {
        if (!(dmax > 0) || !std::isfinite(dmax))
          throw InvalidArgument("dmax must be positive and finite");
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
      .def(
          "signature",
          [](const Descriptors& d, py::handle row) {
            return d.signature(static_cast<Eigen::Index>(
                checked_index(row, "row", static_cast<long long>(d.vertices.size()))));
          },
          py::arg("row"),
          "Row `row` (0 <= row < len(self); the row of vertex v is the index of v in\n"
          "`vertices`) as a gics.Signature (without component counts).")
      .def(py::pickle(&descriptors_state,
                      [](const py::tuple& t) { return descriptors_from_state(t); }))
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
        o.threads = checked_threads(threads);
        const std::shared_ptr<BoundSolver> solver = solver_of(mesh_or_solver, method);
        // Cancellation is checked between batches: by default about 0.1 s of work each
        // (field_batch), so that Ctrl-C stops at once whatever the method and the mesh size.
        if (!batch.is_none()) {
          const long long b = to_index(batch, "batch");
          if (b < 1 || b > 4096)
            throw InvalidArgument("batch must be 1 to 4096 (None: about 0.1 s of work a batch)");
          o.batch = static_cast<int>(b);
        }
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
call; None: about 0.1 s of work, 32 heat fields on small meshes down to one exact field, so
that a cancel takes effect at once). cache_dir: a folder (or True for
the user cache) to read matching all-vertex descriptors from, or to save them into.
progress(fraction) is called as batches finish; returning False raises gics.Cancelled, and
Ctrl-C stops the work within a batch (KeyboardInterrupt).)doc");

  m.def("load_descriptors", &load_descriptors, py::arg("path"),
        "Reads FILE.npy and FILE.json written by Descriptors.save or `gics descriptors`.");
  m.def(
      "merge_descriptors",
      [](const std::vector<const Descriptors*>& parts) {
        for (const Descriptors* part : parts)
          if (!part)
            throw py::type_error("merge_descriptors: every part must be a gics.Descriptors");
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
      [](py::handle a, py::handle b, int threads, py::object progress) {
        const std::vector<Signature> sa = signatures_or_rows(a, "a");
        const std::vector<Signature> sb = signatures_or_rows(b, "b");
        app::check_memory(python_limits(),
                          8.0 * static_cast<double>(sa.size()) * static_cast<double>(sb.size()),
                          "a distance matrix of " + std::to_string(sa.size()) + " x " +
                              std::to_string(sb.size()) + " signatures");
        const int workers = checked_threads(threads);
        return run_long(progress, [&](const Progress& p) {
          return signature_distance_matrix(sa, sb, p, workers);
        });
      },
      py::arg("a"), py::arg("b"), py::kw_only(), py::arg("threads") = 0,
      py::arg("progress") = py::none(), R"doc(
(len(a), len(b)) float64 matrix of D_GICS between signatures: a and b are each a list of
gics.Signature or a gics.Descriptors (all its rows, in row order). Rows are computed in
parallel on `threads` workers (0: one per core); progress(fraction) is called as blocks of
rows finish, returning False raises gics.Cancelled, Ctrl-C stops within a block. A matrix
larger than half the physical memory is refused before it is allocated (InvalidArgument).)doc");
}

}  // namespace gics::python
