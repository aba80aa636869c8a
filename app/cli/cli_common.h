// SPDX-License-Identifier: MIT
// Options and parsing shared by several `gics` subcommands.
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/signature/signature.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace gics::cli {

/// Adds the repeatable -s/--source option with the help text of the source syntax.
CLI::Option* add_source_option(CLI::App* cmd, std::vector<std::string>& specs);

/// Adds -m/--method with `method` (exact or heat) as its default, and a help text that says why
/// that default: exact for one field (the paper's geodesics, tens of milliseconds on typical
/// meshes), heat for commands that solve one field per vertex of whole shapes.
CLI::Option* add_method_option(CLI::App* cmd, std::string& method);

/// The union of the parsed sources (a set source when there are several).
Source parse_sources(const std::vector<std::string>& specs, const Mesh& mesh);

/// Signature and geodesic flags as typed on the command line.
struct SignatureFlags {
  int samples = 100;
  std::string sampling = "x4";
  double ls = 2.0;
  bool normalized = false;
  std::string method = "exact";  ///< descriptors and distance-map set "heat"
};

/// Adds --samples, --sampling, --ls, --normalized and --method (flags.method its default).
void add_signature_flags(CLI::App* cmd, SignatureFlags& flags);

/// Throws InvalidArgument on a bad sampling name ("x", "x2", "x4" or "pow:P").
SignatureOptions to_signature_options(const SignatureFlags& flags);

}  // namespace gics::cli
