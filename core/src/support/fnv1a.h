// SPDX-License-Identifier: MIT
// FNV-1a over bytes as 16 hex digits: the checksums and cache keys of the on-disk caches.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace gics::detail {

inline std::string fnv1a_hex(const void* data, std::size_t bytes) {
  std::uint64_t hash = 1469598103934665603ULL;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ULL;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

}  // namespace gics::detail
