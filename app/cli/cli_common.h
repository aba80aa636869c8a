// SPDX-License-Identifier: MIT
// Command-line options shared by several `gics` subcommands (CLI11), each filling a value of the
// shared layer (app/common/: gics::app), which does the checking and the work.
#pragma once

#include "gics/app/render_scene.h"
#include "gics/app/signature_flags.h"
#include "gics/app/work_limits.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace gics::cli {

/// Adds --max-faces and --max-memory to the top-level app; with top.fallthrough() they may
/// also follow the subcommand.
void add_work_limit_options(CLI::App& top, app::WorkLimits& limits);

/// Adds -j/--threads: 0 means one per core; more than one per core are capped (TBB's arena
/// crashed at -j 70000); a negative count is a usage error.
CLI::Option* add_threads_option(CLI::App* cmd, int& threads);

/// Adds the repeatable -s/--source option with the help text of the source syntax.
CLI::Option* add_source_option(CLI::App* cmd, std::vector<std::string>& specs);

/// Adds -m/--method with `method` (exact or heat) as its default, and a help text that says why
/// that default: exact for one field (the paper's geodesics, tens of milliseconds on typical
/// meshes), heat for commands that solve one field per vertex of whole shapes.
CLI::Option* add_method_option(CLI::App* cmd, std::string& method);

/// Adds --samples (1 to SignatureOptions::kMaxSamples), --sampling, --ls, --normalized,
/// --cone-radius and --method (flags.method its default).
void add_signature_flags(CLI::App* cmd, app::SignatureFlags& flags);

/// Adds --map-samples (auto, all or a count; "auto" by default).
CLI::Option* add_map_samples_option(CLI::App* cmd, std::string& value);

/// Adds the options of app::RenderSceneOptions (`gics render` and `gics figure`), the mesh
/// files and --show included.
void add_render_scene_options(CLI::App* cmd, app::RenderSceneOptions& o);

/// app::load_scene_input() then app::build_render_scene(), with a progress bar on stderr for
/// each mesh's descriptors and Ctrl-C cancelling them.
app::RenderScene build_render_scene(const app::RenderSceneOptions& o,
                                    const app::WorkLimits& limits);

}  // namespace gics::cli
