// SPDX-License-Identifier: MIT
// The evaluation in parts, for gics.dataset's distributed `eval`: the records of a range of
// queries (evaluate_queries) as a dict of numpy arrays that pickles and saves to .npz, their
// summary into the curves of evaluate(), and the files `gics eval` writes from them.
#include "bindings.h"
#include "conversions.h"
#include "evaluation_dicts.h"
#include "python_call.h"

#include "gics/app/eval_outputs.h"
#include "gics/core/evaluation/evaluation.h"
#include "gics/core/support/error.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gics::python {
namespace {

using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <class T>
py::array_t<T> array_of(std::vector<T>&& v) {
  return to_numpy(std::move(v));
}

/// Records as {"first", "symmetric", "rank", "error", "positive", "negatives",
/// "negative_counts"} (+ the same names with "_symmetric" when symmetric): one entry a query,
/// the negatives of all queries concatenated.
py::dict records_dict(const std::vector<QueryRecord>& records, size_t first, bool symmetric) {
  py::dict d;
  d["first"] = first;
  d["symmetric"] = symmetric;
  const auto put = [&](const std::string& suffix, bool sym) {
    std::vector<int> rank, counts;
    std::vector<double> error, positive, negatives;
    for (const QueryRecord& r : records) {
      rank.push_back(sym ? r.rank_symmetric : r.rank);
      error.push_back(sym ? r.error_symmetric : r.error);
      positive.push_back(sym ? r.positive_symmetric : r.positive);
      const auto& n = sym ? r.negatives_symmetric : r.negatives;
      counts.push_back(static_cast<int>(n.size()));
      negatives.insert(negatives.end(), n.begin(), n.end());
    }
    d[py::str("rank" + suffix)] = array_of(std::move(rank));
    d[py::str("error" + suffix)] = array_of(std::move(error));
    d[py::str("positive" + suffix)] = array_of(std::move(positive));
    d[py::str("negatives" + suffix)] = array_of(std::move(negatives));
    d[py::str("negative_counts" + suffix)] = array_of(std::move(counts));
  };
  put("", false);
  if (symmetric) put("_symmetric", true);
  return d;
}

/// One entry of a records dict as a 1-D array of `n` values (n < 0: any length).
template <class Array>
Array entry(const py::dict& d, const std::string& key, py::ssize_t n) {
  if (!d.contains(key)) throw InvalidArgument("query records: no '" + key + "' entry");
  Array a = py::cast<Array>(d[py::str(key)]);
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw InvalidArgument("query records: '" + key + "' must be a 1-D array of " +
                          (n >= 0 ? std::to_string(n) : std::string("any")) + " values");
  return a;
}

/// Appends the records of dict `d` to `out`; returns its first query and symmetry.
std::pair<long long, bool> append_records(const py::dict& d, std::vector<QueryRecord>& out) {
  if (!d.contains("first") || !d.contains("symmetric"))
    throw InvalidArgument("query records: a dict of evaluate_queries() is expected");
  const long long first = py::cast<long long>(d["first"]);
  const bool symmetric = py::cast<bool>(d["symmetric"]);
  const py::ssize_t n = entry<IntArray>(d, "rank", -1).shape(0);
  const size_t base = out.size();
  out.resize(base + static_cast<size_t>(n));
  const auto take = [&](const std::string& suffix, bool sym) {
    const IntArray rank = entry<IntArray>(d, "rank" + suffix, n);
    const IntArray counts = entry<IntArray>(d, "negative_counts" + suffix, n);
    const DoubleArray error = entry<DoubleArray>(d, "error" + suffix, n);
    const DoubleArray positive = entry<DoubleArray>(d, "positive" + suffix, n);
    const DoubleArray negatives = entry<DoubleArray>(d, "negatives" + suffix, -1);
    long long total = 0;
    for (py::ssize_t i = 0; i < n; ++i) {
      if (counts.at(i) < 0 || rank.at(i) < 1)
        throw InvalidArgument("query records: ranks must be >= 1 and counts >= 0");
      total += counts.at(i);
    }
    if (total != negatives.shape(0))
      throw InvalidArgument("query records: 'negative_counts" + suffix + "' sums to " +
                            std::to_string(total) + ", but there are " +
                            std::to_string(negatives.shape(0)) + " negatives");
    const double* next = negatives.data();
    for (py::ssize_t i = 0; i < n; ++i) {
      QueryRecord& r = out[base + static_cast<size_t>(i)];
      (sym ? r.rank_symmetric : r.rank) = rank.at(i);
      (sym ? r.error_symmetric : r.error) = error.at(i);
      (sym ? r.positive_symmetric : r.positive) = positive.at(i);
      (sym ? r.negatives_symmetric : r.negatives).assign(next, next + counts.at(i));
      next += counts.at(i);
    }
  };
  take("", false);
  if (symmetric) take("_symmetric", true);
  return {first, symmetric};
}

/// The records of a dict or a list of dicts that together hold queries 0..n−1 in order.
std::vector<QueryRecord> all_records(py::handle records, bool* symmetric) {
  std::vector<py::dict> parts;
  if (py::isinstance<py::dict>(records))
    parts.push_back(py::reinterpret_borrow<py::dict>(records));
  else
    for (py::handle part : records) parts.push_back(py::cast<py::dict>(part));
  if (parts.empty()) throw InvalidArgument("query records: none given");
  std::vector<QueryRecord> out;
  for (size_t k = 0; k < parts.size(); ++k) {
    const size_t before = out.size();
    const auto [first, sym] = append_records(parts[k], out);
    if (first != static_cast<long long>(before))
      throw InvalidArgument("query records: part " + std::to_string(k) + " begins at query " +
                            std::to_string(first) + ", expected " + std::to_string(before) +
                            " (give every part, in query order)");
    if (k == 0) *symmetric = sym;
    if (sym != *symmetric)
      throw InvalidArgument("query records: some parts have the symmetric variant, some not");
  }
  return out;
}

EvaluationResult summarize(py::handle records, int target_vertices, const EvaluationOptions& o) {
  if (target_vertices < 1) throw InvalidArgument("target_vertices must be >= 1");
  bool symmetric = false;
  const std::vector<QueryRecord> all = all_records(records, &symmetric);
  return summarize_queries(all, symmetric, target_vertices, o);
}

nlohmann::json parse_json(const std::string& text, const char* what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidArgument(std::string(what) + ": not JSON (" + e.what() + ")");
  }
}

}  // namespace

