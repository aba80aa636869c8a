// SPDX-License-Identifier: MIT
// The evaluation protocols of METHOD.md: CMC (cumulative match characteristic), ROC with
// sampled negatives, and the Princeton protocol (Kim, Lipman, Funkhouser 2011), each plain and,
// when the ground truth has a symmetric map, symmetric. Descriptor distances between queries and
// target vertices are computed block of queries by block, in parallel, keeping per query only
// what the protocols need (ranks of y*, the argmin, sampled negative distances): the
// queries × target-vertices matrix is never stored.
#pragma once

#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/support/progress.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace gics {

struct EvaluationOptions {
  int cmc_ranks = 100;                  ///< CMC(k) for k = 1..cmc_ranks
  int negatives_per_query = 100;        ///< ROC negatives sampled per query (with replacement)
  double negative_min_distance = 0.02;  ///< negatives at least this × √area from y* (and s(y*))
  std::uint64_t seed = 1;               ///< negative sampling; query k uses its own stream
  double princeton_max = 0.3;           ///< Princeton curve on [0, princeton_max] ...
  double princeton_step = 0.005;        ///< ... in steps of this (errors in units of √area)
  int block = 8;                        ///< queries per parallel block
  int threads = 0;                      ///< worker threads; 0 = one per core
  Progress progress = {};               ///< fraction of queries done; false cancels
};

/// ROC: TPR and FPR as the threshold sweeps every distinct distance, ascending, starting at
/// (0, 0); a pair is called a match when its distance is ≤ the threshold.
struct RocCurve {
  Eigen::VectorXd thresholds;  ///< ascending distinct distances (first: −inf, the (0,0) point)
  Eigen::VectorXd tpr, fpr;    ///< same size as thresholds
  double eer = 1.0;            ///< equal error rate: FPR = 1 − TPR, linearly interpolated
  double tpr_at_fpr_1 = 0.0;   ///< largest TPR with FPR ≤ 1%
  double tpr_at_fpr_01 = 0.0;  ///< largest TPR with FPR ≤ 0.1%
  long long positives = 0, negatives = 0;
};

/// Princeton: fraction of queries whose error e = d_geo(ŷ, y*)/√area is ≤ r (e is +inf when
/// the target solver does not reach ŷ from y*, e.g. on another component).
struct PrincetonCurve {
  Eigen::VectorXd radii;                       ///< 0, step, ..., max
  Eigen::VectorXd fraction;                    ///< one per radius, non-decreasing
  double c0 = 0, c005 = 0, c01 = 0, c025 = 0;  ///< the curve at r = 0, 0.05, 0.1, 0.25
  double mean_error = 0.0;                     ///< mean of e over the queries
};

/// One protocol variant (plain or symmetric).
struct ProtocolResults {
  Eigen::VectorXd cmc;  ///< cmc[k−1] = CMC(k), k = 1..cmc_ranks
  RocCurve roc;
  PrincetonCurve princeton;
};

struct EvaluationResult {
  int queries = 0;
  int target_vertices = 0;
  ProtocolResults plain;
  ProtocolResults symmetric;  ///< empty curves unless the correspondence has a symmetric map
};

/// What the protocols keep of one query once its row of descriptor distances is gone: queries
/// evaluated apart (in blocks, on other processes or machines) are summarized into the same
/// curves as one evaluate() of all of them.
struct QueryRecord {
  int rank = 0, rank_symmetric = 0;  ///< rank of y* (symmetric: of y* or s(y*))
  double error = std::numeric_limits<double>::infinity();  ///< Princeton error / √area
  double error_symmetric = std::numeric_limits<double>::infinity();
  double positive = 0.0, positive_symmetric = 0.0;     ///< ROC positive distance
  std::vector<double> negatives, negatives_symmetric;  ///< sampled ROC negative distances
};

/// Evaluates descriptor rows: `reference_rows` has one row per query (row k describes
/// correspondence.reference[k]), `target_rows` one per target vertex. Ties: y* ranks behind
/// every other vertex at the same distance (rank = 1 + #{y ≠ y*: D(x,y) ≤ D(x,y*)}); the
/// argmin is the smallest vertex id among equals. Symmetric: hit if y* or s(y*) is within the k
/// nearest (rank = 1 + #{y ∉ {y*, s(y*)}: D(x,y) ≤ min(D(x,y*), D(x,s(y*)))}, so y* and s(y*)
/// never push each other back); ROC positive distance min(D(x,y*), D(x,s(y*))) and negatives away
/// from both; Princeton error the smaller of the two. Geodesic distances on the target (negatives,
/// errors) come from `target_solver`, one field from y* (and s(y*)) per query. Deterministic
/// whatever the thread count. Throws InvalidArgument on mismatched shapes or ids out of range,
/// Cancelled.
EvaluationResult evaluate(const Descriptor& descriptor, const FeatureMatrix& reference_rows,
                          const FeatureMatrix& target_rows, const Correspondence& correspondence,
                          const GeodesicSolver& target_solver,
                          const EvaluationOptions& options = {});

/// The records of queries first..last−1 of `correspondence` alone (arguments as evaluate(); the
/// block's negatives are those evaluate() samples for the same queries, whatever the range).
/// Progress is the fraction of the range done.
std::vector<QueryRecord> evaluate_queries(const Descriptor& descriptor,
                                          const FeatureMatrix& reference_rows,
                                          const FeatureMatrix& target_rows,
                                          const Correspondence& correspondence,
                                          const GeodesicSolver& target_solver, size_t first,
                                          size_t last, const EvaluationOptions& options = {});

/// The curves of the records of all queries, in query order (evaluate() is evaluate_queries()
/// of every query, then this). `symmetric`: also the symmetric variant. Throws
/// InvalidArgument when there are no records or a symmetric record is missing its data.
EvaluationResult summarize_queries(std::span<const QueryRecord> records, bool symmetric,
                                   int target_vertices, const EvaluationOptions& options = {});

/// Computes the rows (reference: query vertices only; target: all vertices) with the solvers'
/// meshes and geodesics, then evaluate(). Progress: descriptors first, then the protocols.
EvaluationResult evaluate(const Descriptor& descriptor, const GeodesicSolver& reference_solver,
                          const GeodesicSolver& target_solver, const Correspondence& correspondence,
                          const EvaluationOptions& options = {});

/// The ROC curve of positive and negative distances (exposed for tests and plots).
RocCurve roc_curve(std::span<const double> positives, std::span<const double> negatives);

/// The Princeton curve of per-query errors.
PrincetonCurve princeton_curve(std::span<const double> errors, double max_radius, double step);

}  // namespace gics
