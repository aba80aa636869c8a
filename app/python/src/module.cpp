// SPDX-License-Identifier: MIT
// gics._gics: the core, the renderer and the scene of `gics render` for Python (the pure-Python
// layer in gics/ re-exports it with conveniences). Exceptions: gics.Error and its kinds, with
// InvalidArgument also a ValueError and IoError also an OSError.
#include "bindings.h"

#include "gics/core/support/error.h"
#include "gics/core/support/progress.h"

namespace gics::python {

void bind_errors(py::module_& m) {
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  error.doc() = "Base of every error gics raises on purpose; its message is one line.";
  static py::exception<IoError> io(m, "IoError", py::make_tuple(error, py::handle(PyExc_OSError)));
  io.doc() = "A file could not be opened, read or written, or its format is unknown.";
  static py::exception<FormatError> format(m, "FormatError", error);
  format.doc() = "A file was read but is truncated or malformed; the message names file:line.";
  static py::exception<MeshError> mesh(m, "MeshError", error);
  mesh.doc() = "A mesh that cannot be used: empty, non-finite, non-manifold, degenerate, ...";
  static py::exception<InvalidArgument> invalid(
      m, "InvalidArgument", py::make_tuple(error, py::handle(PyExc_ValueError)));
  invalid.doc() = "An argument outside its valid range (also a ValueError).";
  static py::exception<Cancelled> cancelled(m, "Cancelled", error);
  cancelled.doc() = "Work stopped because its progress callable returned False.";
  static py::exception<InternalError> internal(m, "InternalError", error);
  internal.doc() = "An invariant of gics failed: a bug, never the caller's input.";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const IoError& e) {
      PyErr_SetString(io.ptr(), e.what());
    } catch (const FormatError& e) {
      PyErr_SetString(format.ptr(), e.what());
    } catch (const MeshError& e) {
      PyErr_SetString(mesh.ptr(), e.what());
    } catch (const InvalidArgument& e) {
      PyErr_SetString(invalid.ptr(), e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(internal.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    } catch (const py::cast_error& e) {
      // A value of the wrong type met deep inside a conversion (a list of the wrong things, a
      // dict entry): a TypeError, as for a wrong argument, not pybind11's RuntimeError.
      PyErr_SetString(PyExc_TypeError, e.what());
    }
  });
}

}  // namespace gics::python

PYBIND11_MODULE(_gics, m) {
  using namespace gics::python;
  m.doc() = "The compiled core of the gics package (import gics, not gics._gics).";
  bind_errors(m);
  bind_mesh(m);
  bind_geodesic(m);
  bind_geodesic_path(m);
  bind_signature(m);
  bind_sampled_map(m);
  bind_baselines(m);
  bind_evaluation(m);
  bind_evaluation_records(m);
  bind_applications(m);
  bind_render(m);
}
