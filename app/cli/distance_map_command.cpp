// SPDX-License-Identifier: MIT
#include "cli_common.h"
#include "commands.h"
#include "progress_bar.h"

#include "gics/app/output_paths.h"
#include "gics/app/target_map.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/sampled_map.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/error.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

namespace gics::cli {
namespace {

struct DistanceMapCommand {
  std::string mesh;
  std::vector<std::string> sources;
  std::vector<std::string> targets;
  app::SignatureFlags flags;
  std::string out_dir = ".";
  std::string cache_dir;
  bool no_cache = false;
  std::string map_samples = "auto";
};

std::filesystem::path output_of(const DistanceMapCommand& c, const std::string& target) {
  return std::filesystem::path(c.out_dir) /
         (std::filesystem::path(target).stem().string() + ".npy");
}

void run(const DistanceMapCommand& c, const app::WorkLimits& limits) {
  DescriptorOptions options;
  options.signature = app::to_signature_options(c.flags);
  const Method method = parse_method(c.flags.method);
  // Output names are the targets' file stems; refuse two targets that would overwrite each other.
  std::set<std::string> stems;
  for (const auto& t : c.targets)
    if (!stems.insert(std::filesystem::path(t).stem().string()).second)
      throw InvalidArgument("two targets are named '" + std::filesystem::path(t).stem().string() +
                            "': their outputs would collide in " + c.out_dir);
  if (!std::filesystem::is_directory(c.out_dir)) throw IoError(c.out_dir + ": no such folder");
  for (const auto& t : c.targets) app::check_output_file(output_of(c, t));
  app::check_source_files(c.sources);
  const Mesh mesh = app::load_input_mesh(limits, c.mesh).mesh;
  const Source source = app::parse_sources(c.sources, mesh);
  const Signature s = signature(*make_solver(mesh, method), source, options.signature);

  install_interrupt_handler();
  const std::filesystem::path cache =
      c.cache_dir.empty() ? default_cache_dir() : std::filesystem::path(c.cache_dir);
  for (const auto& target_path : c.targets) {
    const Mesh target = app::load_input_mesh(limits, target_path).mesh;
    const int samples = app::map_samples_for(c.map_samples, target.n_vertices());
    app::check_memory(
        limits, app::target_map_bytes(target.n_vertices(), samples, options.signature.samples),
        "descriptors of " + target_path + " (" + std::to_string(target.n_vertices()) +
            " vertices x " + std::to_string(options.signature.samples) + " samples)");
    const auto solver = make_solver(target, method);
    Eigen::VectorXd map;
    {
      const std::string name = std::filesystem::path(target_path).filename().string();
      ProgressBar bar(samples > 0 ? name + " (" + std::to_string(samples) + " samples)" : name);
      options.progress = bar.callback();
      map = app::target_distance_map(s, *solver, options, samples,
                                     c.no_cache ? std::filesystem::path() : cache);
    }
    if (samples > 0)
      std::cerr << "gics: " << target_path << ": sampled map from " << samples << " of "
                << target.n_vertices() << " vertices (--map-samples all for the full one)\n";
    write_vector(output_of(c, target_path), map);
  }
}

}  // namespace

void add_distance_map_command(CLI::App& app, const app::WorkLimits& limits) {
  auto c = std::make_shared<DistanceMapCommand>();
  CLI::App* cmd = app.add_subcommand(
      "distance-map",
      "D_GICS from the signature of a source on MESH to every vertex of each target mesh: one\n"
      "OUT_DIR/<target name>.npy of #V float64 distances per target. Target descriptors are read\n"
      "from the cache when present and computed (with progress) otherwise; targets of 20000\n"
      "vertices or more get a sampled map by default (--map-samples).");
  cmd->add_option("mesh", c->mesh, "Mesh of the source (.off, .obj, .ply, .stl)")->required();
  add_source_option(cmd, c->sources);
  cmd->add_option("-t,--targets", c->targets, "Target meshes (MESH itself may be one)")->required();
  c->flags.method = "heat";  // target descriptors: one field per vertex of whole shapes
  add_signature_flags(cmd, c->flags);
  cmd->add_option("--out-dir", c->out_dir, "Folder for the outputs")->capture_default_str();
  cmd->add_option(
      "--cache-dir", c->cache_dir,
      "Descriptor cache (default $GICS_CACHE_DIR, $XDG_CACHE_HOME/gics or ~/.cache/gics)");
  cmd->add_flag("--no-cache", c->no_cache, "Neither read nor write the descriptor cache");
  add_map_samples_option(cmd, c->map_samples);
  cmd->callback([c, &limits]() { run(*c, limits); });
}

}  // namespace gics::cli
