// SPDX-License-Identifier: MIT
// Signatures of feature curves (Gehre, Bommes, Kobbelt 2016, §6.1): the GICS of a polyline on
// the surface is the signature of the distance field whose source is the whole curve; curves on
// one or several shapes are compared with D_GICS and ranked.
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/signature/signature.h"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace gics {

/// The signature of each curve, its field solved with `solver` (batched through solve_many).
/// options.cone_radius does not apply: a curve has no cone (source_signature()). Throws
/// InvalidArgument naming the curve when one is not a valid polyline on the solver's mesh,
/// Cancelled when `progress` returns false.
std::vector<Signature> curve_signatures(const GeodesicSolver& solver,
                                        std::span<const SurfacePolyline> curves,
                                        const SignatureOptions& options = {},
                                        const Progress& progress = {});

/// #a×#b matrix of D_GICS(a_i, b_j) (absolute radius matching, METHOD.md), rows computed in
/// parallel on `threads` workers (0: one per core); the same values whatever the thread count.
/// `progress` gets the fraction of rows done after each block of rows (about 2^16 signature
/// pairs, a tenth of a second); returning false throws Cancelled.
Eigen::MatrixXd signature_distance_matrix(std::span<const Signature> a,
                                          std::span<const Signature> b,
                                          const Progress& progress = {}, int threads = 1);

/// For every row of a distance matrix, the column ids by increasing distance (ties by id).
std::vector<std::vector<int>> rank_rows(const Eigen::MatrixXd& distances);

}  // namespace gics
