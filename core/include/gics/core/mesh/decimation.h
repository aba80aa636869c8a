// SPDX-License-Identifier: MIT
// Mesh decimation for the stability study (METHOD.md "Decimation stability"): OpenMesh's
// Decimater with quadric error priorities (Garland & Heckbert 1997) and half-edge collapses,
// so every surviving vertex keeps its position and its identity, recorded in a vertex map from
// low-res to high-res ids. Where two meshes share no vertices, nearest_vertex_map() pairs them
// by position instead.
#pragma once

#include "gics/core/mesh/mesh.h"
#include "gics/core/support/progress.h"

#include <filesystem>
#include <ostream>
#include <span>
#include <vector>

namespace gics {

struct DecimationOptions {
  bool prevent_normal_flips =
      true;  ///< refuse collapses that flip a face normal (ModNormalFlipping)
  /// Fraction of the collapses to the target done, polled every 4096 collapse evaluations
  /// (~4 ms; the queue's set-up included), 1 at the end; returning false cancels.
  Progress progress = {};
};

/// A decimated mesh and, for each of its vertices k, the id vertex_map[k] of the same vertex
/// (same position) in the input mesh. Survivors keep their relative order (the map ascends).
struct Decimation {
  Mesh mesh;
  std::vector<int> vertex_map;  ///< #V(low) ids into the input mesh
};

/// Collapses half-edges in order of quadric error until `target_vertices` remain, or until no
/// legal collapse is left (the result may then keep more; check mesh.n_vertices()). A target at
/// or above the vertex count returns the mesh unchanged with the identity map. The progress
/// changes nothing in the result. Throws InvalidArgument when target_vertices < 4, MeshError
/// when the result fails validation, Cancelled when the progress returns false.
Decimation decimate(const Mesh& mesh, int target_vertices, const DecimationOptions& options = {});

/// For each vertex of `low` the id of the nearest vertex of `high` (Euclidean; ties to the
/// smaller id; 0 for every vertex when `high` has none): a map for meshes that lie in one
/// frame but share no vertices. Searched in a k-d tree over `high` with bounds that never skip
/// a vertex as near as the best, so the map is exactly that of comparing every pair, in ~50 ms
/// for 44k vertices against 178k instead of 8–13 s. `progress` gets the fraction of `low` done
/// every 4096 vertices; throws Cancelled when it returns false.
std::vector<int> nearest_vertex_map(const Mesh& low, const Mesh& high,
                                    const Progress& progress = {});

/// Writes a vertex map as a .vts-style file: line k holds 1 + map[k-1] (1-based high-res id of
/// low-res vertex k-1), so read_vts(path, high.n_vertices()) reads it back. Atomic; throws
/// IoError.
void write_vertex_map(const std::filesystem::path& path, std::span<const int> map);

/// The text of write_vertex_map() into a stream (for write_files_atomically()).
void write_vertex_map(std::ostream& out, std::span<const int> map);

/// The vertex map written by `gics decimate` beside its output: FILE.off -> FILE.vmap.
std::filesystem::path vertex_map_path(const std::filesystem::path& mesh_path);

}  // namespace gics
