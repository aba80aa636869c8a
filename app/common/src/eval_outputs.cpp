// SPDX-License-Identifier: MIT
#include "gics/app/eval_outputs.h"

#include "gics/app/output_paths.h"

#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <system_error>

namespace gics::app {
namespace {

namespace fs = std::filesystem;

/// Pooled ROC of several: each curve's steps give back how many positives and negatives fell
/// at each threshold, so pooling is exact.
RocCurve pool_roc(const std::vector<const RocCurve*>& curves) {
  std::vector<double> positives, negatives;
  for (const RocCurve* roc : curves) {
    const double np = std::max<double>(1.0, static_cast<double>(roc->positives));
    const double nn = std::max<double>(1.0, static_cast<double>(roc->negatives));
    for (Eigen::Index j = 1; j < roc->thresholds.size(); ++j) {
      const auto tp = std::llround((roc->tpr[j] - roc->tpr[j - 1]) * np);
      const auto fp = std::llround((roc->fpr[j] - roc->fpr[j - 1]) * nn);
      positives.insert(positives.end(), static_cast<size_t>(tp), roc->thresholds[j]);
      negatives.insert(negatives.end(), static_cast<size_t>(fp), roc->thresholds[j]);
    }
  }
  return roc_curve(positives, negatives);
}

}  // namespace

ProtocolResults pool_protocols(const std::vector<const ProtocolResults*>& parts,
                               const std::vector<int>& queries) {
  ProtocolResults out = *parts.front();
  double total = 0;
  for (const int q : queries) total += q;
  out.cmc.setZero();
  out.princeton.fraction.setZero();
  PrincetonCurve& p = out.princeton;
  p.c0 = p.c005 = p.c01 = p.c025 = p.mean_error = 0;
  std::vector<const RocCurve*> rocs;
  for (size_t i = 0; i < parts.size(); ++i) {
    const double w = queries[i] / total;
    const PrincetonCurve& q = parts[i]->princeton;
    out.cmc += w * parts[i]->cmc;
    p.fraction += w * q.fraction;
    p.c0 += w * q.c0;
    p.c005 += w * q.c005;
    p.c01 += w * q.c01;
    p.c025 += w * q.c025;
    p.mean_error += w * q.mean_error;
    rocs.push_back(&parts[i]->roc);
  }
  out.roc = pool_roc(rocs);
  return out;
}

namespace {

void write_csv_file(const fs::path& path, const std::string& header,
                    const std::vector<const Eigen::VectorXd*>& columns,
                    const std::vector<Eigen::Index>& rows) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << header << '\n';
    for (const Eigen::Index i : rows) {
      for (size_t c = 0; c < columns.size(); ++c)
        out << (c ? "," : "") << format_value((*columns[c])[i]);
      out << '\n';
    }
  });
}

std::vector<Eigen::Index> all_rows(Eigen::Index n) {
  std::vector<Eigen::Index> rows(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) rows[static_cast<size_t>(i)] = i;
  return rows;
}

/// ROC points kept for the CSV: the first and last, and any that moves FPR or TPR by 0.001 or
/// FPR by 1% of itself since the last kept one (a ROC of 500k negatives has 500k steps; this
/// keeps a few thousand and the curve's shape on linear and logarithmic FPR axes).
std::vector<Eigen::Index> thinned_roc_rows(const RocCurve& roc) {
  std::vector<Eigen::Index> rows;
  const Eigen::Index n = roc.thresholds.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!rows.empty() && i + 1 < n) {
      const Eigen::Index k = rows.back();
      const bool moved = roc.fpr[i] - roc.fpr[k] >= 1e-3 || roc.tpr[i] - roc.tpr[k] >= 1e-3 ||
                         roc.fpr[i] >= 1.01 * roc.fpr[k] + 1e-12;
      if (!moved) continue;
    }
    rows.push_back(i);
  }
  return rows;
}

