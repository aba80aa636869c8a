// SPDX-License-Identifier: MIT
// Limits on what one run may read and compute, and the memory estimates that work is checked
// against before it starts (a typo such as -n 100000000 is refused at once, with the amount
// of memory it would need, instead of running for minutes and dying of bad_alloc). The CLI
// sets them from --max-faces and --max-memory; the Python package uses the defaults.
#pragma once

#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/format_bytes.h"  // format_bytes: the memory checks' messages

#include <cstdint>
#include <string>

namespace gics::app {

struct WorkLimits {
  ReadLimits read;               ///< --max-faces: faces (and vertices) a mesh file may declare
  std::uint64_t max_memory = 0;  ///< --max-memory in bytes; 0: half the physical memory
  /// How the front end's user raises max_memory, named by refusals ("" for none: Python).
  std::string memory_option = "--max-memory";
};

/// load_mesh() within `limits.read`, and reading no more bytes than memory_budget() allows
/// (the file is read whole): every mesh a front end reads from a file goes through it.
/// Throws what load_mesh() throws, and InvalidArgument for a file above the memory budget.
BuiltMesh load_input_mesh(const WorkLimits& limits, const std::string& path,
                          const BuildOptions& options = {});

/// The memory a run may plan for: --max-memory, else half the physical memory.
std::uint64_t memory_budget(const WorkLimits& limits);

/// Throws InvalidArgument when `bytes`, an estimate of the largest allocations of `what`
/// ("descriptors of 6966 vertices x 100000 samples"), exceeds memory_budget(); the message
/// says how much would be needed and how much is allowed.
void check_memory(const WorkLimits& limits, double bytes, const std::string& what);

/// Memory of a descriptor matrix of `rows` vertices and n samples: the float32 lengths, their
/// row-major copy for the file, d_max and ids: rows × (8 n + 16) bytes.
double descriptor_bytes(double rows, int samples);

}  // namespace gics::app
