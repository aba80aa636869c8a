// SPDX-License-Identifier: MIT
// Sampled distance maps for big meshes: a target prepared once (farthest-point samples, their
// descriptors, each vertex's nearest samples), then a map per source signature.
#include "bindings.h"
#include "conversions.h"
#include "python_call.h"

#include "gics/core/signature/sampled_map.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>

namespace gics::python {
namespace {

/// A SampledTarget with the solver (and mesh) it was made with and its options.
struct PySampledTarget {
  std::shared_ptr<BoundSolver> solver;
  SampledMapOptions options;
  DescriptorOptions descriptor_options;
  SampledTarget target;
};

}  // namespace

void bind_sampled_map(py::module_& m) {
  py::class_<PySampledTarget, std::shared_ptr<PySampledTarget>>(m, "SampledTarget", R"doc(
A target shape prepared for D_GICS maps from a few thousand samples instead of every vertex
(docs/RESULTS.md §6): farthest-point samples on the edge graph, their descriptors, and each
vertex's nearest samples. distance_map(signature) is exact at the samples and around the best
ones (refine cells get their own descriptors) and Shepard-interpolated elsewhere. Meant for
big meshes: on refined_elephant (44k vertices) 2000 samples find the full map's best match
within one edge for 50 of 50 sources, from 12x fewer geodesic fields.)doc")
      .def(py::init([](py::handle mesh_or_solver, int samples, int neighbours, int refine,
                       int refine_vertices, int descent_steps, int descent_starts, int n, double ls,
                       py::handle sampling, bool normalized, double cone_radius,
                       const std::string& method, int threads, py::object cache_dir,
                       py::object progress) {
             const std::filesystem::path cache = cache_dir_of(cache_dir);
             auto t = std::make_shared<PySampledTarget>();
             t->solver = solver_of(mesh_or_solver, method);
             t->options = {samples,         neighbours,    refine,
                           refine_vertices, descent_steps, descent_starts};
             t->descriptor_options.signature =
                 signature_options(n, ls, sampling, normalized, cone_radius, false);
             t->descriptor_options.threads = checked_threads(threads);
             t->target = run_long(progress, [&](const Progress& p) {
               DescriptorOptions o = t->descriptor_options;
               o.progress = p;
               return cached_sample_target(*t->solver->solver, t->options, o, cache);
             });
             return t;
           }),
           py::arg("mesh"), py::kw_only(), py::arg("samples") = 2000, py::arg("neighbours") = 3,
           py::arg("refine") = 64, py::arg("refine_vertices") = 2048, py::arg("descent_steps") = 64,
           py::arg("descent_starts") = 8, py::arg("n") = 100, py::arg("ls") = 2.0,
           py::arg("sampling") = "x4", py::arg("normalized") = false, py::arg("cone_radius") = 0.0,
           py::arg("method") = "heat", py::arg("threads") = 0, py::arg("cache_dir") = py::none(),
           py::arg("progress") = py::none(),
           "Samples `mesh` (a Mesh or GeodesicSolver) and computes the samples' descriptors with\n"
           "n radii (the signature options of the sources to compare); cache_dir (a folder, or\n"
           "True for the user cache) keeps them as the CLI does. A map refines the cells of the\n"
           "`refine` best samples (at most refine_vertices vertices, those nearest their\n"
           "samples), then descends from the best vertex of each of the descent_starts best\n"
           "cells over better 1-ring neighbours (at most descent_steps each).")
      .def_property_readonly(
          "samples",
          [](const PySampledTarget& t) { return to_numpy(std::vector<int>(t.target.samples)); },
          "Sample vertex ids, in farthest-point order.")
      .def_property_readonly(
          "nearest", [](const PySampledTarget& t) { return t.target.nearest; },
          "(#V, neighbours) indices into samples, nearest first (-1: none).")
      .def(
          "distance_map",
          [](const PySampledTarget& t, const Signature& source, py::object progress) {
            return run_long(progress, [&](const Progress& p) {
              DescriptorOptions o = t.descriptor_options;
              o.progress = p;
              return sampled_distance_map(source, t.target, *t.solver->solver, t.options, o);
            });
          },
          py::arg("signature"), py::kw_only(), py::arg("progress") = py::none(),
          "D_GICS from `signature` to every vertex (#V float64).")
      .def("__repr__", [](const PySampledTarget& t) {
        return "<gics.SampledTarget " + std::to_string(t.target.samples.size()) + " samples of " +
               std::to_string(t.solver->mesh->n_vertices()) + " vertices>";
      });
}

}  // namespace gics::python
