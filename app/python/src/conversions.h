// SPDX-License-Identifier: MIT
// Python objects to core types and back: sources, vertex lists, signature options, solvers
// bound to the meshes they need, and arrays handed to numpy without a copy.
#pragma once

#include "gics/app/work_limits.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/mesh/mesh.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/signature/signature.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace gics::python {

namespace py = pybind11;

/// gics.Mesh: a Mesh with the name it was read or made under and what building it found.
struct PyMesh : Mesh {
  PyMesh(Mesh&& mesh, std::string name_, MeshReport report_ = {})
      : Mesh(std::move(mesh)), name(std::move(name_)), report(std::move(report_)) {}
  std::string name;
  MeshReport report;
};

/// A new gics.Mesh.
std::shared_ptr<PyMesh> make_py_mesh(Mesh&& mesh, std::string name, MeshReport report = {});

/// The limits of Python calls: the defaults (half the physical memory), refusals naming no
/// command-line option.
app::WorkLimits python_limits();

/// gics.Mesh(V, F, name, repair): V (n, 3) numbers and F (m, k >= 3) integers, validated.
/// Throws TypeError on dtypes, InvalidArgument on shapes, MeshError on the mesh.
std::shared_ptr<PyMesh> mesh_from_arrays(py::handle V, py::handle F, const std::string& name,
                                         bool repair);

/// The mesh of a (mesh, F) argument pair: mesh_of(mesh_or_V) when F is None, else a Mesh of the
/// arrays (V, F) — the plain-array entry points, as potpourri3d and libigl take them.
std::shared_ptr<PyMesh> mesh_argument(py::handle mesh_or_V, py::handle F);

/// A solver with the mesh it is bound to: the Python object keeps the mesh alive however the
/// caller drops its own reference (GeodesicSolver holds only a reference to it).
struct BoundSolver {
  std::shared_ptr<PyMesh> mesh;
  std::unique_ptr<GeodesicSolver> solver;
};

/// A solver of `method` for `mesh` with default options.
std::shared_ptr<BoundSolver> make_bound_solver(std::shared_ptr<PyMesh> mesh,
                                               const std::string& method);

/// The solver of `mesh_or_solver`: the given GeodesicSolver (its method then wins), or a new one
/// of `method` for a Mesh. Throws TypeError otherwise.
std::shared_ptr<BoundSolver> solver_of(py::handle mesh_or_solver, const std::string& method);

/// The mesh of a Mesh or a GeodesicSolver. Throws TypeError otherwise.
std::shared_ptr<PyMesh> mesh_of(py::handle mesh_or_solver);

/// A source from a Source, a SurfacePoint, a vertex id (int or numpy integer), a numpy integer
/// array of vertex ids, or a list or tuple of them (their union). Throws TypeError naming what
/// was given, InvalidArgument on a negative or huge id.
Source to_source(py::handle object);

/// gics.SurfacePoint(face, bary): bary holds 3 barycentrics, or 2 (b2 = 1 - b0 - b1). Throws
/// InvalidArgument on a negative face or a bary of another size (the mesh checks the rest).
SurfacePoint make_point(int face, py::handle bary);

/// Whether `object` is a Python int (not a bool) or a numpy integer scalar.
bool is_integer(py::handle object);

/// A non-negative index from a Python int or numpy integer (operator.index), any size: throws
/// InvalidArgument naming `what` when it is negative or does not fit 64 bits, TypeError when it
/// is not an integer.
long long to_index(py::handle object, const std::string& what);

/// An index into something of `size` elements: throws InvalidArgument naming `what` and the
/// valid range [0, size) when outside it, TypeError when not an integer (bool included).
long long checked_index(py::handle object, const std::string& what, long long size);

/// The most workers a threads= argument may ask for; the core uses at most one per core.
inline constexpr int kMaxThreads = 1024;

/// A threads= argument: 0 (one per core) to kMaxThreads, else InvalidArgument.
int checked_threads(int threads);

/// Ids from None (an empty list) or a 1-D sequence / integer array. Throws TypeError on
/// non-integers (a float array is not truncated), InvalidArgument naming `what` on a negative id
/// or one past the int range.
std::vector<int> to_ids(py::handle object, const std::string& what);

/// Vertex ids from None (all: an empty list), an int, or a sequence / integer array (to_ids).
/// Throws InvalidArgument on an id out of [0, n_vertices) or an empty sequence.
std::vector<int> to_vertex_list(py::handle object, int n_vertices);

/// A path from a str, bytes or os.PathLike; TypeError naming `what` otherwise.
std::filesystem::path to_path(py::handle object, const std::string& what);

/// A cache_dir= argument: None or False (no cache: an empty path), True (the user cache,
/// default_cache_dir()), or a folder, created if missing. Throws IoError when the folder cannot
/// be created or written (the cache would otherwise silently keep nothing).
std::filesystem::path cache_dir_of(py::handle cache_dir);

/// Signature options from the keyword arguments shared by signature(), descriptors(), ...:
/// `sampling` is "x", "x2", "x4", "pow:P" or a positive number P.
SignatureOptions signature_options(int samples, double ls, py::handle sampling, bool normalized,
                                   double cone_radius, bool components = true);

/// Keyword arguments of the signature options, for the binding declarations.
#define GICS_SIGNATURE_KWARGS                                                \
  py::arg("samples") = 100, py::arg("ls") = 2.0, py::arg("sampling") = "x4", \
  py::arg("normalized") = false, py::arg("cone_radius") = 0.0

/// A vector moved into a numpy array that owns it (no copy).
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& values) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, {sizeof(T)}, owned->data(),
                        free_when_done);
}

/// A read-only array viewing memory that `owner` keeps alive.
template <class T>
py::array_t<T> read_only_view(const T* data, std::vector<py::ssize_t> shape,
                              std::vector<py::ssize_t> strides, py::handle owner) {
  py::array_t<T> a(std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace gics::python
