// SPDX-License-Identifier: MIT
// What `gics eval` shares with gics.dataset's distributed `eval`, so that both evaluate the same
// pairs and write the same files from the same results: the ground truth of a target (the .vts
// files' places), and the outputs: per descriptor the CSV curves of each shape and pooled over
// all shapes (CMC, ROC, Princeton; plain and symmetric), and OUT/summary.json.
#pragma once

#include "gics/core/evaluation/evaluation.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/mesh/mesh.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gics::app {

/// How the query pairs are found: --gt, --gt-dir, --symmetric, --queries.
struct GroundTruthSpec {
  std::string gt = "identity";  ///< identity (vertex i <-> i) or vts
  std::string gt_dir;           ///< folder of the .vts files; empty: corres/ beside each mesh
  bool symmetric = false;       ///< also <target>.sym.vts
  int queries = 0;              ///< evenly strided subsample (0: all)
};

/// The query pairs from `reference` to `target`: identity, or line k of <reference>.vts with
/// line k of <target>.vts (and <target>.sym.vts), subsampled. Throws InvalidArgument (identity
/// on meshes of other sizes, naming the target) and what read_vts_correspondence() throws.
Correspondence eval_ground_truth(const GroundTruthSpec& spec,
                                 const std::filesystem::path& reference_path, const Mesh& reference,
                                 const std::filesystem::path& target_path, const Mesh& target);

/// What the run was asked: echoed in summary.json.
struct EvalRunInfo {
  std::filesystem::path reference;
  std::vector<std::filesystem::path> shapes;  ///< as given, in the order of the results
  std::string gt = "identity";
  bool symmetric = false;
  std::string method = "heat";
  int queries_requested = 0;
  int negatives = 100;
  std::uint64_t seed = 1;
};

/// One descriptor's results, one per shape of EvalRunInfo::shapes.
struct EvalDescriptorResults {
  std::string name;
  std::vector<EvaluationResult> results;
  nlohmann::json cached;  ///< {"reference": bool, "shapes": {stem: bool}}
  double descriptor_seconds = 0, protocol_seconds = 0, total_seconds = 0;
};

/// A descriptor name as a folder name: "gics:x4" -> "gics_x4".
std::string descriptor_folder_name(std::string name);

/// Pooled protocols of several shapes: CMC and Princeton fractions are means weighted by the
/// query counts; the ROC is that of all positives and negatives together (exact).
ProtocolResults pool_protocols(const std::vector<const ProtocolResults*>& parts,
                               const std::vector<int>& queries);

/// Writes the curves and OUT/summary.json (last, atomically, as every file), creating OUT.
/// `extra` entries are added to the summary's top level (e.g. "failed" shapes).
void write_eval_outputs(const std::filesystem::path& out, const EvalRunInfo& run,
                        const std::vector<EvalDescriptorResults>& descriptors, double total_seconds,
                        const nlohmann::json& extra = nullptr);

}  // namespace gics::app
