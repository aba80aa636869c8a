// SPDX-License-Identifier: MIT
// Private helpers shared by the point descriptors (point_descriptor.h): vertex lists, the
// geodesic solver to use, and streaming one distance field per described vertex.
#pragma once

#include "gics/core/baselines/point_descriptor.h"

#include <functional>
#include <memory>
#include <vector>

namespace gics::detail {

/// `vertices` validated against the mesh, or all vertex ids when empty.
std::vector<int> described_vertices(const Mesh& mesh, std::span<const int> vertices);

/// The caller's solver (checked to be bound to `mesh`), or a new one of options.method kept in
/// `owned`.
const GeodesicSolver& descriptor_solver(const Mesh& mesh, const DescriptorComputeOptions& options,
                                        std::unique_ptr<GeodesicSolver>& owned);

/// Receives row index and the #V distance field of vertices[row]; called concurrently for
/// different rows.
using RowFromField = std::function<void(std::size_t row, const Eigen::VectorXd& field)>;

/// Solves the field of every vertex in batches on a pool of workers (fields streamed, never
/// all held) and hands each to `row_from_field`. Throws Cancelled when progress says stop.
void for_each_field(const GeodesicSolver& solver, const std::vector<int>& vertices,
                    const DescriptorComputeOptions& options, const RowFromField& row_from_field);

/// Σ |a−b|/|a+b| over the entries, 0/0 terms skipped: the GICS, Tevs and WKS term.
double normalized_l1(std::span<const float> a, std::span<const float> b);

}  // namespace gics::detail
