// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"

#include "gics/app/output_paths.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <sstream>

namespace gics::cli {
namespace {

struct SignatureCommand {
  std::string mesh;
  std::vector<std::string> sources;
  app::SignatureFlags flags;
  std::string out;
  bool json = false;
};

std::string to_csv(const Signature& s) {
  std::string text = "radius,length,components\n";
  for (Eigen::Index i = 0; i < s.radii.size(); ++i) {
    text += format_value(s.radii[i]);
    text += ',';
    text += format_value(s.lengths[i]);
    text += ',';
    text += std::to_string(s.components[i]);
    text += '\n';
  }
  return text;
}

std::string to_json_text(const Signature& s, const SignatureOptions& o, Method method) {
  const auto vec = [](const auto& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  const nlohmann::json j = {
      {"dmax", s.dmax},
      {"radii", vec(s.radii)},
      {"lengths", vec(s.lengths)},
      {"components",
       std::vector<int>(s.components.data(), s.components.data() + s.components.size())},
      {"options",
       {{"samples", o.samples},
        {"sampling", o.sampling.name},
        {"ls", o.ls},
        {"normalized", o.normalized},
        {"cone_radius", o.cone_radius},
        {"method", std::string(to_string(method))}}}};
  return j.dump(1) + "\n";
}

void run(const SignatureCommand& c, const app::WorkLimits& limits) {
  const SignatureOptions options = app::to_signature_options(c.flags);
  const Method method = parse_method(c.flags.method);
  if (!c.out.empty()) app::check_output_file(c.out);
  app::check_source_files(c.sources);
  const Mesh mesh = app::load_input_mesh(limits, c.mesh).mesh;
  const Source source = app::parse_sources(c.sources, mesh);
  const Signature s = signature(*make_solver(mesh, method), source, options);
  const std::string text = c.json ? to_json_text(s, options, method) : to_csv(s);
  if (c.out.empty())
    std::cout << text;
  else
    write_file_atomically(c.out, [&](std::ostream& out) { out << text; });
}

}  // namespace

void add_signature_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<SignatureCommand>();
  CLI::App* cmd = app.add_subcommand(
      "signature",
      "The geodesic iso-curve signature of a source: isocontour lengths and component counts at n\n"
      "radii r_i = f(i l_s/n) d_max / f(l_s). CSV columns radius,length,components, or --json.");
  cmd->add_option("mesh", c->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  add_source_option(cmd, c->sources);
  add_signature_flags(cmd, c->flags);
  cmd->add_option("-o,--out", c->out, "Write to FILE instead of stdout (atomically)");
  cmd->add_flag("--json", c->json, "JSON with dmax, radii, lengths, components and the options");
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
