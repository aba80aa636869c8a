// SPDX-License-Identifier: MIT
// Subcommands of `gics`; each registers itself on the top-level CLI11 app. `limits` (the
// top-level --max-faces and --max-memory) is read when the command runs, after parsing.
#pragma once

#include "gics/app/work_limits.h"

#include <CLI/CLI.hpp>

namespace gics::cli {

/// `gics info MESH [--json] [--repair]`: counts, topology, geometry and problems of a mesh.
void add_info_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics geodesic MESH --source S [--source S2 ...] [--method M] [--out FILE.npy|FILE.csv]`:
/// one distance field, to a file or one value a line on stdout.
void add_geodesic_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics path MESH --source S --target T [--target T2 ...] [--method M] [--out FILE]`: the
/// shortest path to each target (FILE.obj, .poly or .json), a summary line each on stdout.
void add_path_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics signature MESH --source S [options] [--out FILE.csv] [--json]`: one signature.
void add_signature_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics crest-lines MESH [--threshold T] [--min-length L] [--type ridge|valley|both] --out DIR`:
/// ridges and valleys as polyline files.
void add_crest_lines_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics descriptors MESH [--vertices LIST] [options] --out FILE.npy`: many signatures.
void add_descriptors_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics decimate MESH --vertices N --out FILE.off`: OpenMesh decimation, plus FILE.vmap.
void add_decimate_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics distance-map MESH --source S --targets MESH... [--out-dir D]`: the heatmaps.
void add_distance_map_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics eval --reference M0 --shapes M1... --descriptor D... --out DIR`: CMC, ROC, Princeton.
void add_eval_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics isocontours MESH --source S --radius R --out FILE.obj|.ply`: the curves.
void add_isocontours_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics render MESH... [--source S] [--show ...] --out FILE.png`: headless screenshot.
void add_render_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics figure MESH... --source S [--width-mm W --dpi D] --out FILE.png`: a print-ready figure.
void add_figure_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics match-curves MESH_A CURVES_A MESH_B CURVES_B [options]`: rankings of curve signatures.
void add_match_curves_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics softmap SOURCE TARGET [--compat gics|wks] --out FILE.npy`: a soft map.
void add_softmap_command(CLI::App& app, const app::WorkLimits& limits);

/// `gics stability HIGH LOW... --descriptor D [--out DIR]`: distances to high-res counterparts.
void add_stability_command(CLI::App& app, const app::WorkLimits& limits);

}  // namespace gics::cli
