// SPDX-License-Identifier: MIT
// Sources (vertices, surface points, polylines, sets) and geodesic solvers.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/geodesic/intrinsic_delaunay.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <Eigen/SparseCore>

#include <limits>
#include <sstream>
#include <vector>

namespace gics::python {
namespace {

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
  if (is_integer(item)) {
    if (!mesh)
      throw InvalidArgument(
          "a polyline given by vertex ids needs the mesh: polyline(points, mesh)");
    const long long v = to_index(item, "polyline vertex");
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

py::tuple point_state(const SurfacePoint& p) {
  return py::make_tuple(p.face, p.bary[0], p.bary[1], p.bary[2]);
}

SurfacePoint point_from_state(py::handle state) {
  const auto t = state.cast<py::tuple>();
  if (t.size() != 4) throw InvalidArgument("not a gics.SurfacePoint state");
  SurfacePoint p;
  p.face = t[0].cast<int>();
  p.bary = Eigen::Vector3d(t[1].cast<double>(), t[2].cast<double>(), t[3].cast<double>());
  return p;
}

/// A source as plain tuples: ("v", id), ("p", point state), ("l", [point states]).
py::list source_state(const Source& s) {
  py::list elements;
  for (const SourceElement& e : s.elements) {
    if (const int* v = std::get_if<int>(&e)) {
      elements.append(py::make_tuple("v", *v));
    } else if (const SurfacePoint* p = std::get_if<SurfacePoint>(&e)) {
      elements.append(py::make_tuple("p", point_state(*p)));
    } else {
      py::list points;
      for (const SurfacePoint& q : std::get<SurfacePolyline>(e).points)
        points.append(point_state(q));
      elements.append(py::make_tuple("l", points));
    }
  }
  return elements;
}

Source source_from_state(py::handle state) {
  Source s;
  for (py::handle item : state.cast<py::list>()) {
    const auto t = item.cast<py::tuple>();
    if (t.size() != 2) throw InvalidArgument("not a gics.Source state");
    const std::string kind = t[0].cast<std::string>();
    if (kind == "v") {
      s.elements.emplace_back(t[1].cast<int>());
    } else if (kind == "p") {
      s.elements.emplace_back(point_from_state(t[1]));
    } else if (kind == "l") {
      SurfacePolyline line;
      for (py::handle q : t[1].cast<py::list>()) line.points.push_back(point_from_state(q));
      s.elements.emplace_back(std::move(line));
    } else {
      throw InvalidArgument("not a gics.Source state");
    }
  }
  return s;
}

/// geodesic_distance(): a solver of `method` for `mesh` and one solve from the source.
Eigen::VectorXd one_shot_distance(const PyMesh& mesh, py::handle source_in,
                                  const std::string& method, py::object progress) {
  const Source source = to_source(source_in);
  const Method m = parse_method(method);
  return run_long(std::move(progress), [&](const Progress& p) {
    const std::unique_ptr<GeodesicSolver> solver = make_solver(mesh, m);
    return Eigen::VectorXd(std::move(solver->solve(source, p).values));
  });
}

}  // namespace

void bind_geodesic(py::module_& m) {
  py::class_<SurfacePoint>(m, "SurfacePoint",
                           "A point on the surface: a face and barycentric coordinates w.r.t. "
                           "its corners in Mesh.F order.")
      .def(py::init(&make_point), py::arg("face"), py::arg("bary"))
      .def(py::pickle(&point_state, [](const py::tuple& t) { return point_from_state(t); }))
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
      .def(
          py::pickle(&source_state, [](const py::list& state) { return source_from_state(state); }))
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
      "vertex",
      [](py::handle v) {
        return Source::vertex(
            static_cast<int>(checked_index(v, "vertex", std::numeric_limits<int>::max())));
      },
      py::arg("vertex"), "The source at a vertex (0-based id).");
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
      .def(
          py::init([](py::array V, py::array F, const std::string& method) {
            return make_bound_solver(mesh_from_arrays(V, F, "mesh", false), method);
          }),
          py::arg("V"), py::arg("F"), py::arg("method") = "exact",
          "GeodesicSolver(V, F, method=\"exact\"): on the mesh of the arrays (as gics.Mesh(V, F)).")
      // Pickled as its mesh and method; unpickling redoes the precomputation.
      .def(py::pickle(
          [](const BoundSolver& s) {
            return py::make_tuple(s.mesh, std::string(to_string(s.solver->method())));
          },
          [](const py::tuple& t) {
            if (t.size() != 2) throw InvalidArgument("not a gics.GeodesicSolver state");
            return make_bound_solver(t[0].cast<std::shared_ptr<PyMesh>>(),
                                     t[1].cast<std::string>());
          }))
      .def_property_readonly(
          "method", [](const BoundSolver& s) { return std::string(to_string(s.solver->method())); },
          "exact, heat, fmm or dijkstra.")
      .def_property_readonly(
          "mesh", [](const BoundSolver& s) { return s.mesh; }, "The mesh it solves on.")
      .def(
          "distance",
          [](const BoundSolver& s, py::handle source_in, py::object progress) {
            const Source source = to_source(source_in);
            return run_long(progress, [&](const Progress& p) {
              return Eigen::VectorXd(std::move(s.solver->solve(source, p).values));
            });
          },
          py::arg("source"), py::kw_only(), py::arg("progress") = py::none(),
          "(n,) float64 geodesic distances from the source to every vertex; inf where the\n"
          "source does not reach (another component). progress(fraction) is called as the\n"
          "exact method's wavefront advances (seconds on 100k+ vertices); False cancels.")
      .def(
          "distances",
          [](const BoundSolver& s, py::sequence sources_in, int threads, py::object progress) {
            // A list owns its items: iterating a sequence such as a 2-D array hands out rows
            // that die with their accessor.
            const py::list items(sources_in);
            std::vector<Source> sources;
            sources.reserve(items.size());
            for (py::handle item : items) sources.push_back(to_source(item));
            for (const Source& source : sources) validate(source, *s.mesh);
            const auto n = static_cast<py::ssize_t>(s.mesh->n_vertices());
            py::array_t<double> out({static_cast<py::ssize_t>(sources.size()), n});
            double* data = out.mutable_data();
            run_long(progress, [&](const Progress& p) {
              SolveManyOptions options;
              options.threads = checked_threads(threads);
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
      [](std::shared_ptr<PyMesh> mesh, py::handle source_in, const std::string& method,
         py::object progress) {
        if (!mesh) throw py::type_error("geodesic_distance needs a gics.Mesh (or V, F arrays)");
        return one_shot_distance(*mesh, source_in, method, std::move(progress));
      },
      py::arg("mesh"), py::arg("source"), py::arg("method") = "exact", py::kw_only(),
      py::arg("progress") = py::none(),
      "One-shot: builds a solver and returns the (n,) distances from the source (progress= as\n"
      "for GeodesicSolver.distance).");
  m.def(
      "geodesic_distance",
      [](py::array V, py::array F, py::handle source_in, const std::string& method,
         py::object progress) {
        const std::shared_ptr<PyMesh> mesh = mesh_from_arrays(V, F, "mesh", false);
        return one_shot_distance(*mesh, source_in, method, std::move(progress));
      },
      py::arg("V"), py::arg("F"), py::arg("source"), py::arg("method") = "exact", py::kw_only(),
      py::arg("progress") = py::none(),
      "geodesic_distance(V, F, source, method=\"exact\"): the same on plain arrays (V (n, 3),\n"
      "F (m, 3)), as potpourri3d and libigl take them.");

  m.def(
      "cotan_laplacian",
      [](py::handle mesh_or_V, py::handle F, bool intrinsic) {
        const std::shared_ptr<PyMesh> mesh = mesh_argument(mesh_or_V, F);
        py::gil_scoped_release release;
        return Eigen::SparseMatrix<double>(cotan_laplacian(
            intrinsic ? intrinsic_delaunay(*mesh).triangles : edge_length_mesh(*mesh)));
      },
      py::arg("mesh"), py::arg("F") = py::none(), py::kw_only(),
      py::arg("intrinsic_delaunay") = false, R"doc(
The (n, n) cotangent stiffness matrix L as a scipy.sparse.csc_matrix, positive semi-definite:
L_ij = -(cot a_ij + cot b_ij)/2 on each edge, L_ii = -sum_j L_ij (L @ ones = 0). mesh: a
gics.Mesh, or V and F arrays: cotan_laplacian(V, F). intrinsic_delaunay=True builds it on the
intrinsic Delaunay triangulation (non-negative weights, what the heat method uses; the role of
robust_laplacian). Pair it with mass_matrix: L x = lambda M x is the Laplace-Beltrami problem.)doc");
  m.def(
      "mass_matrix",
      [](py::handle mesh_or_V, py::handle F, bool intrinsic) {
        const std::shared_ptr<PyMesh> mesh = mesh_argument(mesh_or_V, F);
        py::gil_scoped_release release;
        const Eigen::VectorXd mass =
            lumped_mass(intrinsic ? intrinsic_delaunay(*mesh).triangles : edge_length_mesh(*mesh));
        Eigen::SparseMatrix<double> M(mass.size(), mass.size());
        std::vector<Eigen::Triplet<double>> diagonal;
        diagonal.reserve(static_cast<std::size_t>(mass.size()));
        for (Eigen::Index i = 0; i < mass.size(); ++i) diagonal.emplace_back(i, i, mass[i]);
        M.setFromTriplets(diagonal.begin(), diagonal.end());
        return M;
      },
      py::arg("mesh"), py::arg("F") = py::none(), py::kw_only(),
      py::arg("intrinsic_delaunay") = false, R"doc(
The (n, n) diagonal lumped mass matrix M as a scipy.sparse.csc_matrix: a third of the area of
every face at each of its corners (it sums to the total area). mesh: a gics.Mesh, or V and F
arrays. intrinsic_delaunay=True lumps the intrinsic triangles' areas (the same total area).)doc");
}

}  // namespace gics::python
