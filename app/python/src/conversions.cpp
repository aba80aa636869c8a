// SPDX-License-Identifier: MIT
#include "conversions.h"

#include "gics/core/signature/descriptor_io.h"
#include "gics/core/support/error.h"

#include <pybind11/stl/filesystem.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace gics::python {

std::shared_ptr<PyMesh> make_py_mesh(Mesh&& mesh, std::string name, MeshReport report) {
  return std::make_shared<PyMesh>(std::move(mesh), std::move(name), std::move(report));
}

app::WorkLimits python_limits() {
  app::WorkLimits limits;
  limits.memory_option.clear();
  return limits;
}

std::shared_ptr<BoundSolver> make_bound_solver(std::shared_ptr<PyMesh> mesh,
                                               const std::string& method) {
  const Method m = parse_method(method);
  auto bound = std::make_shared<BoundSolver>();
  {
    py::gil_scoped_release release;  // the precomputation (a factorization) may take a while
    bound->solver = make_solver(*mesh, m);
  }
  bound->mesh = std::move(mesh);
  return bound;
}

std::shared_ptr<BoundSolver> solver_of(py::handle mesh_or_solver, const std::string& method) {
  if (py::isinstance<BoundSolver>(mesh_or_solver))
    return mesh_or_solver.cast<std::shared_ptr<BoundSolver>>();
  if (py::isinstance<PyMesh>(mesh_or_solver))
    return make_bound_solver(mesh_or_solver.cast<std::shared_ptr<PyMesh>>(), method);
  throw py::type_error("expected a gics.Mesh or a gics.GeodesicSolver, got " +
                       std::string(py::str(py::type::of(mesh_or_solver).attr("__name__"))));
}

std::shared_ptr<PyMesh> mesh_of(py::handle mesh_or_solver) {
  if (py::isinstance<BoundSolver>(mesh_or_solver))
    return mesh_or_solver.cast<std::shared_ptr<BoundSolver>>()->mesh;
  if (py::isinstance<PyMesh>(mesh_or_solver)) return mesh_or_solver.cast<std::shared_ptr<PyMesh>>();
  throw py::type_error("expected a gics.Mesh or a gics.GeodesicSolver, got " +
                       std::string(py::str(py::type::of(mesh_or_solver).attr("__name__"))));
}

long long to_index(py::handle object, const std::string& what) {
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(object.ptr()));
  if (!index) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  const bool negative = overflow < 0 || (overflow == 0 && v < 0);
  if (overflow != 0 || negative)
    throw InvalidArgument(what + " " + std::string(py::str(index)) + " is out of range" +
                          (negative ? " (negative)" : ""));
  return v;
}

long long checked_index(py::handle object, const std::string& what, long long size) {
  if (!PyIndex_Check(object.ptr()) || PyBool_Check(object.ptr()))
    throw py::type_error(what + " must be an int, got " +
                         std::string(py::str(py::type::of(object).attr("__name__"))));
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(object.ptr()));
  if (!index) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0 || v < 0 || v >= size)
    throw InvalidArgument(what + " " + std::string(py::str(index)) + " is out of range [0, " +
                          std::to_string(size) + ")");
  return v;
}

int checked_threads(int threads) {
  if (threads < 0 || threads > kMaxThreads)
    throw InvalidArgument("threads " + std::to_string(threads) + " is out of range [0, " +
                          std::to_string(kMaxThreads) + "] (0: one per core)");
  return threads;
}

bool is_integer(py::handle object) {
  if (PyBool_Check(object.ptr())) return false;
  if (PyLong_Check(object.ptr())) return true;
  // numpy integer scalars
  return py::isinstance(object, py::module_::import("numpy").attr("integer"));
}

