// SPDX-License-Identifier: MIT
// Signature and geodesic options as a front end takes them from its user (strings and plain
// numbers, e.g. the CLI's -n, --sampling, --ls, --normalized, --cone-radius, -m), and the
// sources as typed (v:123, f:77:0.2,0.3, poly:FILE), turned into core values with one message
// per mistake.
#pragma once

#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"
#include "gics/core/signature/signature.h"

#include <string>
#include <vector>

namespace gics::app {

/// Signature and geodesic flags as typed.
struct SignatureFlags {
  int samples = 100;
  std::string sampling = "x4";
  double ls = 2.0;
  bool normalized = false;
  double cone_radius = 0.0;      ///< --cone-radius: the cone model below this many mean edges
  std::string method = "exact";  ///< descriptors and distance-map set "heat"
};

/// Throws InvalidArgument on a bad sampling name ("x", "x2", "x4" or "pow:P") or n out of range.
SignatureOptions to_signature_options(const SignatureFlags& flags);

/// The union of the parsed sources (a set source when there are several).
Source parse_sources(const std::vector<std::string>& specs, const Mesh& mesh);

/// Checks what can be checked of the sources without the mesh, before loading it: that each
/// poly:FILE is a regular file within kMaxPolylineFileBytes. Throws IoError.
void check_source_files(const std::vector<std::string>& specs);

}  // namespace gics::app