void bind_evaluation_records(py::module_& m) {
  m.def(
      "evaluate_queries",
      [](const Descriptor& descriptor, py::handle target, const Correspondence& correspondence,
         const FeatureMatrix& reference_rows, const FeatureMatrix& target_rows, long long first,
         py::object last, const std::string& method, int negatives, double negative_min_distance,
         std::uint64_t seed, int threads, py::object progress) {
        const long long end =
            last.is_none() ? static_cast<long long>(correspondence.size()) : to_index(last, "last");
        if (first < 0 || end < first || end > static_cast<long long>(correspondence.size()))
          throw InvalidArgument("queries " + std::to_string(first) + " to " + std::to_string(end) +
                                " are not a range of the " + std::to_string(correspondence.size()) +
                                " pairs");
        EvaluationOptions o =
            evaluation_options(100, negatives, negative_min_distance, seed, 0.3, 0.005, threads);
        const std::shared_ptr<BoundSolver> solver = solver_of(target, method);
        const std::vector<QueryRecord> records = run_long(progress, [&](const Progress& p) {
          o.progress = p;
          return evaluate_queries(descriptor, reference_rows, target_rows, correspondence,
                                  *solver->solver, static_cast<size_t>(first),
                                  static_cast<size_t>(end), o);
        });
        return records_dict(records, static_cast<size_t>(first), correspondence.has_symmetry());
      },
      py::arg("descriptor"), py::arg("target"), py::arg("correspondence"),
      py::arg("reference_rows"), py::arg("target_rows"), py::arg("first") = 0,
      py::arg("last") = py::none(), py::kw_only(), py::arg("method") = "heat",
      py::arg("negatives") = 100, py::arg("negative_min_distance") = 0.02, py::arg("seed") = 1,
      py::arg("threads") = 0, py::arg("progress") = py::none(), R"doc(
What the protocols keep of queries first..last-1 of `correspondence` (last None: to the end), as
evaluate() computes them: the same negatives whatever the range. Rows as in evaluate()
(reference_rows: one per query of the whole correspondence). Returns a dict of numpy arrays
({"first", "symmetric", "rank", "error", "positive", "negatives", "negative_counts"} and the
"_symmetric" ones), for summarize_queries().)doc");
  m.def(
      "summarize_queries",
      [](py::handle records, int target_vertices, int cmc_ranks, double princeton_max,
         double princeton_step) {
        return evaluation_dict(summarize(
            records, target_vertices,
            evaluation_options(cmc_ranks, 100, 0.02, 1, princeton_max, princeton_step, 1)));
      },
      py::arg("records"), py::kw_only(), py::arg("target_vertices"), py::arg("cmc_ranks") = 100,
      py::arg("princeton_max") = 0.3, py::arg("princeton_step") = 0.005, R"doc(
The curves of evaluate() from the records of evaluate_queries(): one dict, or a list of dicts
that together hold queries 0, 1, ... in order. Returns what evaluate() returns.)doc");
  m.def(
      "_eval_ground_truth",
      [](const std::string& gt, const std::string& gt_dir, bool symmetric, int queries,
         const std::filesystem::path& reference_path, const PyMesh& reference,
         const std::filesystem::path& target_path, const PyMesh& target) {
        return app::eval_ground_truth({gt, gt_dir, symmetric, queries}, reference_path, reference,
                                      target_path, target);
      },
      py::arg("gt"), py::arg("gt_dir"), py::arg("symmetric"), py::arg("queries"),
      py::arg("reference_path"), py::arg("reference"), py::arg("target_path"), py::arg("target"),
      "The pairs `gics eval` evaluates (gics.dataset's eval; not a public API).");
  m.def(
      "_write_eval_outputs",
      [](const std::filesystem::path& out, const std::string& run_json, py::list descriptors,
         double total_seconds, const std::string& extra_json) {
        const nlohmann::json j = parse_json(run_json, "run");
        app::EvalRunInfo run;
        run.reference = j.at("reference").get<std::string>();
        for (const auto& s : j.at("shapes")) run.shapes.emplace_back(s.get<std::string>());
        run.gt = j.at("gt").get<std::string>();
        run.symmetric = j.at("symmetric").get<bool>();
        run.method = j.at("method").get<std::string>();
        run.queries_requested = j.at("queries_requested").get<int>();
        run.negatives = j.at("negatives").get<int>();
        run.seed = j.at("seed").get<std::uint64_t>();
        std::vector<app::EvalDescriptorResults> results;
        for (py::handle item : descriptors) {
          const auto d = py::cast<py::dict>(item);
          app::EvalDescriptorResults r;
          r.name = py::cast<std::string>(d["name"]);
          const auto counts = py::cast<std::vector<int>>(d["target_vertices"]);
          const auto shapes = py::cast<py::list>(d["records"]);
          if (counts.size() != shapes.size())
            throw InvalidArgument("one target vertex count a shape is needed");
          EvaluationOptions o;
          o.negatives_per_query = run.negatives;
          o.seed = run.seed;
          for (size_t i = 0; i < counts.size(); ++i)
            r.results.push_back(summarize(shapes[i], counts[i], o));
          r.cached = parse_json(py::cast<std::string>(d["cached"]), "cached");
          r.descriptor_seconds = py::cast<double>(d["descriptor_seconds"]);
          r.protocol_seconds = py::cast<double>(d["protocol_seconds"]);
          r.total_seconds = py::cast<double>(d["total_seconds"]);
          results.push_back(std::move(r));
        }
        const nlohmann::json extra = parse_json(extra_json, "extra");
        py::gil_scoped_release release;
        app::write_eval_outputs(out, run, results, total_seconds, extra);
      },
      py::arg("out"), py::arg("run"), py::arg("descriptors"), py::arg("total_seconds"),
      py::arg("extra") = "null",
      "The files of `gics eval` (gics.dataset's eval; not a public API).");
}

}  // namespace gics::python