namespace {

int to_vertex_id(py::handle object) {
  const long long v = to_index(object, "vertex");
  if (v > std::numeric_limits<int>::max())
    throw InvalidArgument("vertex " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

bool is_integer_array(py::handle object) {
  if (!py::isinstance<py::array>(object)) return false;
  const char kind = py::reinterpret_borrow<py::array>(object).dtype().kind();
  return kind == 'i' || kind == 'u';
}

void append_source(py::handle object, Source& out) {
  if (py::isinstance<Source>(object)) {
    for (const SourceElement& e : object.cast<const Source&>().elements) out.elements.push_back(e);
  } else if (py::isinstance<SurfacePoint>(object)) {
    out.elements.emplace_back(object.cast<SurfacePoint>());
  } else if (is_integer(object)) {
    out.elements.emplace_back(to_vertex_id(object));
  } else if (is_integer_array(object)) {
    // numpy integer arrays of vertex ids, as a list of them would be (0-d: one vertex)
    for (const int v : to_ids(py::reinterpret_borrow<py::array>(object).attr("ravel")(), "source"))
      out.elements.emplace_back(v);
  } else if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {
    for (py::handle item : object) append_source(item, out);
  } else {
    throw py::type_error(
        "a source is a vertex id, a gics.SurfacePoint, a gics.Source (gics.vertex, "
        "gics.surface_point, gics.polyline) or a list of them; got " +
        std::string(py::str(py::type::of(object).attr("__name__"))));
  }
}

}  // namespace

SurfacePoint make_point(int face, py::handle bary_in) {
  if (face < 0)
    throw InvalidArgument("face " + std::to_string(face) + " is out of range (negative)");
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

Source to_source(py::handle object) {
  Source source;
  append_source(object, source);
  if (source.elements.empty()) throw InvalidArgument("the source is empty");
  return source;
}

std::vector<int> to_ids(py::handle object, const std::string& what) {
  std::vector<int> ids;
  if (object.is_none()) return ids;
  const py::array array = py::array::ensure(object);
  if (!array || array.ndim() != 1 ||
      (array.size() > 0 && array.dtype().kind() != 'i' && array.dtype().kind() != 'u'))
    throw py::type_error(what + " must be None or a 1-D sequence of ints");
  const auto as_int64 = py::array_t<long long, py::array::c_style | py::array::forcecast>(array);
  ids.reserve(static_cast<std::size_t>(as_int64.size()));
  for (py::ssize_t i = 0; i < as_int64.size(); ++i) {
    const long long v = as_int64.data()[i];
    if (v < 0 || v > std::numeric_limits<int>::max())
      throw InvalidArgument(what + ": id " + std::to_string(v) + " is out of range");
    ids.push_back(static_cast<int>(v));
  }
  return ids;
}

std::vector<int> to_vertex_list(py::handle object, int n_vertices) {
  if (object.is_none()) return {};
  std::vector<int> ids =
      is_integer(object) ? std::vector<int>{to_vertex_id(object)} : to_ids(object, "vertices");
  for (const int v : ids)
    if (v >= n_vertices)
      throw InvalidArgument("vertex " + std::to_string(v) + " is out of range (the mesh has " +
                            std::to_string(n_vertices) + " vertices)");
  if (ids.empty()) throw InvalidArgument("vertices is empty (pass None for all vertices)");
  return ids;
}

std::filesystem::path to_path(py::handle object, const std::string& what) {
  if (!py::isinstance<py::str>(object) && !py::isinstance<py::bytes>(object) &&
      !py::hasattr(object, "__fspath__"))
    throw py::type_error(what + " must be a path (str or os.PathLike), got " +
                         std::string(py::str(py::type::of(object).attr("__name__"))));
  return object.cast<std::filesystem::path>();
}

std::filesystem::path cache_dir_of(py::handle cache_dir) {
  if (cache_dir.is_none()) return {};
  std::filesystem::path folder;
  if (py::isinstance<py::bool_>(cache_dir)) {
    if (!cache_dir.cast<bool>()) return {};
    folder = default_cache_dir();
  } else {
    folder = to_path(cache_dir, "cache_dir");
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder, ec))
    throw IoError("cache_dir " + folder.string() + ": cannot create the folder" +
                  (ec ? ": " + ec.message() : ""));
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw IoError("cache_dir " + folder.string() +
                  ": cannot write into the folder: " + std::strerror(errno));
  return folder;
}

SignatureOptions signature_options(int samples, double ls, py::handle sampling, bool normalized,
                                   double cone_radius, bool components) {
  SignatureOptions o;
  o.samples = samples;
  o.ls = ls;
  o.normalized = normalized;
  o.cone_radius = cone_radius;
  o.components = components;
  if (py::isinstance<py::str>(sampling))
    o.sampling = parse_sampling(sampling.cast<std::string>());
  else if (py::isinstance<py::float_>(sampling) || is_integer(sampling))
    o.sampling = Sampling::power(sampling.cast<double>());
  else
    throw py::type_error("sampling must be 'x', 'x2', 'x4', 'pow:P' or a positive exponent");
  signature_radii(1.0, o);  // n and l_s checked before any work
  return o;
}

}  // namespace gics::python
