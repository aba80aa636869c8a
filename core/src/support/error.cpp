// SPDX-License-Identifier: MIT
#include "gics/core/support/error.h"
#include "gics/core/support/format_bytes.h"

#include <cstdio>
#include <filesystem>

namespace gics::detail {

void throw_internal(const char* condition, const char* file, int line, const std::string& message) {
  throw InternalError("internal error: " + message + " (check '" + condition + "' failed at " +
                      std::filesystem::path(file).filename().string() + ":" + std::to_string(line) +
                      ")");
}

}  // namespace gics::detail

namespace gics {

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  for (; bytes >= 1024.0 && unit < 6; ++unit) bytes /= 1024.0;
  char text[64];
  std::snprintf(text, sizeof text, unit > 0 && bytes < 10.0 ? "%.1f %s" : "%.0f %s", bytes,
                units[unit]);
  return text;
}

}  // namespace gics
