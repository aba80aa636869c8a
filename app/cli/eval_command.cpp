// SPDX-License-Identifier: MIT
// `gics eval`: the paper's §5 protocols (CMC, ROC, Princeton; METHOD.md "Evaluation protocols")
// of one or more descriptors, from a reference shape to each of a set of shapes, with curves per
// shape and pooled over all shapes, a JSON summary, and optional plots (scripts/plot-eval).
#include "cli_common.h"
#include "commands.h"
#include "progress_bar.h"

#include "gics/app/eval_outputs.h"
#include "gics/app/output_paths.h"
#include "gics/core/baselines/feature_cache.h"
#include "gics/core/evaluation/evaluation.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

#ifndef GICS_PLOT_SCRIPT
#define GICS_PLOT_SCRIPT "scripts/plot-eval"
#endif

namespace gics::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// The most ROC negatives per query: a thousand times the default; the ROC of 7k queries at
/// this bound already holds 700 M distances.
constexpr int kMaxNegatives = 100'000;
/// Memory per ROC negative: kept in each descriptor's curves until the outputs are written
/// (24 bytes: threshold, TPR, FPR), plus what building a curve takes at its peak (80 bytes: the
/// distances, their sort and the curve's vectors before they are copied).
constexpr double kBytesPerNegative = 24.0, kBytesPerPooledNegative = 80.0;

struct EvalCommand {
  std::string reference;
  std::vector<std::string> shapes;
  std::string gt = "identity";
  std::string gt_dir;
  bool symmetric = false;
  std::vector<std::string> descriptors;
  std::string method = "heat";
  int queries = 0;
  int negatives = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string out = "eval";
  std::string cache_dir;
  bool no_cache = false;
  bool plot = false;
};

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

fs::path plot_script() {
  if (const char* s = std::getenv("GICS_PLOT_EVAL"); s && *s) return s;
  return GICS_PLOT_SCRIPT;
}

void plot(const fs::path& out) {
  const std::string script = shell_quote(plot_script().string());
  const std::string command = script + " " + shell_quote(out.string());
  if (!fs::exists(plot_script()) ||
      std::system((script + " --check >/dev/null 2>&1").c_str()) != 0) {
    std::cerr << "gics: " << plot_script().string()
              << " cannot run here (it needs Debian's python3-matplotlib); to plot later: "
              << command << '\n';
    return;
  }
  if (std::system(command.c_str()) != 0)
    throw Error("plotting failed (the results are in " + out.string() + "): " + command);
}

void run(const EvalCommand& c, const app::WorkLimits& limits) {
  const auto start = Clock::now();
  if (c.gt != "identity" && c.gt != "vts")
    throw InvalidArgument("--gt: expected identity or vts, got '" + c.gt + "'");
  if (c.symmetric && c.gt != "vts")
    throw InvalidArgument("--symmetric needs --gt vts (the symmetric maps are <shape>.sym.vts)");
  if (c.queries < 0) throw InvalidArgument("--queries must be >= 0 (0: all)");
  if (c.negatives < 1 || c.negatives > kMaxNegatives)
    throw InvalidArgument("--negatives must be 1 to " + std::to_string(kMaxNegatives) + ", got " +
                          std::to_string(c.negatives));
  const Method method = parse_method(c.method);
  std::vector<std::unique_ptr<Descriptor>> descriptors;
  std::set<std::string> names;
  for (const std::string& name : c.descriptors) {
    descriptors.push_back(make_descriptor(name));
    if (!names.insert(descriptors.back()->name()).second)
      throw InvalidArgument("--descriptor " + name + " is given twice");
  }
  std::set<std::string> stems;
  for (const std::string& s : c.shapes)
    if (!stems.insert(fs::path(s).stem().string()).second)
      throw InvalidArgument("two shapes are named '" + fs::path(s).stem().string() +
                            "': their outputs would collide");

  const fs::path out = c.out;
  app::check_output_folder(out);  // created only when the results are written

  // Meshes, solvers and ground truth first, so bad input fails before any long work.
  const Mesh reference = app::load_input_mesh(limits, c.reference).mesh;
  std::vector<Mesh> targets;
  std::vector<Correspondence> gts;
  double negatives = 0;
  for (const std::string& s : c.shapes) {
    targets.push_back(app::load_input_mesh(limits, s).mesh);
    gts.push_back(app::eval_ground_truth({c.gt, c.gt_dir, c.symmetric, c.queries}, c.reference,
                                         reference, s, targets.back()));
    negatives += static_cast<double>(gts.back().size()) * c.negatives * (c.symmetric ? 2 : 1);
  }
  app::check_memory(limits,
                    negatives * (kBytesPerNegative * static_cast<double>(descriptors.size()) +
                                 kBytesPerPooledNegative),
                    "ROC curves of " + std::to_string(static_cast<long long>(negatives)) +
                        " negatives (--negatives " + std::to_string(c.negatives) + " per query)");

  install_interrupt_handler();
  const fs::path cache = c.no_cache            ? fs::path()
                         : c.cache_dir.empty() ? default_cache_dir()
                                               : fs::path(c.cache_dir);
  const auto reference_solver = make_solver(reference, method);
  std::vector<std::unique_ptr<GeodesicSolver>> solvers;
  for (const Mesh& t : targets) solvers.push_back(make_solver(t, method));
  const std::string ref_name = fs::path(c.reference).stem().string();

  std::vector<app::EvalDescriptorResults> runs;
  for (const auto& descriptor : descriptors) {
    const auto d_start = Clock::now();
    const std::string name = descriptor->name();
    double descriptor_seconds = 0, protocol_seconds = 0;
    nlohmann::json cached = {{"reference", false}, {"shapes", nlohmann::json::object()}};
    const auto features = [&](const GeodesicSolver& solver, const std::string& label,
                              bool is_reference) {
      const auto t0 = Clock::now();
      bool hit = false;
      FeatureMatrix rows;
      {
        ProgressBar bar(name + " " + label + " descriptors");
        rows = cached_features(*descriptor, solver, cache, c.threads, bar.callback(), &hit);
      }
      descriptor_seconds += seconds_since(t0);
      (is_reference ? cached["reference"] : cached["shapes"][label]) = hit;
      return rows;
    };
    const FeatureMatrix reference_all = features(*reference_solver, ref_name, true);

    std::vector<EvaluationResult> results;
    for (size_t i = 0; i < targets.size(); ++i) {
      const std::string shape = fs::path(c.shapes[i]).stem().string();
      const FeatureMatrix target_rows = features(*solvers[i], shape, false);
      FeatureMatrix reference_rows(static_cast<Eigen::Index>(gts[i].size()), reference_all.cols());
      for (size_t k = 0; k < gts[i].size(); ++k)
        reference_rows.row(static_cast<Eigen::Index>(k)) = reference_all.row(gts[i].reference[k]);
      const auto t0 = Clock::now();
      ProgressBar bar(name + " " + ref_name + " -> " + shape);
      EvaluationOptions options;
      options.negatives_per_query = c.negatives;
      options.seed = c.seed;
      options.threads = c.threads;
      options.progress = bar.callback();
      results.push_back(
          evaluate(*descriptor, reference_rows, target_rows, gts[i], *solvers[i], options));
      protocol_seconds += seconds_since(t0);
    }

    runs.push_back({name, std::move(results), cached, descriptor_seconds, protocol_seconds,
                    seconds_since(d_start)});
  }

  // Everything is computed: only now write curves and summary (a cancelled run leaves none).
  app::EvalRunInfo info;
  info.reference = c.reference;
  info.shapes.assign(c.shapes.begin(), c.shapes.end());
  info.gt = c.gt;
  info.symmetric = c.symmetric;
  info.method = std::string(to_string(method));
  info.queries_requested = c.queries;
  info.negatives = c.negatives;
  info.seed = c.seed;
  app::write_eval_outputs(out, info, runs, seconds_since(start));
  if (c.plot)
    plot(out);
  else
    std::cerr << "gics: results in " << out.string()
              << "; to plot them: " << shell_quote(plot_script().string()) << " "
              << shell_quote(out.string()) << '\n';
}

}  // namespace

