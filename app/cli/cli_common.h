// SPDX-License-Identifier: MIT
// Options and parsing shared by several `gics` subcommands.
#pragma once

#include "work_limits.h"

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/signature/signature.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace gics::cli {

/// load_mesh() with the run's --max-faces: every mesh the CLI reads goes through it.
BuiltMesh load_input_mesh(const WorkLimits& limits, const std::string& path,
                          const BuildOptions& options = {});

/// Memory of a descriptor matrix of `rows` vertices and n samples: the float32 lengths, their
/// row-major copy for the file, d_max and ids: rows × (8 n + 16) bytes.
double descriptor_bytes(double rows, int samples);

/// Adds -j/--threads: 0 means one per core; more than four per core are capped (TBB's arena
/// crashed at -j 70000); a negative count is a usage error.
CLI::Option* add_threads_option(CLI::App* cmd, int& threads);

/// Adds the repeatable -s/--source option with the help text of the source syntax.
CLI::Option* add_source_option(CLI::App* cmd, std::vector<std::string>& specs);

/// Adds -m/--method with `method` (exact or heat) as its default, and a help text that says why
/// that default: exact for one field (the paper's geodesics, tens of milliseconds on typical
/// meshes), heat for commands that solve one field per vertex of whole shapes.
CLI::Option* add_method_option(CLI::App* cmd, std::string& method);

/// The union of the parsed sources (a set source when there are several).
Source parse_sources(const std::vector<std::string>& specs, const Mesh& mesh);

/// Checks what can be checked of the sources without the mesh, before loading it: that each
/// poly:FILE is a regular file within kMaxPolylineFileBytes. Throws IoError.
void check_source_files(const std::vector<std::string>& specs);

/// Signature and geodesic flags as typed on the command line.
struct SignatureFlags {
  int samples = 100;
  std::string sampling = "x4";
  double ls = 2.0;
  bool normalized = false;
  double cone_radius = 0.0;      ///< --cone-radius: the cone model below this many mean edges
  std::string method = "exact";  ///< descriptors and distance-map set "heat"
};

/// Adds --samples (1 to SignatureOptions::kMaxSamples), --sampling, --ls, --normalized,
/// --cone-radius and --method (flags.method its default).
void add_signature_flags(CLI::App* cmd, SignatureFlags& flags);

/// Throws InvalidArgument on a bad sampling name ("x", "x2", "x4" or "pow:P") or n out of range.
SignatureOptions to_signature_options(const SignatureFlags& flags);

}  // namespace gics::cli
