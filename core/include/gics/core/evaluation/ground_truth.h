// SPDX-License-Identifier: MIT
// Ground-truth correspondences for evaluation (METHOD.md "Evaluation protocols"): the identity
// of shared connectivity, and sampled maps in `.vts` files (one 1-based vertex index a line;
// line k of A.vts corresponds to line k of B.vts) with optional left-right symmetric maps
// (`.sym.vts`, ../shared/data/README.md §2).
#pragma once

#include <filesystem>
#include <span>
#include <vector>

namespace gics {

/// Query pairs: reference vertex x_k on the reference shape, its true match y*(x_k) on the
/// target, and optionally the symmetric counterpart s(y*(x_k)) on the target.
struct Correspondence {
  std::vector<int> reference;  ///< x_k, 0-based vertex ids of the reference shape
  std::vector<int> target;     ///< y*(x_k), 0-based vertex ids of the target
  std::vector<int> symmetric;  ///< s(y*(x_k)) on the target, or empty when there is none

  std::size_t size() const { return reference.size(); }
  bool has_symmetry() const { return !symmetric.empty(); }
};

/// Vertex i ↔ vertex i for every i. Throws InvalidArgument when the counts differ.
Correspondence identity_correspondence(int reference_vertices, int target_vertices);

/// Reads a .vts file: one 1-based vertex index a line, returned 0-based. Blank lines and
/// '#' comments are skipped. Throws IoError (missing or unreadable file) or FormatError naming
/// file:line (not an integer, more than one token, index < 1 or > n_vertices, or no entries).
std::vector<int> read_vts(const std::filesystem::path& path, int n_vertices);

/// Pairs line k of the reference's .vts with line k of the target's (and of the target's
/// .sym.vts when given). Throws FormatError when the files have different lengths.
Correspondence vts_correspondence(std::span<const int> reference_vts,
                                  std::span<const int> target_vts,
                                  std::span<const int> target_sym_vts = {});

/// Reads the files and pairs them (vts_correspondence()); `target_sym` may be empty to omit
/// the symmetric map. Throws as read_vts() and vts_correspondence().
Correspondence read_vts_correspondence(const std::filesystem::path& reference,
                                       int reference_vertices, const std::filesystem::path& target,
                                       int target_vertices,
                                       const std::filesystem::path& target_sym = {});

/// A symmetric map as a full per-vertex self-map s of the target (#V ids) applied to the
/// correspondence's targets. Throws InvalidArgument on an id out of range.
void set_symmetry(Correspondence& correspondence, std::span<const int> target_self_map);

/// At most `count` pairs (all when count ≤ 0 or ≥ size), evenly strided over the pairs in their
/// order: deterministic and spread over the shape when the pairs are in vertex order.
Correspondence subsample(const Correspondence& correspondence, int count);

}  // namespace gics
