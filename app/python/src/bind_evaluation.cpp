// SPDX-License-Identifier: MIT
// Ground truth, the evaluation protocols (CMC, ROC, Princeton) and decimation stability; results
// as dicts of numpy arrays.
#include "bindings.h"
#include "conversions.h"
#include "evaluation_dicts.h"
#include "python_call.h"

#include "gics/core/evaluation/evaluation.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/evaluation/stability.h"
#include "gics/core/mesh/decimation.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <limits>

namespace gics::python {
namespace {

py::dict roc_dict(const RocCurve& r) {
  py::dict d;
  d["thresholds"] = r.thresholds;
  d["tpr"] = r.tpr;
  d["fpr"] = r.fpr;
  d["eer"] = r.eer;
  d["tpr_at_fpr_1"] = r.tpr_at_fpr_1;
  d["tpr_at_fpr_01"] = r.tpr_at_fpr_01;
  d["positives"] = r.positives;
  d["negatives"] = r.negatives;
  return d;
}

py::dict princeton_dict(const PrincetonCurve& p) {
  py::dict d;
  d["radii"] = p.radii;
  d["fraction"] = p.fraction;
  d["c0"] = p.c0;
  d["c005"] = p.c005;
  d["c01"] = p.c01;
  d["c025"] = p.c025;
  d["mean_error"] = p.mean_error;
  return d;
}

py::dict protocol_dict(const ProtocolResults& r) {
  py::dict d;
  d["cmc"] = r.cmc;
  d["roc"] = roc_dict(r.roc);
  d["princeton"] = princeton_dict(r.princeton);
  return d;
}

py::dict stability_dict(const StabilityResult& r) {
  py::dict d;
  d["distance"] = r.distance;
  d["normalized"] = r.normalized;
  d["counterpart"] = to_numpy(std::vector<int>(r.counterpart));
  d["bound"] = r.bound;
  d["mean"] = r.mean;
  d["max"] = r.max;
  return d;
}

}  // namespace

EvaluationOptions evaluation_options(int cmc_ranks, int negatives, double negative_min_distance,
                                     std::uint64_t seed, double princeton_max,
                                     double princeton_step, int threads) {
  EvaluationOptions o;
  o.cmc_ranks = cmc_ranks;
  o.negatives_per_query = negatives;
  o.negative_min_distance = negative_min_distance;
  o.seed = seed;
  o.princeton_max = princeton_max;
  o.princeton_step = princeton_step;
  o.threads = checked_threads(threads);
  return o;
}

py::dict evaluation_dict(const EvaluationResult& r) {
  py::dict d;
  d["queries"] = r.queries;
  d["target_vertices"] = r.target_vertices;
  d["plain"] = protocol_dict(r.plain);
  d["symmetric"] = r.symmetric.cmc.size() > 0 ? py::object(protocol_dict(r.symmetric)) : py::none();
  return d;
}

void bind_evaluation(py::module_& m) {
  py::class_<Correspondence>(m, "Correspondence", R"doc(
Query pairs for evaluation: reference[k] on the reference shape matches target[k] on the target;
symmetric[k] (optional) is its left-right counterpart on the target.)doc")
      .def(py::init([](py::handle reference, py::handle target, py::handle symmetric) {
             Correspondence c{to_ids(reference, "reference"), to_ids(target, "target"),
                              to_ids(symmetric, "symmetric")};
             if (c.reference.size() != c.target.size() ||
                 (!c.symmetric.empty() && c.symmetric.size() != c.target.size()))
               throw InvalidArgument("reference, target (and symmetric) must have equal lengths");
             return c;
           }),
           py::arg("reference"), py::arg("target"), py::arg("symmetric") = py::none())
      .def_property_readonly(
          "reference",
          [](const Correspondence& c) { return to_numpy(std::vector<int>(c.reference)); },
          "Query vertex ids on the reference shape.")
      .def_property_readonly(
          "target", [](const Correspondence& c) { return to_numpy(std::vector<int>(c.target)); },
          "Their true matches on the target.")
      .def_property_readonly(
          "symmetric",
          [](const Correspondence& c) { return to_numpy(std::vector<int>(c.symmetric)); },
          "Their left-right counterparts on the target (empty when there are none).")
      .def("__len__", &Correspondence::size)
      .def(
          "subsample",
          [](const Correspondence& c, py::object count) {
            if (count.is_none()) return c;
            const long long n = to_index(count, "count");
            if (n < 1) throw InvalidArgument("count must be at least 1 (None: every pair)");
            return subsample(
                c, static_cast<int>(std::min<long long>(n, static_cast<long long>(c.size()))));
          },
          py::arg("count"),
          "At most `count` (>= 1) pairs, evenly strided (deterministic); None keeps every pair.")
      .def(
          "with_symmetry",
          [](Correspondence c, py::handle self_map) {
            set_symmetry(c, to_ids(self_map, "target_self_map"));
            return c;
          },
          py::arg("target_self_map"),
          "A copy whose symmetric map is target_self_map (one id per target vertex) applied to\n"
          "the targets.");
  m.def(
      "identity_correspondence",
      [](py::handle reference_vertices, py::handle target_vertices) {
        const auto count = [](py::handle n, const char* what) {
          if (!is_integer(n)) throw py::type_error(std::string(what) + " must be an int");
          const long long v = to_index(n, what);
          if (v > std::numeric_limits<int>::max())
            throw InvalidArgument(std::string(what) + " is out of range");
          return static_cast<int>(v);
        };
        return identity_correspondence(count(reference_vertices, "reference_vertices"),
                                       count(target_vertices, "target_vertices"));
      },
      py::arg("reference_vertices"), py::arg("target_vertices"),
      "Vertex i <-> vertex i (shared connectivity).");
  m.def(
      "read_vts", [](const std::filesystem::path& p, int n) { return to_numpy(read_vts(p, n)); },
      py::arg("path"), py::arg("n_vertices"),
      "A .vts file (one 1-based vertex id a line) as 0-based ids.");
  m.def(
      "read_vts_correspondence",
      [](const std::filesystem::path& reference, int reference_vertices,
         const std::filesystem::path& target, int target_vertices, py::object target_sym) {
        const std::filesystem::path sym =
            target_sym.is_none() ? std::filesystem::path() : to_path(target_sym, "target_sym");
        py::gil_scoped_release release;
        return read_vts_correspondence(reference, reference_vertices, target, target_vertices, sym);
      },
      py::arg("reference"), py::arg("reference_vertices"), py::arg("target"),
      py::arg("target_vertices"), py::arg("target_sym") = py::none(),
      "Pairs line k of the reference's .vts with line k of the target's (and, given target_sym,\n"
      "its .sym.vts: the target's symmetric counterparts).");

  m.def(
      "evaluate",
      [](const Descriptor& descriptor, py::handle reference, py::handle target,
         const Correspondence& correspondence, py::object reference_rows, py::object target_rows,
         const std::string& method, int cmc_ranks, int negatives, double negative_min_distance,
         std::uint64_t seed, double princeton_max, double princeton_step, int threads,
         py::object progress) {
        EvaluationOptions o = evaluation_options(cmc_ranks, negatives, negative_min_distance, seed,
                                                 princeton_max, princeton_step, threads);
        const std::shared_ptr<BoundSolver> target_solver = solver_of(target, method);
        if (reference_rows.is_none() != target_rows.is_none())
          throw InvalidArgument("give both reference_rows and target_rows, or neither");
        if (!reference_rows.is_none()) {
          const auto a = reference_rows.cast<FeatureMatrix>();
          const auto b = target_rows.cast<FeatureMatrix>();
          return evaluation_dict(run_long(progress, [&](const Progress& p) {
            o.progress = p;
            return evaluate(descriptor, a, b, correspondence, *target_solver->solver, o);
          }));
        }
        const std::shared_ptr<BoundSolver> reference_solver = solver_of(reference, method);
        return evaluation_dict(run_long(progress, [&](const Progress& p) {
          o.progress = p;
          return evaluate(descriptor, *reference_solver->solver, *target_solver->solver,
                          correspondence, o);
        }));
      },
      py::arg("descriptor"), py::arg("reference"), py::arg("target"), py::arg("correspondence"),
      py::kw_only(), py::arg("reference_rows") = py::none(), py::arg("target_rows") = py::none(),
      py::arg("method") = "heat", py::arg("cmc_ranks") = 100, py::arg("negatives") = 100,
      py::arg("negative_min_distance") = 0.02, py::arg("seed") = 1, py::arg("princeton_max") = 0.3,
      py::arg("princeton_step") = 0.005, py::arg("threads") = 0, py::arg("progress") = py::none(),
      R"doc(
CMC, ROC and Princeton curves of `descriptor` matching `reference` to `target` (Mesh or
GeodesicSolver each) on `correspondence` (METHOD.md, "Evaluation protocols"). The rows are
computed unless given (reference_rows: one per query; target_rows: one per target vertex).
Returns {"queries", "target_vertices", "plain": {"cmc", "roc", "princeton"}, "symmetric"}, the
symmetric variant None unless the correspondence has a symmetric map.)doc");
  m.def(
      "roc_curve",
      [](std::vector<double> positives, std::vector<double> negatives) {
        return roc_dict(roc_curve(positives, negatives));
      },
      py::arg("positives"), py::arg("negatives"),
      "ROC of positive and negative distances (a match when distance <= threshold).");
  m.def(
      "princeton_curve",
      [](std::vector<double> errors, double max_radius, double step) {
        return princeton_dict(princeton_curve(errors, max_radius, step));
      },
      py::arg("errors"), py::arg("max_radius") = 0.3, py::arg("step") = 0.005,
      "Fraction of queries with error at most r, for r = 0, step, ..., max_radius.");

  m.def(
      "decimate",
      [](const PyMesh& mesh, int target_vertices, bool prevent_normal_flips, py::object progress) {
        Decimation d = run_long(progress, [&](const Progress& p) {
          return decimate(mesh, target_vertices,
                          {.prevent_normal_flips = prevent_normal_flips, .progress = p});
        });
        return py::make_tuple(make_py_mesh(std::move(d.mesh), mesh.name + " (decimated)"),
                              to_numpy(std::move(d.vertex_map)));
      },
      py::arg("mesh"), py::arg("target_vertices"), py::kw_only(),
      py::arg("prevent_normal_flips") = true, py::arg("progress") = py::none(), R"doc(
Decimates to `target_vertices` by quadric-error half-edge collapses (OpenMesh's Decimater), so
surviving vertices keep their positions. Returns (mesh, vertex_map): vertex k of the result is
vertex vertex_map[k] of the input. progress(fraction) follows the collapses; False cancels.)doc");
  m.def(
      "nearest_vertex_map",
      [](const PyMesh& low, const PyMesh& high, py::object progress) {
        return to_numpy(run_long(
            progress, [&](const Progress& p) { return nearest_vertex_map(low, high, p); }));
      },
      py::arg("low"), py::arg("high"), py::kw_only(), py::arg("progress") = py::none(),
      "For each vertex of `low` the nearest vertex of `high` (Euclidean; ties to the smaller\n"
      "id), from a k-d tree. progress(fraction) as blocks of `low` finish; False cancels.");
  m.def(
      "stability",
      [](const Descriptor& descriptor, py::handle high, py::handle low, py::handle counterpart,
         const std::string& method, int threads, py::object progress) {
        const std::shared_ptr<BoundSolver> hs = solver_of(high, method),
                                           ls = solver_of(low, method);
        const std::vector<int> map = to_ids(counterpart, "counterpart");
        return stability_dict(run_long(progress, [&](const Progress& p) {
          StabilityOptions o;
          o.threads = checked_threads(threads);
          o.progress = p;
          return stability(descriptor, *hs->solver, *ls->solver, map, o);
        }));
      },
      py::arg("descriptor"), py::arg("high"), py::arg("low"), py::arg("counterpart"), py::kw_only(),
      py::arg("method") = "heat", py::arg("threads") = 0, py::arg("progress") = py::none(), R"doc(
Descriptor stability under decimation (paper §5.3): for every vertex k of `low`, the descriptor
distance to vertex counterpart[k] of `high`, and that distance over the descriptor's bound.
Returns {"distance", "normalized", "counterpart", "bound", "mean", "max"}.)doc");
}

}  // namespace gics::python
