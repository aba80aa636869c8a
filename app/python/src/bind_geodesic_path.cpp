// SPDX-License-Identifier: MIT
// Shortest paths on the surface: GeodesicPath, GeodesicSolver.path / .paths and
// gics.geodesic_path (core/geodesic/geodesic_path.h).
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/geodesic_path.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>
#include <string>
#include <vector>

namespace gics::python {
namespace {

using RowsX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// gics.GeodesicPath: the core's path with its points' positions (a path outlives its mesh).
struct PyPath {
  GeodesicPath path;
  RowsX3d positions;
  RowsX3d bary;
  std::vector<int> faces;
};

PyPath make_path(GeodesicPath path, RowsX3d positions) {
  PyPath p{std::move(path), std::move(positions), {}, {}};
  p.bary.resize(static_cast<Eigen::Index>(p.path.points.size()), 3);
  for (std::size_t i = 0; i < p.path.points.size(); ++i) {
    p.bary.row(static_cast<Eigen::Index>(i)) = p.path.points[i].bary.transpose();
    p.faces.push_back(p.path.points[i].face);
  }
  return p;
}

/// A point of a state or a target, checked against the mesh; errors name it as `what`.
SurfacePoint checked_point(const SurfacePoint& p, const Mesh& mesh, const std::string& what) {
  try {
    validate(Source::point(p), mesh);
  } catch (const InvalidArgument& e) {
    const std::string message = e.what(), prefix = "source element 0: ";
    throw InvalidArgument(what + ": " +
                          (message.starts_with(prefix) ? message.substr(prefix.size()) : message));
  }
  return p;
}

/// A target: a vertex id, a gics.SurfacePoint or a (face, bary) pair. `label` receives how the
/// messages name it ("vertex 12", "face 7 (0.2, 0.3, 0.5)").
SurfacePoint to_target(py::handle item, const Mesh& mesh, const std::string& what,
                       std::string& label) {
  if (is_integer(item) || PyBool_Check(item.ptr())) {
    const long long v = checked_index(item, what + " vertex", mesh.n_vertices());
    label = "vertex " + std::to_string(v);
    return vertex_point(mesh, static_cast<int>(v));
  }
  SurfacePoint p;
  if (py::isinstance<SurfacePoint>(item)) {
    p = item.cast<SurfacePoint>();
  } else if ((py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) &&
             py::len(item) == 2) {
    const long long face = checked_index(item[py::int_(0)], what + " face", mesh.n_faces());
    try {
      p = make_point(static_cast<int>(face), item[py::int_(1)]);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(what + ": " + e.what());
    }
  } else {
    throw py::type_error(what +
                         " is a vertex id, a gics.SurfacePoint or a (face, bary) pair; got " +
                         std::string(py::str(py::type::of(item).attr("__name__"))));
  }
  checked_point(p, mesh, what);
  std::ostringstream out;
  out << "face " << p.face << " (" << p.bary[0] << ", " << p.bary[1] << ", " << p.bary[2] << ")";
  label = out.str();
  return p;
}

/// One solve from `source_in` and a path to each target; an unreachable one raises
/// InvalidArgument naming it.
std::vector<PyPath> trace(const GeodesicSolver& solver, const Mesh& mesh, py::handle source_in,
                          const std::vector<py::handle>& items, const std::string& what,
                          py::object progress) {
  // "target" for GeodesicSolver.path, "targets[i]" for .paths
  const auto name = [&](std::size_t i) {
    return what == "target" ? what : what + "[" + std::to_string(i) + "]";
  };
  const Source source = to_source(source_in);
  validate(source, mesh);
  std::vector<SurfacePoint> targets;
  std::vector<std::string> labels(items.size());
  for (std::size_t i = 0; i < items.size(); ++i)
    targets.push_back(to_target(items[i], mesh, name(i), labels[i]));
  if (targets.empty()) return {};
  if (solver.method() == Method::exact)
    app::check_memory(python_limits(), ExactSolver::estimated_field_bytes(mesh.n_vertices()),
                      "exact paths on " + std::to_string(mesh.n_vertices()) +
                          " vertices (every window of the solve is kept)");
  std::vector<GeodesicPath> paths = run_long(std::move(progress), [&](const Progress& p) {
    return geodesic_paths(solver, source, targets, p);
  });
  std::vector<PyPath> out;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (!paths[i].reachable())
      throw InvalidArgument(name(i) + " (" + labels[i] +
                            ") is unreachable from the source (another component)");
    RowsX3d positions = path_positions(mesh, paths[i]);
    out.push_back(make_path(std::move(paths[i]), std::move(positions)));
  }
  return out;
}

PyPath one_shot_path(const std::shared_ptr<PyMesh>& mesh, py::handle a, py::handle b,
                     const std::string& method, py::object progress) {
  const std::shared_ptr<BoundSolver> solver = make_bound_solver(mesh, method);
  return std::move(trace(*solver->solver, *mesh, a, {b}, "target", std::move(progress)).front());
}

template <class Matrix>
py::array rows_view(const Matrix& m, py::handle owner) {
  using T = typename Matrix::Scalar;
  return read_only_view<T>(m.data(), {static_cast<py::ssize_t>(m.rows()), 3},
                           {static_cast<py::ssize_t>(3 * sizeof(T)), sizeof(T)}, owner);
}

py::tuple path_state(const PyPath& p) {
  return py::make_tuple(to_numpy(std::vector<int>(p.faces)), p.bary, p.positions, p.path.length,
                        p.path.exact);
}

PyPath path_from_state(const py::tuple& t) {
  if (t.size() != 5) throw InvalidArgument("not a gics.GeodesicPath state");
  const auto faces = t[0].cast<std::vector<int>>();
  const auto bary = t[1].cast<RowsX3d>();
  const auto positions = t[2].cast<RowsX3d>();
  if (bary.rows() != static_cast<Eigen::Index>(faces.size()) || positions.rows() != bary.rows())
    throw InvalidArgument("not a gics.GeodesicPath state");
  GeodesicPath path;
  for (std::size_t i = 0; i < faces.size(); ++i)
    path.points.push_back({faces[i], bary.row(static_cast<Eigen::Index>(i)).transpose()});
  path.length = t[3].cast<double>();
  path.exact = t[4].cast<bool>();
  return make_path(std::move(path), positions);
}

}  // namespace

