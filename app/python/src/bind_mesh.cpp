// SPDX-License-Identifier: MIT
// gics.Mesh (from numpy arrays or a file), its measures and report, and the procedural meshes.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/mesh/subdivision.h"
#include "gics/core/mesh/topology.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gics::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// V (n, 3) floats and F (m, k ≥ 3) integers, any order and width, into a soup.
PolygonSoup soup_from_arrays(const py::handle& V_in, const py::handle& F_in) {
  const py::array V = py::array::ensure(V_in);
  const py::array F = py::array::ensure(F_in);
  if (!V) throw py::type_error("V must be an array-like of shape (n, 3)");
  if (!F) throw py::type_error("F must be an array-like of shape (m, 3)");
  // The dtype first: a string, None or another object becomes a 0-d array of dtype str or
  // object, a TypeError (not a shape error).
  const char vk = V.dtype().kind(), fk = F.dtype().kind();
  if (vk != 'f' && vk != 'i' && vk != 'u')
    throw py::type_error("V must hold numbers (float32 or float64), got dtype " +
                         std::string(py::str(V.dtype())));
  if (fk != 'i' && fk != 'u' && !(fk == 'f' && F.size() == 0))
    throw py::type_error("F must hold integers (int32 or int64), got dtype " +
                         std::string(py::str(F.dtype())));
  if (V.ndim() != 2 || V.shape(1) != 3)
    throw InvalidArgument("V must have shape (n, 3), got " + shape_text(V));
  if (F.ndim() != 2 || F.shape(1) < 3)
    throw InvalidArgument("F must have shape (m, 3) (or (m, k) polygons), got " + shape_text(F));
  const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>(V);
  const auto f = py::array_t<long long, py::array::c_style | py::array::forcecast>(F);
  PolygonSoup soup;
  const auto n = static_cast<std::size_t>(v.shape(0));
  soup.points.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) soup.points[i][static_cast<std::size_t>(c)] = v.data()[3 * i + c];
  const auto m = static_cast<std::size_t>(f.shape(0)), k = static_cast<std::size_t>(f.shape(1));
  soup.polygons.resize(m);
  for (std::size_t i = 0; i < m; ++i)
    soup.polygons[i].assign(f.data() + k * i, f.data() + k * (i + 1));
  return soup;
}

py::dict report_dict(const MeshReport& r) {
  py::list problems;
  for (const Problem& p : r.problems) {
    py::dict d;
    d["kind"] = std::string(to_string(p.kind));
    d["count"] = p.count;
    d["repaired"] = p.repaired;
    d["description"] = p.description;
    problems.append(d);
  }
  py::dict d;
  d["problems"] = problems;
  d["polygons_triangulated"] = r.polygons_triangulated;
  d["faces_flipped"] = r.faces_flipped;
  d["vertex_map"] = to_numpy(std::vector<int>(r.vertex_map));
  return d;
}

py::dict info_dict(const PyMesh& m) {
  const Topology t = topology(m);
  const BoundingBox& box = m.bounding_box();
  py::dict d;
  d["name"] = m.name;
  d["vertices"] = t.vertices;
  d["faces"] = t.faces;
  d["edges"] = t.edges;
  d["unreferenced_vertices"] = t.unreferenced_vertices;
  d["components"] = t.components;
  d["boundary_loops"] = t.boundary_loops;
  d["boundary_edges"] = t.boundary_edges;
  d["euler_characteristic"] = t.euler_characteristic;
  d["genus"] = t.genus;
  py::dict bbox;
  bbox["min"] = py::make_tuple(box.min.x(), box.min.y(), box.min.z());
  bbox["max"] = py::make_tuple(box.max.x(), box.max.y(), box.max.z());
  d["bounding_box"] = bbox;
  d["mean_edge_length"] = m.mean_edge_length();
  d["total_area"] = m.total_area();
  d["checksum"] = m.checksum();
  for (auto item : report_dict(m.report)) d[item.first] = item.second;
  return d;
}

template <class Matrix>
py::array view_of(const Matrix& matrix, py::handle owner) {
  using T = typename Matrix::Scalar;
  // Eigen's default is column-major: element (i, j) at i + j·rows.
  return read_only_view<T>(
      matrix.data(),
      {static_cast<py::ssize_t>(matrix.rows()), static_cast<py::ssize_t>(matrix.cols())},
      {static_cast<py::ssize_t>(sizeof(T)),
       static_cast<py::ssize_t>(sizeof(T) * static_cast<std::size_t>(matrix.rows()))},
      owner);
}