void add_eval_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<EvalCommand>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "CMC, ROC and Princeton protocols (paper §5, METHOD.md) of descriptors from a reference\n"
      "shape to each shape: OUT/summary.json (CMC@1/10/100, EER, TPR at FPR 1% and 0.1%,\n"
      "Princeton C(0), C(0.05), C(0.1), C(0.25), mean error, times) and CSV curves per\n"
      "descriptor, per shape (OUT/<descriptor>/shapes/) and pooled over all shapes\n"
      "(OUT/<descriptor>/pooled_*.csv). Descriptors are cached on disk. Geodesics (descriptors,\n"
      "ROC negatives, Princeton errors) use --method.");
  cmd->add_option("--reference", c->reference, "Reference shape M0 (queries live on it)")
      ->required();
  cmd->add_option("--shapes", c->shapes, "Target shapes M1... (M0 itself may be one)")->required();
  cmd->add_option("--gt", c->gt,
                  "Ground truth: identity (vertex i <-> i) or vts (line k of <M0>.vts <-> line k "
                  "of <Mi>.vts)")
      ->capture_default_str();
  cmd->add_option("--gt-dir", c->gt_dir,
                  "Folder of the .vts files (default: corres/ beside each mesh)");
  cmd->add_flag("--symmetric", c->symmetric,
                "Also the symmetric variants, from <Mi>.sym.vts (a match or its mirror image "
                "counts)");
  cmd->add_option(
         "-d,--descriptor", c->descriptors,
         "Descriptor, repeatable: gics:x4, gics:x2, gics:x, gics:xP, tevs, wks, hks, hog;\n"
         "gics:x4r (gics:xPrC) adds the cone model below C = 1 mean edges (--cone-radius)")
      ->required();
  cmd->add_option("-m,--method", c->method, "Geodesic method: heat, exact, fmm, dijkstra")
      ->capture_default_str();
  cmd->add_option("--queries", c->queries,
                  "Query points per shape, evenly strided over the ground truth (0: all)")
      ->capture_default_str();
  cmd->add_option("--negatives", c->negatives,
                  "ROC negatives sampled per query, 1 to " + std::to_string(kMaxNegatives))
      ->capture_default_str();
  cmd->add_option("--seed", c->seed, "Seed of the negative sampling")->capture_default_str();
  add_threads_option(cmd, c->threads);
  cmd->add_option("-o,--out", c->out, "Output folder (created when the results are written)")
      ->capture_default_str();
  cmd->add_option(
      "--cache-dir", c->cache_dir,
      "Descriptor cache (default $GICS_CACHE_DIR, $XDG_CACHE_HOME/gics or ~/.cache/gics)");
  cmd->add_flag("--no-cache", c->no_cache, "Neither read nor write the descriptor cache");
  cmd->add_flag("--plot", c->plot,
                "Draw OUT/plots/{cmc,roc,princeton}.{png,svg} with scripts/plot-eval (needs "
                "python3-matplotlib)");
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
