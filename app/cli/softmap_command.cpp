// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"
#include "progress_bar.h"

#include "gics/app/output_paths.h"
#include "gics/core/applications/soft_map.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

namespace gics::cli {
namespace {

struct SoftmapCommand {
  std::string source, target, compat = "gics", out;
  app::SignatureFlags flags;
  SoftMapOptions options;
  std::vector<std::string> landmarks;
  int threads = 0;
};

Landmark parse_landmark(const std::string& text) {
  int i = -1, j = -1;
  char end = 0;
  if (std::sscanf(text.c_str(), "%d:%d%c", &i, &j, &end) != 2)
    throw InvalidArgument("--landmark '" + text + "': expected SOURCE_VERTEX:TARGET_VERTEX");
  return {i, j};
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The peak of a soft map: about eight dense #Va x #Vb double matrices (compatibility, Gibbs
/// kernel, its convolutions and the probabilities) at once.
constexpr double kSoftMapBytesPerPair = 64.0;

void run(SoftmapCommand& c, const app::WorkLimits& limits) {
  const auto ext = std::filesystem::path(c.out).extension();
  if (ext != ".npy") throw InvalidArgument(c.out + ": the soft map is written as .npy");
  if (c.options.max_vertices < 1) throw InvalidArgument("--max-vertices must be >= 1");
  app::check_output_file(c.out);
  CompatibilityOptions co{.kind = parse_compatibility(c.compat),
                          .signature = app::to_signature_options(c.flags),
                          .method = parse_method(c.flags.method),
                          .threads = c.threads};
  for (const auto& l : c.landmarks) c.options.landmarks.push_back(parse_landmark(l));
  const Mesh a = app::load_input_mesh(limits, c.source).mesh;
  const Mesh b = app::load_input_mesh(limits, c.target).mesh;
  check_soft_map_size(a, b, c.options.max_vertices);
  app::check_memory(limits,
                    kSoftMapBytesPerPair * static_cast<double>(a.n_vertices()) * b.n_vertices(),
                    "a soft map of " + std::to_string(a.n_vertices()) + " x " +
                        std::to_string(b.n_vertices()) + " vertices");
  install_interrupt_handler();
  const auto start = std::chrono::steady_clock::now();
  Eigen::MatrixXd C;
  {
    ProgressBar bar("compatibility");
    co.progress = bar.callback();
    C = compatibility_matrix(a, b, co);
  }
  const double t_compat = seconds_since(start);
  SoftMap map;
  {
    ProgressBar bar("sinkhorn");
    c.options.progress = bar.callback();
    map = soft_map(a, b, C, c.options);
  }
  const double t_total = seconds_since(start);
  write_file_atomically(c.out, [&](std::ostream& out) {
    write_npy_matrix(out, MatrixXfRowMajor(map.probabilities.cast<float>()));
  });
  std::printf(
      "soft map %dx%d (%s): compatibility %.2f s, Sinkhorn %d iterations %.2f s, column "
      "marginal error %.2e\n",
      a.n_vertices(), b.n_vertices(), c.compat.c_str(), t_compat, map.iterations,
      t_total - t_compat, map.marginal_error);
}

}  // namespace

void add_softmap_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<SoftmapCommand>();
  CLI::App* cmd = app.add_subcommand(
      "softmap",
      "Soft map (Solomon et al. 2015, convolutional Wasserstein) from SOURCE to TARGET: entropic\n"
      "transport between the area measures, Gibbs kernel of the descriptor compatibility "
      "convolved\n"
      "with both shapes' heat kernels, Sinkhorn iterations. FILE.npy gets the #Vsource x "
      "#Vtarget\n"
      "float32 matrix whose row x is x's distribution over the target vertices (rows sum to 1).");
  cmd->add_option("source", c->source, "Source mesh")->required();
  cmd->add_option("target", c->target, "Target mesh")->required();
  cmd->add_option("--compat", c->compat, "Compatibility: gics (D_GICS) or wks")
      ->capture_default_str();
  c->flags.method = "heat";  // all-vertex signatures of both shapes: exact would take ~100x longer
  add_signature_flags(cmd, c->flags);
  cmd->add_option("--gamma", c->options.gamma,
                  "Entropic weight, relative to the mean compatibility")
      ->capture_default_str();
  cmd->add_option("--t-factor", c->options.t_factor, "Heat time t = T h^2 on each shape")
      ->capture_default_str();
  cmd->add_option("--iterations", c->options.max_iterations, "Most Sinkhorn iterations")
      ->capture_default_str();
  cmd->add_option("--tolerance", c->options.tolerance, "Column marginal L1 error to stop at")
      ->capture_default_str();
  cmd->add_option("--landmark", c->landmarks, "Corresponding vertices I:J (repeatable)");
  cmd->add_option("--landmark-weight", c->options.landmark_weight,
                  "Weight of the landmark term, relative to the mean compatibility")
      ->capture_default_str();
  cmd->add_option("--max-vertices", c->options.max_vertices,
                  "Refuse larger shapes (the map is dense, about 64 bytes per pair of vertices at "
                  "its peak, also checked against --max-memory): decimate them first")
      ->capture_default_str();
  add_threads_option(cmd, c->threads);
  cmd->add_option("-o,--out", c->out, "Output FILE.npy")->required();
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
