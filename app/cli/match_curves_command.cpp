// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"
#include "curve_files.h"
#include "progress_bar.h"

#include "gics/app/output_paths.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/curve_signature.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace gics::cli {
namespace {

struct MatchCurvesCommand {
  std::string mesh_a, curves_a, mesh_b, curves_b;
  app::SignatureFlags flags;
  bool json = false;
  std::string out;
};

std::vector<Signature> signatures_of(const Mesh& mesh, const CurveSet& set, Method method,
                                     const SignatureOptions& options, const std::string& label) {
  const auto solver = make_solver(mesh, method);
  ProgressBar bar(label);
  return curve_signatures(*solver, set.curves, options, bar.callback());
}

void run(const MatchCurvesCommand& c, const app::WorkLimits& limits) {
  const SignatureOptions options = app::to_signature_options(c.flags);
  const Method method = parse_method(c.flags.method);
  if (!c.out.empty()) app::check_output_file(c.out);
  const Mesh a = app::load_input_mesh(limits, c.mesh_a).mesh;
  const Mesh b = app::load_input_mesh(limits, c.mesh_b).mesh;
  const CurveSet ca = read_curves(c.curves_a, a), cb = read_curves(c.curves_b, b);
  install_interrupt_handler();
  const auto sa = signatures_of(a, ca, method, options, "curves A");
  const auto sb = signatures_of(b, cb, method, options, "curves B");
  const Eigen::MatrixXd d = signature_distance_matrix(sa, sb);
  const auto ranks = rank_rows(d);
  std::string text;
  if (c.json) {
    nlohmann::json j = nlohmann::json::array();
    for (std::size_t i = 0; i < ranks.size(); ++i) {
      nlohmann::json ranking = nlohmann::json::array();
      for (const int k : ranks[i])
        ranking.push_back({{"curve", cb.names[k]}, {"distance", d(i, k)}});
      j.push_back({{"curve", ca.names[i]}, {"ranking", ranking}});
    }
    text = j.dump(1) + "\n";
  } else {
    text = "curve_a,rank,curve_b,distance\n";
    for (std::size_t i = 0; i < ranks.size(); ++i)
      for (std::size_t r = 0; r < ranks[i].size(); ++r)
        text += ca.names[i] + ',' + std::to_string(r + 1) + ',' + cb.names[ranks[i][r]] + ',' +
                format_value(d(i, ranks[i][r])) + '\n';
  }
  if (c.out.empty())
    std::cout << text;
  else
    write_file_atomically(c.out, [&](std::ostream& out) { out << text; });
}

}  // namespace

void add_match_curves_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<MatchCurvesCommand>();
  CLI::App* cmd = app.add_subcommand(
      "match-curves",
      "Ranks the curves of shape B for every curve of shape A by D_GICS between curve signatures\n"
      "(the curve as the source set, paper §6.1). CURVES is a folder of .poly files (as\n"
      "crest-lines writes) or one .poly file. CSV curve_a,rank,curve_b,distance, or --json.");
  cmd->add_option("mesh_a", c->mesh_a, "Mesh A")->required();
  cmd->add_option("curves_a", c->curves_a, "Curves on A: folder or .poly file")->required();
  cmd->add_option("mesh_b", c->mesh_b, "Mesh B")->required();
  cmd->add_option("curves_b", c->curves_b, "Curves on B: folder or .poly file")->required();
  add_signature_flags(cmd, c->flags);
  cmd->add_flag("--json", c->json, "JSON: per curve of A, B's curves with their distances");
  cmd->add_option("-o,--out", c->out, "Write to FILE instead of stdout (atomically)");
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