/// Writes the three curves of one variant; returns its summary entry.
nlohmann::json write_variant(const fs::path& out, const fs::path& stem, const ProtocolResults& r,
                             int queries) {
  const fs::path cmc = stem.string() + "_cmc.csv", roc = stem.string() + "_roc.csv",
                 princeton = stem.string() + "_princeton.csv";
  const Eigen::VectorXd ranks =
      Eigen::VectorXd::LinSpaced(r.cmc.size(), 1.0, static_cast<double>(r.cmc.size()));
  write_csv_file(out / cmc, "k,cmc", {&ranks, &r.cmc}, all_rows(r.cmc.size()));
  write_csv_file(out / roc, "threshold,fpr,tpr", {&r.roc.thresholds, &r.roc.fpr, &r.roc.tpr},
                 thinned_roc_rows(r.roc));
  write_csv_file(out / princeton, "radius,fraction", {&r.princeton.radii, &r.princeton.fraction},
                 all_rows(r.princeton.radii.size()));
  const auto at = [&](int k) { return r.cmc[std::min<Eigen::Index>(k, r.cmc.size()) - 1]; };
  return {{"queries", queries},
          {"cmc_at_1", at(1)},
          {"cmc_at_10", at(10)},
          {"cmc_at_100", at(100)},
          {"eer", r.roc.eer},
          {"tpr_at_fpr_0.01", r.roc.tpr_at_fpr_1},
          {"tpr_at_fpr_0.001", r.roc.tpr_at_fpr_01},
          {"roc_positives", r.roc.positives},
          {"roc_negatives", r.roc.negatives},
          {"princeton_c0", r.princeton.c0},
          {"princeton_c0.05", r.princeton.c005},
          {"princeton_c0.1", r.princeton.c01},
          {"princeton_c0.25", r.princeton.c025},
          {"princeton_mean_error", r.princeton.mean_error},
          {"files",
           {{"cmc", cmc.generic_string()},
            {"roc", roc.generic_string()},
            {"princeton", princeton.generic_string()}}}};
}

nlohmann::json write_results(const fs::path& out, const fs::path& stem,
                             const ProtocolResults& plain, const ProtocolResults* symmetric,
                             int queries) {
  nlohmann::json j = {{"plain", write_variant(out, stem, plain, queries)}};
  if (symmetric) j["symmetric"] = write_variant(out, stem.string() + "_sym", *symmetric, queries);
  return j;
}

}  // namespace

Correspondence eval_ground_truth(const GroundTruthSpec& spec, const fs::path& reference_path,
                                 const Mesh& reference, const fs::path& target_path,
                                 const Mesh& target) {
  // The .vts of a mesh (ending in `suffix`): in --gt-dir when given, else in corres/ beside it.
  const auto vts_path = [&](const fs::path& mesh, const std::string& suffix) {
    const fs::path dir =
        spec.gt_dir.empty() ? mesh.parent_path() / "corres" : fs::path(spec.gt_dir);
    return dir / (mesh.stem().string() + suffix);
  };
  Correspondence gt;
  if (spec.gt == "identity") {
    try {
      gt = identity_correspondence(reference.n_vertices(), target.n_vertices());
    } catch (const InvalidArgument&) {
      throw InvalidArgument("--gt identity: " + target_path.string() + " has " +
                            std::to_string(target.n_vertices()) + " vertices, the reference " +
                            std::to_string(reference.n_vertices()) +
                            " (identity needs shared connectivity; use --gt vts)");
    }
  } else {
    const fs::path sym = spec.symmetric ? vts_path(target_path, ".sym.vts") : fs::path();
    gt = read_vts_correspondence(vts_path(reference_path, ".vts"), reference.n_vertices(),
                                 vts_path(target_path, ".vts"), target.n_vertices(), sym);
  }
  return subsample(gt, spec.queries);
}

