// SPDX-License-Identifier: MIT
// Sources (vertices, surface points, polylines, sets) and geodesic solvers.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/geodesic/source.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>

namespace gics::python {
namespace {

SurfacePoint make_point(int face, py::handle bary_in) {
  const auto b = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(bary_in);
  if (!b || !(b.size() == 2 || b.size() == 3) || b.ndim() != 1)
    throw InvalidArgument("bary must hold 3 barycentric coordinates (or 2: b2 = 1 - b0 - b1)");
  SurfacePoint p;
  p.face = face;
  const double* d = b.data();
  p.bary = b.size() == 3 ? Eigen::Vector3d(d[0], d[1], d[2])
                         : Eigen::Vector3d(d[0], d[1], 1.0 - d[0] - d[1]);
  return p;
}

std::string describe(const SourceElement& e) {
  std::ostringstream out;
  if (const int* v = std::get_if<int>(&e)) {
    out << "v:" << *v;
  } else if (const SurfacePoint* p = std::get_if<SurfacePoint>(&e)) {
    out << "f:" << p->face << ":" << p->bary[0] << "," << p->bary[1];
  } else {
    out << "polyline of " << std::get<SurfacePolyline>(e).points.size() << " points";
  }
  return out.str();
}

SurfacePoint polyline_point(py::handle item, const Mesh* mesh) {
  if (py::isinstance<SurfacePoint>(item)) return item.cast<SurfacePoint>();
  if (!PyBool_Check(item.ptr()) && (PyLong_Check(item.ptr()) || PyIndex_Check(item.ptr()))) {
    if (!mesh)
      throw InvalidArgument(
          "a polyline given by vertex ids needs the mesh: polyline(points, mesh)");
    const long long v = item.cast<long long>();
    if (v < 0 || v >= mesh->n_vertices())
      throw InvalidArgument("polyline vertex " + std::to_string(v) +
                            " is out of range (the mesh has " + std::to_string(mesh->n_vertices()) +
                            " vertices)");
    return vertex_point(*mesh, static_cast<int>(v));
  }
  if ((py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) && py::len(item) == 2)
    return make_point(item[py::int_(0)].cast<int>(), item[py::int_(1)]);
  throw py::type_error(
      "a polyline point is a gics.SurfacePoint, a (face, bary) pair or, with the mesh, a vertex "
      "id");
}

}  // namespace

void bind_geodesic(py::module_& m) {
  py::class_<SurfacePoint>(m, "SurfacePoint",
                           "A point on the surface: a face and barycentric coordinates w.r.t. "
                           "its corners in Mesh.F order.")
      .def(py::init(&make_point), py::arg("face"), py::arg("bary"))
      .def_readonly("face", &SurfacePoint::face, "The face id.")
      .def_property_readonly(
          "bary", [](const SurfacePoint& p) { return Eigen::Vector3d(p.bary); },
          "(3,) barycentric coordinates w.r.t. the face's corners, summing to 1.")
      .def("__repr__", [](const SurfacePoint& p) {
        std::ostringstream out;
        out << "gics.SurfacePoint(" << p.face << ", [" << p.bary[0] << ", " << p.bary[1] << ", "
            << p.bary[2] << "])";
        return out.str();
      });

  py::class_<Source>(m, "Source", R"doc(
A geodesic source: a vertex, a surface point, a polyline on the surface, or a set of them (the
distance to the nearest). Make one with gics.vertex, gics.surface_point, gics.polyline or
gics.parse_source; `a | b` is the set of both. Wherever a source is expected, a vertex id, a
SurfacePoint or a list of sources (their union) may be given instead.)doc")
      .def(py::init(&to_source), py::arg("source"))
      .def("__or__",
           [](const Source& a, py::handle b) {
             Source u = a;
             for (SourceElement& e : to_source(b).elements) u.elements.push_back(std::move(e));
             return u;
           })
      .def("__len__", [](const Source& s) { return s.elements.size(); })
      .def(
          "validate", [](const Source& s, const PyMesh& mesh) { validate(s, mesh); },
          py::arg("mesh"),
          "Raises gics.InvalidArgument when the source does not lie on `mesh` (ids out of range,\n"
          "bad barycentrics, consecutive polyline points sharing no face).")
      .def("__repr__", [](const Source& s) {
        std::string text = "gics.Source(";
        for (std::size_t i = 0; i < s.elements.size(); ++i) {
          if (i == 8) {
            text += ", ... " + std::to_string(s.elements.size()) + " elements";
            break;
          }
          text += (i ? ", " : "") + describe(s.elements[i]);
        }
        return text + ")";
      });

  m.def(
      "vertex", [](int v) { return Source::vertex(v); }, py::arg("vertex"),
      "The source at a vertex (0-based id).");
  m.def(
      "surface_point",
      [](int face, py::handle bary) { return Source::point(make_point(face, bary)); },
      py::arg("face"), py::arg("bary"),
      "The source at a point inside a face: bary = (b0, b1, b2) summing to 1, or (b0, b1).");
  m.def(
      "polyline",
      [](py::iterable points, std::shared_ptr<PyMesh> mesh) {
        SurfacePolyline line;
        for (py::handle item : points) line.points.push_back(polyline_point(item, mesh.get()));
        if (line.points.size() < 2) throw InvalidArgument("a polyline needs at least 2 points");
        Source s = Source::polyline(std::move(line));
        if (mesh) validate(s, *mesh);
        return s;
      },
      py::arg("points"), py::arg("mesh") = nullptr, R"doc(
A polyline on the surface: consecutive points share a face (or an edge) and are joined by the
straight segment inside it. Points are gics.SurfacePoint, (face, bary) pairs, or vertex ids when
`mesh` is given; with the mesh the polyline is validated at once (gics.InvalidArgument when a
segment would leave the surface).)doc");
  m.def(
      "parse_source",
      [](const std::string& spec, const PyMesh& mesh) { return parse_source(spec, mesh); },
      py::arg("spec"), py::arg("mesh"),
      "A source in the command line's syntax: 'v:123', 'f:77:0.2,0.3' or 'poly:FILE'.");

  py::class_<BoundSolver, std::shared_ptr<BoundSolver>>(m, "GeodesicSolver", R"doc(
GeodesicSolver(mesh, method="exact")

Geodesic distances on one mesh: "exact" (polyhedral geodesics by window propagation, the
paper's), "heat" (Crane et al. 2013, prefactored sparse Cholesky), "fmm" (fast marching) or
"dijkstra" (edge graph). The precomputation runs once, here; each distance() is then one solve.
The solver keeps its mesh alive.)doc")
      .def(py::init([](std::shared_ptr<PyMesh> mesh, const std::string& method) {
             if (!mesh) throw py::type_error("GeodesicSolver needs a gics.Mesh");
             return make_bound_solver(std::move(mesh), method);
           }),
           py::arg("mesh"), py::arg("method") = "exact")
      .def_property_readonly(
          "method", [](const BoundSolver& s) { return std::string(to_string(s.solver->method())); },
          "exact, heat, fmm or dijkstra.")
      .def_property_readonly(
          "mesh", [](const BoundSolver& s) { return s.mesh; }, "The mesh it solves on.")
      .def(
          "distance",
          [](const BoundSolver& s, py::handle source_in) {
            const Source source = to_source(source_in);
            py::gil_scoped_release release;
            return std::move(s.solver->solve(source).values);
          },
          py::arg("source"),
          "(n,) float64 geodesic distances from the source to every vertex; inf where the\n"
          "source does not reach (another component).")
      .def(
          "distances",
          [](const BoundSolver& s, py::sequence sources_in, int threads, py::object progress) {
            std::vector<Source> sources;
            sources.reserve(py::len(sources_in));
            for (py::handle item : sources_in) sources.push_back(to_source(item));
            for (const Source& source : sources) validate(source, *s.mesh);
            const auto n = static_cast<py::ssize_t>(s.mesh->n_vertices());
            py::array_t<double> out({static_cast<py::ssize_t>(sources.size()), n});
            double* data = out.mutable_data();
            run_long(progress, [&](const Progress& p) {
              SolveManyOptions options;
              options.threads = threads;
              options.progress = p;
              s.solver->solve_many(
                  sources,
                  [&](std::size_t i, DistanceField&& field) {
                    std::copy(field.values.data(), field.values.data() + n,
                              data + static_cast<py::ssize_t>(i) * n);
                  },
                  options);
            });
            return out;
          },
          py::arg("sources"), py::kw_only(), py::arg("threads") = 0,
          py::arg("progress") = py::none(),
          "(len(sources), n) float64 distances, one row per source, solved in batches on\n"
          "`threads` workers (0: one per core); the same values whatever the thread count.\n"
          "progress(fraction) is called as sources finish; returning False cancels.")
      .def("__repr__", [](const BoundSolver& s) {
        return "<gics.GeodesicSolver " + std::string(to_string(s.solver->method())) + " on " +
               std::to_string(s.mesh->n_vertices()) + " vertices>";
      });

  m.def(
      "geodesic_distance",
      [](std::shared_ptr<PyMesh> mesh, py::handle source_in, const std::string& method) {
        const Source source = to_source(source_in);
        const Method mth = parse_method(method);
        py::gil_scoped_release release;
        return std::move(geodesic_distance(*mesh, source, mth).values);
      },
      py::arg("mesh"), py::arg("source"), py::arg("method") = "exact",
      "One-shot: builds a solver and returns the (n,) distances from the source.");
}

}  // namespace gics::python
