// SPDX-License-Identifier: MIT
// The parts of the _gics extension module, one function a concept folder of core/ (and the
// renderer; the geodesic paths apart), each adding its classes and functions to the module.
#pragma once

#include <pybind11/pybind11.h>

namespace gics::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_mesh(py::module_& m);
void bind_geodesic(py::module_& m);
void bind_geodesic_path(py::module_& m);  // after bind_geodesic: adds to GeodesicSolver
void bind_signature(py::module_& m);
void bind_sampled_map(py::module_& m);
void bind_baselines(py::module_& m);
void bind_evaluation(py::module_& m);
void bind_evaluation_records(py::module_& m);
void bind_applications(py::module_& m);
void bind_render(py::module_& m);

}  // namespace gics::python