template <class Vector>
py::array vector_view(const Vector& v, py::handle owner) {
  using T = typename Vector::Scalar;
  return read_only_view<T>(v.data(), {static_cast<py::ssize_t>(v.size())},
                           {static_cast<py::ssize_t>(sizeof(T))}, owner);
}

py::tuple report_state(const MeshReport& r) {
  py::list problems;
  for (const Problem& p : r.problems)
    problems.append(py::make_tuple(static_cast<int>(p.kind), p.count, p.repaired, p.description));
  return py::make_tuple(problems, r.polygons_triangulated, r.faces_flipped,
                        to_numpy(std::vector<int>(r.vertex_map)));
}

MeshReport report_from_state(const py::tuple& t) {
  if (t.size() != 4) throw InvalidArgument("not a gics.Mesh report state");
  MeshReport r;
  for (py::handle item : t[0].cast<py::list>()) {
    const auto p = item.cast<py::tuple>();
    const int kind = p[0].cast<int>();
    if (kind < 0 || kind > static_cast<int>(ProblemKind::inconsistent_orientation))
      throw InvalidArgument("not a gics.Mesh report state");
    r.problems.push_back({static_cast<ProblemKind>(kind), p[1].cast<long long>(), p[2].cast<bool>(),
                          p[3].cast<std::string>()});
  }
  r.polygons_triangulated = t[1].cast<long long>();
  r.faces_flipped = t[2].cast<long long>();
  r.vertex_map = t[3].cast<std::vector<int>>();
  return r;
}

}  // namespace

std::shared_ptr<PyMesh> mesh_from_arrays(py::handle V, py::handle F, const std::string& name,
                                         bool repair) {
  PolygonSoup soup = soup_from_arrays(V, F);
  BuildOptions options;
  options.repair = repair;
  BuiltMesh built = [&] {
    py::gil_scoped_release release;
    return build_mesh(std::move(soup), options, name);
  }();
  return make_py_mesh(std::move(built.mesh), name, std::move(built.report));
}

std::shared_ptr<PyMesh> mesh_argument(py::handle mesh_or_V, py::handle F) {
  if (F.is_none()) return mesh_of(mesh_or_V);
  return mesh_from_arrays(mesh_or_V, F, "mesh", false);
}

