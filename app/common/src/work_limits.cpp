// SPDX-License-Identifier: MIT
#include "gics/app/work_limits.h"

#include "gics/core/support/error.h"

#include <cstdio>

#include <unistd.h>

namespace gics::app {
namespace {

std::uint64_t physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{8} << 30;  // unknown: assume 8 GiB
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

}  // namespace

BuiltMesh load_input_mesh(const WorkLimits& limits, const std::string& path,
                          const BuildOptions& options) {
  return load_mesh(path, options, limits.read);
}

std::uint64_t memory_budget(const WorkLimits& limits) {
  return limits.max_memory > 0 ? limits.max_memory : physical_memory() / 2;
}

void check_memory(const WorkLimits& limits, double bytes, const std::string& what) {
  const std::uint64_t budget = memory_budget(limits);
  if (bytes <= static_cast<double>(budget)) return;
  throw InvalidArgument(
      what + " would need about " + format_bytes(bytes) + " of memory, more than the " +
      format_bytes(static_cast<double>(budget)) + " allowed (" +
      (limits.max_memory > 0 ? "--max-memory" : "half the physical memory; see --max-memory") +
      ")");
}

double descriptor_bytes(double rows, int samples) {
  return rows * (8.0 * samples + 16.0);
}

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  for (; bytes >= 1024.0 && unit < 6; ++unit) bytes /= 1024.0;
  char text[64];
  std::snprintf(text, sizeof text, unit > 0 && bytes < 10.0 ? "%.1f %s" : "%.0f %s", bytes,
                units[unit]);
  return text;
}

}  // namespace gics::app
