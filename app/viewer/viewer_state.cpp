// SPDX-License-Identifier: MIT
#include "viewer_state.h"

#include <cmath>
#include <string>

#include <sstream>

namespace gics::viewer {

SignatureOptions ViewerParams::signature_options() const {
  SignatureOptions o;
  o.samples = samples;
  o.ls = ls;
  o.sampling = Sampling::power(sampling_exponent);
  o.normalized = normalized;
  o.cone_radius = cone_radius;
  return o;
}

bool ViewerParams::computation_differs(const ViewerParams& other) const {
  return samples != other.samples || sampling_exponent != other.sampling_exponent ||
         ls != other.ls || method != other.method || normalized != other.normalized ||
         cone_radius != other.cone_radius;
}

CrestLineOptions ViewerParams::crest_options() const {
  CrestLineOptions o;
  o.ridges = crest_types != 2;
  o.valleys = crest_types != 1;
  o.threshold = crest_threshold;
  o.min_length = crest_min_length;
  return o;
}

bool ViewerParams::crest_differs(const ViewerParams& other) const {
  return crest_threshold != other.crest_threshold || crest_min_length != other.crest_min_length ||
         crest_types != other.crest_types || computation_differs(other);
}

std::string format_duration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "?";
  if (seconds < 59.5) return std::to_string(std::max(1L, std::lround(seconds))) + " s";
  if (seconds < 3570.0) return std::to_string(std::lround(seconds / 60.0)) + " min";
  const long minutes = std::lround(seconds / 60.0);
  return std::to_string(minutes / 60) + " h " + std::to_string(minutes % 60) + " min";
}

const char* to_string(DescriptorStatus status) {
  switch (status) {
    case DescriptorStatus::missing:
      return "missing";
    case DescriptorStatus::awaiting:
      return "awaiting your go";
    case DescriptorStatus::queued:
      return "queued";
    case DescriptorStatus::computing:
      return "computing";
    case DescriptorStatus::ready:
      return "ready";
    case DescriptorStatus::cancelled:
      return "cancelled";
    case DescriptorStatus::failed:
      return "failed";
  }
  return "?";
}

std::optional<std::size_t> AppState::index_of(std::uint64_t shape_id) const {
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].id() == shape_id) return i;
  return std::nullopt;
}

}  // namespace gics::viewer
