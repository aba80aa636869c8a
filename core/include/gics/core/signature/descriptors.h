// SPDX-License-Identifier: MIT
// Signatures of many vertices of one shape (all of them by default), and the distance map
// from one signature to every described vertex (DESIGN.md §2, "Descriptors", "DistanceMap").
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/signature/signature.h"

#include <Eigen/Core>

#include <span>
#include <string>
#include <vector>

namespace gics {

struct DescriptorOptions {
  SignatureOptions signature = {};  ///< n, f, l_s, normalization (component counts are not kept)
  int threads = 0;                  ///< worker threads; 0 = one per core
  /// Sources handed to the solver at once (multi-RHS for heat); progress and cancellation are
  /// checked between batches. 0: field_batch() of the solver, about 0.1 s of work.
  int batch = 0;
  Progress progress = {};  ///< fraction of vertices done; returning false cancels
};

/// Sources per batch of fields of `solver` for about 0.1 s of one core's work, from 1 to 32:
/// the batch a cancel waits for. From the cost per field measured on a 2-core machine (heat
/// ~0.05 µs a vertex in a batch once factored, 2.2 ms at 44k; exact ~20 µs, fmm ~2 µs,
/// dijkstra ~0.5 µs): 32 heat fields up to ~60k vertices, 11 at 177k, 2 at 711k (a batch of
/// 9 cost 9% more than 32 at 44k); one exact field from ~5k vertices up.
int field_batch(const GeodesicSolver& solver);

/// The signatures of a set of vertices, as a matrix of lengths (one row per vertex) plus each
/// row's d_max; the radii of row k are unit_radii · dmax[k] (unit_radii alone if normalized).
struct Descriptors {
  std::vector<int> vertices;   ///< described vertex ids, ascending
  Eigen::MatrixXf lengths;     ///< #vertices × n, float32 (row-major on disk)
  Eigen::VectorXd dmax;        ///< #vertices
  Eigen::VectorXd unit_radii;  ///< n: signature_radii(1, options)
  SignatureOptions options;
  Method method = Method::heat;
  std::string mesh_checksum;  ///< Mesh::checksum() of the described mesh

  /// Row k as a Signature (without component counts).
  Signature signature(Eigen::Index k) const;
};

/// Signatures of `vertices` (all vertices when empty) from fields computed by `solver`, in
/// batches on a pool of workers; fields are streamed, never all held. Deterministic whatever
/// the thread count. Throws InvalidArgument on a vertex out of range, Cancelled on cancel.
Descriptors compute_descriptors(const GeodesicSolver& solver, std::span<const int> vertices = {},
                                const DescriptorOptions& options = {});

/// D_GICS from `source` to every row of `target`: #rows distances, parallel over rows. The
/// source is compared at the descriptors' precision (float32 lengths, radii unit_radii · d_max),
/// so a vertex's own row is at distance 0. Throws InvalidArgument when the sample counts differ.
Eigen::VectorXd distance_map(const Signature& source, const Descriptors& target);

/// Concatenates descriptors of disjoint vertex sets of one mesh, computed with the same options
/// and method, into one sorted by vertex: the rows are copied unchanged, so merging the blocks of
/// a shape gives the matrix that one all-vertex computation gives. Throws InvalidArgument on
/// no parts, parts of other meshes, methods or options, and a vertex in two parts.
Descriptors merge_descriptors(std::span<const Descriptors* const> parts);

/// Parses a vertex list "0,5,10-99" (ids and inclusive ranges) against a mesh of n vertices;
/// returns ascending unique ids. Throws InvalidArgument quoting the bad item.
std::vector<int> parse_vertex_list(std::string_view list, int n_vertices);

}  // namespace gics