std::string descriptor_folder_name(std::string name) {
  for (char& ch : name)
    if (ch == ':' || ch == '/' || ch == '\\') ch = '_';
  return name;
}

void write_eval_outputs(const fs::path& out, const EvalRunInfo& run,
                        const std::vector<EvalDescriptorResults>& descriptors, double total_seconds,
                        const nlohmann::json& extra) {
  for (const EvalDescriptorResults& d : descriptors)
    if (d.results.size() != run.shapes.size())
      throw InternalError("eval outputs: " + d.name + " has " + std::to_string(d.results.size()) +
                          " results for " + std::to_string(run.shapes.size()) + " shapes");
  create_output_folder(out);
  std::error_code ec;
  nlohmann::json summary_descriptors = nlohmann::json::array();
  for (const EvalDescriptorResults& d : descriptors) {
    // Curves and summary per shape, then pooled over all shapes.
    const fs::path folder = descriptor_folder_name(d.name);
    fs::create_directories(out / folder / "shapes", ec);
    nlohmann::json per_shape = nlohmann::json::object();
    std::vector<const ProtocolResults*> plain, symmetric;
    std::vector<int> queries;
    for (size_t i = 0; i < d.results.size(); ++i) {
      const EvaluationResult& r = d.results[i];
      const bool sym = r.symmetric.cmc.size() > 0;
      const std::string shape = run.shapes[i].stem().string();
      per_shape[shape] = write_results(out, folder / "shapes" / shape, r.plain,
                                       sym ? &r.symmetric : nullptr, r.queries);
      plain.push_back(&r.plain);
      if (sym) symmetric.push_back(&r.symmetric);
      queries.push_back(r.queries);
    }
    nlohmann::json pooled = nullptr;
    if (!plain.empty()) {
      // The symmetric variant pools only when every shape has it (--symmetric gives it to all).
      const bool pool_symmetric = run.symmetric && symmetric.size() == plain.size();
      const ProtocolResults pooled_plain = pool_protocols(plain, queries);
      const ProtocolResults pooled_symmetric =
          pool_symmetric ? pool_protocols(symmetric, queries) : ProtocolResults{};
      int total_queries = 0;
      for (const int q : queries) total_queries += q;
      pooled = write_results(out, folder / "pooled", pooled_plain,
                             pool_symmetric ? &pooled_symmetric : nullptr, total_queries);
    }
    summary_descriptors.push_back({{"name", d.name},
                                   {"folder", folder.generic_string()},
                                   {"pooled", pooled},
                                   {"shapes", per_shape},
                                   {"cached", d.cached},
                                   {"time_s",
                                    {{"descriptors", d.descriptor_seconds},
                                     {"protocols", d.protocol_seconds},
                                     {"total", d.total_seconds}}}});
  }

  nlohmann::json shapes = nlohmann::json::array();
  for (const fs::path& s : run.shapes) shapes.push_back(fs::absolute(s).string());
  nlohmann::json summary = {
      {"format", "gics-eval"},
      {"version", 1},
      {"reference", fs::absolute(run.reference).string()},
      {"shapes", shapes},
      {"gt", run.gt},
      {"symmetric", run.symmetric},
      {"method", run.method},
      {"queries_requested", run.queries_requested},
      {"options",
       {{"cmc_ranks", 100},
        {"negatives_per_query", run.negatives},
        {"negative_min_distance_sqrt_area", EvaluationOptions{}.negative_min_distance},
        {"princeton_max", EvaluationOptions{}.princeton_max},
        {"princeton_step", EvaluationOptions{}.princeton_step},
        {"seed", run.seed}}},
      {"descriptors", summary_descriptors},
      {"time_s", total_seconds}};
  if (extra.is_object())
    for (const auto& [key, value] : extra.items()) summary[key] = value;
  write_file_atomically(out / "summary.json",
                        [&](std::ostream& o) { o << summary.dump(1) << '\n'; });
}

}  // namespace gics::app