void bind_mesh(py::module_& m) {
  // Held by shared_ptr, so solvers and results keep their mesh alive.
  py::class_<PyMesh, std::shared_ptr<PyMesh>> mesh(m, "Mesh", R"doc(
A validated, consistently oriented triangle mesh (immutable).

Mesh(V, F, name="mesh", repair=False)
    V: (n, 3) array of vertex positions (float32 or float64, C or Fortran order).
    F: (m, 3) array of 0-based vertex ids (int32 or int64); (m, k) polygons are fan-triangulated.
    Validated as the command line validates files: non-finite coordinates, ids out of range,
    degenerate or duplicate faces, non-manifold edges and vertices raise gics.MeshError.
    repair=True welds duplicate vertices and drops unreferenced ones (renumbering vertices).

Arrays (V, F, E, areas, ...) are read-only views into the mesh, not copies. Meshes pickle
(multiprocessing, joblib, Dask).)doc");
  mesh.def(py::init(&mesh_from_arrays), py::arg("V"), py::arg("F"), py::arg("name") = "mesh",
           py::arg("repair") = false)
      // Pickled as its arrays, name and report; unpickling validates the arrays again (they
      // describe a valid mesh, so nothing changes), as for any Mesh(V, F).
      .def(py::pickle(
          [](const PyMesh& self) {
            return py::make_tuple(Eigen::MatrixX3d(self.V()), Eigen::MatrixX3i(self.F()), self.name,
                                  report_state(self.report));
          },
          [](const py::tuple& t) {
            if (t.size() != 4) throw InvalidArgument("not a gics.Mesh state");
            auto made = mesh_from_arrays(t[0], t[1], t[2].cast<std::string>(), false);
            made->report = report_from_state(t[3].cast<py::tuple>());
            return made;
          }))
      .def_property_readonly("n_vertices", &Mesh::n_vertices, "Number of vertices.")
      .def_property_readonly("n_faces", &Mesh::n_faces, "Number of triangles.")
      .def_property_readonly("n_edges", &Mesh::n_edges, "Number of edges.")
      .def_property_readonly(
          "V", [](py::object self) { return view_of(self.cast<const PyMesh&>().V(), self); },
          "(n, 3) float64 vertex positions (read-only view).")
      .def_property_readonly(
          "F", [](py::object self) { return view_of(self.cast<const PyMesh&>().F(), self); },
          "(m, 3) int32 vertex ids of each face, consistently oriented (read-only view).")
      .def_property_readonly(
          "E", [](py::object self) { return view_of(self.cast<const PyMesh&>().E(), self); },
          "(e, 2) int32 vertex ids of each edge (read-only view).")
      .def_property_readonly(
          "face_areas",
          [](py::object self) {
            return vector_view(self.cast<const PyMesh&>().face_areas(), self);
          },
          "(m,) face areas.")
      .def_property_readonly(
          "vertex_areas",
          [](py::object self) {
            return vector_view(self.cast<const PyMesh&>().vertex_areas(), self);
          },
          "(n,) lumped vertex areas: a third of the area of each incident face.")
      .def_property_readonly(
          "edge_lengths",
          [](py::object self) {
            return vector_view(self.cast<const PyMesh&>().edge_lengths(), self);
          },
          "(e,) edge lengths, indexed like E.")
      .def_property_readonly("mean_edge_length", &Mesh::mean_edge_length,
                             "Mean edge length h (the unit of heat times and tolerances).")
      .def_property_readonly("total_area", &Mesh::total_area, "Sum of the face areas.")
      .def_property_readonly("checksum", &Mesh::checksum,
                             "16 hex digits identifying geometry and connectivity.")
      .def_property_readonly(
          "bounding_box",
          [](const PyMesh& self) {
            return py::make_tuple(Eigen::Vector3d(self.bounding_box().min),
                                  Eigen::Vector3d(self.bounding_box().max));
          },
          "(min, max) corners of the axis-aligned bounding box.")
      .def_property_readonly(
          "name", [](const PyMesh& self) { return self.name; },
          "The file it was read from, or the name it was made with.")
      .def_property_readonly(
          "report", [](const PyMesh& self) { return report_dict(self.report); },
          "What building the mesh found and repaired: problems, polygons triangulated, faces\n"
          "flipped, and vertex_map (input vertex -> mesh vertex, -1 when removed).")
      .def("info", &info_dict,
           "Counts, topology (components, boundary loops, genus), bounding box, measures and what\n"
           "building the mesh found, as `gics info --json` reports them.")
      .def(
          "write_off",
          [](const PyMesh& self, const std::filesystem::path& path) {
            py::gil_scoped_release release;
            write_off(path, self);
          },
          py::arg("path"), "Writes the mesh as ASCII OFF (atomically: a temporary, then renamed).")
      .def("__repr__", [](const PyMesh& self) {
        return "<gics.Mesh '" + self.name + "': " + std::to_string(self.n_vertices()) +
               " vertices, " + std::to_string(self.n_faces()) + " faces>";
      });

  m.def(
      "read_mesh",
      [](const std::filesystem::path& path, bool repair, long long max_faces, py::object progress) {
        BuildOptions options;
        options.repair = repair;
        app::WorkLimits limits = python_limits();
        if (max_faces < 1) throw InvalidArgument("max_faces must be at least 1");
        limits.read.max_faces = max_faces;
        limits.read.limit_option = "max_faces=";
        BuiltMesh built = run_long(progress, [&](const Progress& p) {
          limits.read.progress = p;
          return app::load_input_mesh(limits, path.string(), options);
        });
        return make_py_mesh(std::move(built.mesh), path.string(), std::move(built.report));
      },
      py::arg("path"), py::kw_only(), py::arg("repair") = false,
      py::arg("max_faces") = ReadLimits::kDefaultMaxFaces, py::arg("progress") = py::none(),
      R"doc(
Reads a mesh file (.off ASCII or binary, .obj, .ply ASCII or binary, .stl) and validates it.

Every count a file declares is checked against its bytes before anything is allocated; files
declaring more than `max_faces` faces or vertices are refused, and so are files larger than
such a mesh can take or than half the physical memory (the file is read whole), and paths that
are not regular files (a device, a FIFO: /dev/zero is refused at once). repair=True welds
duplicate vertices and drops unreferenced ones. The result's `report` says what was found and
repaired. progress(fraction) is called as the file is read and parsed (a quarter for reading
8 MiB chunks, the rest for parsing); returning False raises gics.Cancelled, Ctrl-C stops it.
Raises gics.IoError (missing, unreadable, not a regular file, larger than max_faces allows,
unknown extension), gics.InvalidArgument (larger than the memory allowed), gics.FormatError
(malformed or truncated, with file:line) or gics.MeshError (not a usable manifold mesh).)doc");

  m.def(
      "loop_subdivide",
      [](const PyMesh& coarse, int levels) {
        Mesh out = [&] {
          py::gil_scoped_release release;
          return loop_subdivide(coarse, levels);
        }();
        return make_py_mesh(std::move(out),
                            coarse.name + " (Loop x" + std::to_string(levels) + ")");
      },
      py::arg("mesh"), py::arg("levels") = 1,
      "Loop subdivision (OpenMesh's LoopT), `levels` times: about 4x the vertices a level.");

  py::module_ proc = m.def_submodule("procedural", "Meshes of known geometry (tests, demos).");
  const auto named = [](const char* name) {
    return [name](Mesh&& made) { return make_py_mesh(std::move(made), name); };
  };
  // A grid of a x b cells is (a + 1)(b + 1) vertices: refused above the memory budget (about
  // 600 bytes a vertex with its faces, edges and measures) before anything is allocated, so that
  // a typo such as nx=10**9 is an error, not minutes of swapping.
  const auto check_grid = [](const char* name, double a, double b) {
    const double vertices = (std::max(a, 0.0) + 1.0) * (std::max(b, 0.0) + 1.0);
    app::check_memory(python_limits(), 600.0 * vertices,
                      std::string(name) + " of about " +
                          std::to_string(static_cast<long long>(std::min(vertices, 1e18))) +
                          " vertices");
  };
  proc.def(
          "plane_patch",
          [named, check_grid](double w, double h, int nx, int ny, double jitter, unsigned seed) {
            check_grid("plane_patch", nx, ny);
            return named("plane_patch")(procedural::plane_patch(w, h, nx, ny, jitter, seed));
          },
          py::arg("width"), py::arg("height"), py::arg("nx"), py::arg("ny"),
          py::arg("jitter") = 0.0, py::arg("seed") = 1u,
          "Rectangle [0, width] x [0, height] in z = 0, nx x ny quads cut in two; vertex (i, j)\n"
          "has id j*(nx+1) + i. jitter in [0, 0.5) moves interior vertices in-plane.")
      .def(
          "icosphere",
          [named, check_grid](double r, int k) {
            if (k >= 0 && k <= 30)
              check_grid("icosphere", std::ldexp(1.0, k), 10.0 * std::ldexp(1.0, k));
            return named("icosphere")(procedural::icosphere(r, k));
          },
          py::arg("radius"), py::arg("subdivisions"),
          "Subdivided icosahedron on the sphere of `radius` at the origin: 10*4^k + 2 vertices.")
      .def(
          "uv_sphere",
          [named, check_grid](double r, int rings, int segments) {
            check_grid("uv_sphere", rings, segments);
            return named("uv_sphere")(procedural::uv_sphere(r, rings, segments));
          },
          py::arg("radius"), py::arg("rings"), py::arg("segments"), "Latitude-longitude sphere.")
      .def(
          "torus",
          [named, check_grid](double a, double b, int na, int nb) {
            check_grid("torus", na, nb);
            return named("torus")(procedural::torus(a, b, na, nb));
          },
          py::arg("major"), py::arg("minor"), py::arg("n_major"), py::arg("n_minor"),
          "Torus around the z axis.")
      .def(
          "cylinder",
          [named, check_grid](double r, double h, int na, int nl) {
            check_grid("cylinder", na, nl);
            return named("cylinder")(procedural::cylinder(r, h, na, nl));
          },
          py::arg("radius"), py::arg("height"), py::arg("n_around"), py::arg("n_along"),
          "Open cylinder around the z axis.")
      .def(
          "bent_strip",
          [named, check_grid](double l, double w, int nx, int ny, double angle) {
            check_grid("bent_strip", nx, ny);
            return named("bent_strip")(procedural::bent_strip(l, w, nx, ny, angle));
          },
          py::arg("length"), py::arg("width"), py::arg("nx"), py::arg("ny"), py::arg("angle"),
          "A plane patch rolled up about an axis: exactly isometric to the flat patch.");
}

}  // namespace gics::python
