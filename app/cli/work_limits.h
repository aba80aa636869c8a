// SPDX-License-Identifier: MIT
// Limits on what one `gics` run may read and compute: the top-level --max-faces and
// --max-memory options, and the memory estimates that commands check against them before
// their long work starts (a typo such as -n 100000000 is refused at once, with the amount
// of memory it would need, instead of running for minutes and dying of bad_alloc).
#pragma once

#include "gics/core/mesh/mesh_io.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace gics::cli {

struct WorkLimits {
  ReadLimits read;               ///< --max-faces: faces (and vertices) a mesh file may declare
  std::uint64_t max_memory = 0;  ///< --max-memory in bytes; 0: half the physical memory
};

/// Adds --max-faces and --max-memory to the top-level app; with app.fallthrough() they may
/// also follow the subcommand.
void add_work_limit_options(CLI::App& app, WorkLimits& limits);

/// The memory a run may plan for: --max-memory, else half the physical memory.
std::uint64_t memory_budget(const WorkLimits& limits);

/// Throws InvalidArgument when `bytes`, an estimate of the largest allocations of `what`
/// ("descriptors of 6966 vertices x 100000 samples"), exceeds memory_budget(); the message
/// says how much would be needed and how much is allowed.
void check_memory(const WorkLimits& limits, double bytes, const std::string& what);

/// "3.2 GiB", "512 MiB", "12 KiB".
std::string format_bytes(double bytes);

}  // namespace gics::cli
