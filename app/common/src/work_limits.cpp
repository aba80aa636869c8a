// SPDX-License-Identifier: MIT
#include "gics/app/work_limits.h"

#include "gics/core/support/error.h"

#include <filesystem>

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
  // The whole file is read into memory: no more of it than the memory budget. A file within
  // the face limit's bound of bytes but above the budget is refused here, naming --max-memory
  // (its size from stat(), which never opens it: a FIFO cannot block), and the reader is given
  // the budget as its bound for what it opens; a file above the face limit's bound is left to
  // the reader, whose message names that limit.
  ReadLimits read = limits.read;
  const std::uint64_t budget = memory_budget(limits);
  if (read.byte_limit() > budget) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec || size <= read.byte_limit()) {
      if (!ec) check_memory(limits, static_cast<double>(size), path + ", read whole into memory,");
      read.max_bytes = budget;
    }
  }
  return load_mesh(path, options, read);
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
      (limits.max_memory > 0          ? limits.memory_option
       : limits.memory_option.empty() ? std::string("half the physical memory")
                                      : "half the physical memory; see " + limits.memory_option) +
      ")");
}

double descriptor_bytes(double rows, int samples) {
  return rows * (8.0 * samples + 16.0);
}

}  // namespace gics::app
