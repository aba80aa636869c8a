// SPDX-License-Identifier: MIT
#include "gics/app/signature_flags.h"

#include "gics/core/support/error.h"

#include <string>

namespace gics::app {

SignatureOptions to_signature_options(const SignatureFlags& flags) {
  SignatureOptions o;
  o.samples = flags.samples;
  o.ls = flags.ls;
  o.normalized = flags.normalized;
  o.cone_radius = flags.cone_radius;
  try {
    o.sampling = parse_sampling(flags.sampling);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("--") + e.what());  // "--sampling: ..."
  }
  signature_radii(1.0, o);  // validates n and l_s now, before any work
  return o;
}

Source parse_sources(const std::vector<std::string>& specs, const Mesh& mesh) {
  Source source;
  for (const std::string& spec : specs)
    for (SourceElement& element : parse_source(spec, mesh).elements)
      source.elements.push_back(std::move(element));
  return source;
}

void check_source_files(const std::vector<std::string>& specs) {
  for (const std::string& spec : specs)
    if (spec.starts_with("poly:") && spec.size() > 5) check_polyline_file(spec.substr(5));
}

}  // namespace gics::app