void bind_geodesic_path(py::module_& m) {
  py::class_<PyPath>(m, "GeodesicPath", R"doc(
A path on the surface from a source to a target (GeodesicSolver.path, gics.geodesic_path):
points in order from the source to the target, consecutive ones sharing a face and joined by
the straight segment inside it. exact=True for a shortest path traced through the exact solve
(its length is the exact distance to the target); False for a path by descent of a heat, fmm
or dijkstra field (an approximation, generally longer). Its arrays are read-only; it pickles.
path.source is the path as a polyline source (for its distance field or curve signature).)doc")
      .def(py::pickle(&path_state, &path_from_state))
      .def_property_readonly(
          "points",
          [](py::object self) { return rows_view(self.cast<const PyPath&>().positions, self); },
          "(k, 3) float64 positions of the points, source to target.")
      .def_property_readonly(
          "faces",
          [](py::object self) {
            const PyPath& p = self.cast<const PyPath&>();
            return read_only_view<int>(p.faces.data(), {static_cast<py::ssize_t>(p.faces.size())},
                                       {sizeof(int)}, self);
          },
          "(k,) int32 face of each point.")
      .def_property_readonly(
          "barycentric",
          [](py::object self) { return rows_view(self.cast<const PyPath&>().bary, self); },
          "(k, 3) float64 barycentric coordinates of each point in its face (Mesh.F order).")
      .def_property_readonly(
          "length", [](const PyPath& p) { return p.path.length; },
          "Sum of the segments' lengths (mesh units).")
      .def_property_readonly(
          "exact", [](const PyPath& p) { return p.path.exact; },
          "True for a shortest path (exact method), False for a descent path (approximate).")
      .def_property_readonly(
          "source",
          [](const PyPath& p) {
            if (p.path.points.size() == 1) return Source::point(p.path.points.front());
            return Source::polyline(SurfacePolyline{p.path.points});
          },
          "The path as a geodesic source: a polyline (a point for a path of one point).")
      .def("__len__", [](const PyPath& p) { return p.path.points.size(); })
      .def("__repr__", [](const PyPath& p) {
        std::ostringstream out;
        out << "<gics.GeodesicPath " << (p.path.exact ? "exact" : "approximate") << ": "
            << p.path.points.size() << " points, length " << p.path.length << ">";
        return out.str();
      });

  auto solver = py::reinterpret_borrow<py::class_<BoundSolver, std::shared_ptr<BoundSolver>>>(
      m.attr("GeodesicSolver"));
  solver.def(
      "path",
      [](const BoundSolver& s, py::handle source, py::handle target, py::object progress) {
        return std::move(
            trace(*s.solver, *s.mesh, source, {target}, "target", std::move(progress)).front());
      },
      py::arg("source"), py::arg("target"), py::kw_only(), py::arg("progress") = py::none(),
      "The GeodesicPath from the source to `target` (a vertex id, a gics.SurfacePoint or a\n"
      "(face, bary) pair): exact for the exact method, by descent of the field otherwise. An\n"
      "unreachable target (another component) raises gics.InvalidArgument. progress= as for\n"
      "distance() (the solve; the tracing is cheap).");
  solver.def(
      "paths",
      [](const BoundSolver& s, py::handle source, py::iterable targets, py::object progress) {
        const py::list items(targets);
        return trace(*s.solver, *s.mesh, source,
                     std::vector<py::handle>(items.begin(), items.end()), "targets",
                     std::move(progress));
      },
      py::arg("source"), py::arg("targets"), py::kw_only(), py::arg("progress") = py::none(),
      "A GeodesicPath to each of `targets` (a list, or an integer array of vertex ids), from one\n"
      "solve; an unreachable target raises gics.InvalidArgument naming it.");

  m.def(
      "geodesic_path",
      [](std::shared_ptr<PyMesh> mesh, py::handle a, py::handle b, const std::string& method,
         py::object progress) {
        if (!mesh) throw py::type_error("geodesic_path needs a gics.Mesh (or V, F arrays)");
        return one_shot_path(mesh, a, b, method, std::move(progress));
      },
      py::arg("mesh"), py::arg("a"), py::arg("b"), py::arg("method") = "exact", py::kw_only(),
      py::arg("progress") = py::none(),
      "One-shot: the GeodesicPath from source `a` (any source) to target `b` (a vertex id, a\n"
      "gics.SurfacePoint or a (face, bary) pair), as GeodesicSolver(mesh, method).path(a, b).");
  m.def(
      "geodesic_path",
      [](py::array V, py::array F, py::handle a, py::handle b, const std::string& method,
         py::object progress) {
        return one_shot_path(mesh_from_arrays(V, F, "mesh", false), a, b, method,
                             std::move(progress));
      },
      py::arg("V"), py::arg("F"), py::arg("a"), py::arg("b"), py::arg("method") = "exact",
      py::kw_only(), py::arg("progress") = py::none(),
      "geodesic_path(V, F, a, b, method=\"exact\"): the same on plain arrays (V (n, 3), F (m, "
      "3)).");
}

}  // namespace gics::python
