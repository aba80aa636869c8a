// SPDX-License-Identifier: MIT
// Point descriptors behind one interface (WKS, HKS, HOG, Tevs, GICS) and the Laplace–Beltrami
// spectrum the spectral ones rest on.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/baselines/spectrum.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>

namespace gics::python {
namespace {

/// Rows of a descriptor for Python: the solver (for HOG, Tevs, GICS) from a Mesh or a
/// GeodesicSolver, the work released from the GIL and cancellable.
FeatureMatrix compute_rows(const Descriptor& d, py::handle mesh_or_solver, py::object vertices,
                           const std::string& method, int threads, py::object progress) {
  const std::shared_ptr<BoundSolver> solver =
      py::isinstance<BoundSolver>(mesh_or_solver) ? solver_of(mesh_or_solver, method) : nullptr;
  const std::shared_ptr<PyMesh> mesh = mesh_of(mesh_or_solver);
  const std::vector<int> ids = to_vertex_list(vertices, mesh->n_vertices());
  const double rows = ids.empty() ? mesh->n_vertices() : static_cast<double>(ids.size());
  app::check_memory(python_limits(), 4.0 * rows * d.dimensions(),
                    d.name() + " rows of " + std::to_string(static_cast<long long>(rows)) +
                        " vertices x " + std::to_string(d.dimensions()) + " values");
  DescriptorComputeOptions o;
  o.solver = solver ? solver->solver.get() : nullptr;
  o.method = parse_method(method);
  o.threads = checked_threads(threads);
  return run_long(progress, [&](const Progress& p) {
    o.progress = p;
    return d.compute(*mesh, ids, o);
  });
}

std::span<const float> row_of(
    const py::array_t<float, py::array::c_style | py::array::forcecast>& a, int dimensions,
    const char* name) {
  if (a.ndim() != 1 || a.shape(0) != dimensions)
    throw InvalidArgument(std::string(name) + " must be a row of " + std::to_string(dimensions) +
                          " values");
  return {a.data(), static_cast<std::size_t>(a.shape(0))};
}

#define GICS_COMPUTE_KWARGS                                                    \
  py::arg("vertices") = py::none(), py::kw_only(), py::arg("method") = "heat", \
  py::arg("threads") = 0, py::arg("progress") = py::none()

}  // namespace

void bind_baselines(py::module_& m) {
  py::class_<Descriptor, std::shared_ptr<Descriptor>>(m, "Descriptor", R"doc(
A point descriptor: a feature row per vertex and a distance between rows. Make one with
gics.make_descriptor("wks" | "hks" | "hog" | "tevs" | "gics" | "gics:x2" ...) or with options
through gics.WKS(...), gics.HKS(...), gics.HOG(...), gics.Tevs(...), gics.GICS(...).)doc")
      .def_property_readonly("name", &Descriptor::name,
                             "The name as the CLI spells it: wks, hks, hog, tevs, gics:x4, ...")
      .def_property_readonly("dimensions", &Descriptor::dimensions, "Values per row.")
      .def(
          "compute",
          [](const Descriptor& d, py::handle mesh, py::object vertices, const std::string& method,
             int threads, py::object progress) {
            return compute_rows(d, mesh, std::move(vertices), method, threads, std::move(progress));
          },
          py::arg("mesh"), GICS_COMPUTE_KWARGS,
          "(#vertices, dimensions) float32 rows of `vertices` (None: all, in order). `mesh` is a\n"
          "Mesh or a GeodesicSolver, whose geodesics HOG, Tevs and GICS then use.")
      .def(
          "distance",
          [](const Descriptor& d, py::array_t<float, py::array::c_style | py::array::forcecast> a,
             py::array_t<float, py::array::c_style | py::array::forcecast> b) {
            return d.distance(row_of(a, d.dimensions(), "a"), row_of(b, d.dimensions(), "b"));
          },
          py::arg("a"), py::arg("b"), "The descriptor's distance between two rows.")
      .def("__repr__", [](const Descriptor& d) { return "<gics.Descriptor " + d.name() + ">"; });

  m.def(
      "make_descriptor",
      [](const std::string& name) { return std::shared_ptr<Descriptor>(make_descriptor(name)); },
      py::arg("name"), "A descriptor by its command-line name, with default options.");
  m.def(
      "WKS",
      [](int eigenpairs, int energies, double variance) {
        return std::shared_ptr<Descriptor>(make_wks({eigenpairs, energies, variance}));
      },
      py::kw_only(), py::arg("eigenpairs") = 300, py::arg("energies") = 100,
      py::arg("variance") = 6.0, "Wave kernel signature (Aubry et al. 2011), METHOD.md.");
  m.def(
      "HKS",
      [](int eigenpairs, int times) {
        return std::shared_ptr<Descriptor>(make_hks({eigenpairs, times}));
      },
      py::kw_only(), py::arg("eigenpairs") = 300, py::arg("times") = 100,
      "Scaled heat kernel signature (Sun et al. 2009), METHOD.md.");
  m.def(
      "HOG", [](int bins) { return std::shared_ptr<Descriptor>(make_hog({bins})); }, py::kw_only(),
      py::arg("bins") = 100,
      "Area-weighted histogram of geodesic distances, chi-squared distance.");
  m.def(
      "Tevs",
      [](int radii, double radius_fraction, double radius) {
        return std::shared_ptr<Descriptor>(make_tevs({radii, radius_fraction, radius}));
      },
      py::kw_only(), py::arg("radii") = 16, py::arg("radius_fraction") = 0.05,
      py::arg("radius") = 0.0, "Tevs et al. 2011: isocontour lengths at small radii.");
  m.def(
      "GICS",
      [](int samples, double ls, py::handle sampling, bool normalized, double cone_radius) {
        return std::shared_ptr<Descriptor>(
            make_gics(signature_options(samples, ls, sampling, normalized, cone_radius)));
      },
      py::kw_only(), GICS_SIGNATURE_KWARGS,
      "GICS as a Descriptor: a row is the n lengths followed by d_max.");

  const auto baseline = [&m](const char* name, auto make, const char* doc) {
    m.def(
        name,
        [make](py::handle mesh, py::object vertices, const std::string& method, int threads,
               py::object progress) {
          return compute_rows(*make(), mesh, std::move(vertices), method, threads,
                              std::move(progress));
        },
        py::arg("mesh"), GICS_COMPUTE_KWARGS, doc);
  };
  baseline(
      "wks", [] { return make_wks(); },
      "WKS rows (default options; gics.WKS(...).compute for others): (#vertices, 100).");
  baseline(
      "hks", [] { return make_hks(); },
      "HKS rows (default options; gics.HKS(...).compute for others): (#vertices, 100).");
  baseline(
      "hog", [] { return make_hog(); }, "HOG rows (100 bins; gics.HOG(...).compute for others).");
  baseline(
      "tevs", [] { return make_tevs(); },
      "Tevs et al. rows (16 radii; gics.Tevs(...).compute for others).");

  m.def(
      "laplacian_spectrum",
      [](const PyMesh& mesh, int count, bool unit_area, py::object progress) {
        SpectrumOptions o;
        o.count = count;
        o.unit_area = unit_area;
        app::check_memory(python_limits(), 8.0 * mesh.n_vertices() * std::max(count, 0) * 3.0,
                          std::to_string(count) + " eigenvectors of " +
                              std::to_string(mesh.n_vertices()) + " vertices");
        const Spectrum s = run_long(progress, [&](const Progress& p) {
          o.progress = p;
          return laplacian_spectrum(mesh, o);
        });
        return py::make_tuple(s.eigenvalues, s.eigenvectors, s.mass);
      },
      py::arg("mesh"), py::arg("count") = 300, py::kw_only(), py::arg("unit_area") = true,
      py::arg("progress") = py::none(),
      "The `count` smallest Laplace-Beltrami eigenpairs (cotan stiffness, lumped mass; the mesh\n"
      "scaled to unit area unless unit_area=False): (eigenvalues, eigenvectors, mass), the\n"
      "eigenvectors mass-orthonormal. progress(fraction) follows the Lanczos iteration (tens of\n"
      "seconds on 44k vertices); False cancels.");
}

}  // namespace gics::python
