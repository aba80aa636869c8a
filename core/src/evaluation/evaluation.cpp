// SPDX-License-Identifier: MIT
#include "gics/core/evaluation/evaluation.h"

#include "gics/core/support/error.h"
#include "support/parallel_batches.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace gics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// SplitMix64 (Steele, Lea, Flood 2014): a small, portable generator, one stream per query.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// `count` distances D(x, y) for y drawn uniformly (with replacement) from `eligible`.
std::vector<double> sample_negatives(const std::vector<int>& eligible,
                                     const Eigen::VectorXd& distances, int count,
                                     std::uint64_t seed) {
  std::vector<double> out;
  if (eligible.empty()) return out;
  SplitMix64 rng(seed);
  SplitMix64 mixed(rng.next());  // decorrelate neighbouring seeds
  for (int i = 0; i < count; ++i)
    out.push_back(distances[eligible[mixed.next() % eligible.size()]]);
  return out;
}

/// 1 + #{y ≠ y*: D(x,y) ≤ D(x,y*)}: ties count against the true match (a NaN distance to the
/// true match ranks last).
int rank_of(const Eigen::VectorXd& distances, int truth) {
  const double d = distances[truth];
  if (std::isnan(d)) return static_cast<int>(distances.size());
  int rank = 1;
  for (Eigen::Index y = 0; y < distances.size(); ++y)
    if (y != truth && distances[y] <= d) ++rank;
  return rank;
}

/// Symmetric rank: 1 + #{y ∉ {y*, s(y*)}: D(x,y) ≤ min(D(x,y*), D(x,s(y*)))}.
int symmetric_rank_of(const Eigen::VectorXd& distances, int truth, int mirror) {
  const double d = std::min(distances[truth], distances[mirror]);
  if (std::isnan(d)) return static_cast<int>(distances.size());
  int rank = 1;
  for (Eigen::Index y = 0; y < distances.size(); ++y)
    if (y != truth && y != mirror && distances[y] <= d) ++rank;
  return rank;
}

void check_inputs(const Descriptor& descriptor, const FeatureMatrix& reference_rows,
                  const FeatureMatrix& target_rows, const Correspondence& c, int n_target) {
  const auto fail = [](const std::string& what) { throw InvalidArgument("evaluation: " + what); };
  if (c.size() == 0) fail("the correspondence has no pairs");
  if (c.target.size() != c.size() || (c.has_symmetry() && c.symmetric.size() != c.size()))
    fail("the correspondence's lists have different lengths");
  if (reference_rows.rows() != static_cast<Eigen::Index>(c.size()))
    fail("need one reference row per query");
  if (target_rows.rows() != n_target) fail("need one target row per target vertex");
  if (reference_rows.cols() != descriptor.dimensions() ||
      target_rows.cols() != descriptor.dimensions())
    fail("rows do not have the descriptor's dimensions");
  for (size_t k = 0; k < c.size(); ++k)
    if (c.target[k] < 0 || c.target[k] >= n_target ||
        (c.has_symmetry() && (c.symmetric[k] < 0 || c.symmetric[k] >= n_target)))
      fail("a true match is not a target vertex (pair " + std::to_string(k) + ")");
}

void check_options(const EvaluationOptions& options) {
  if (options.cmc_ranks < 1 || options.negatives_per_query < 0 || options.block < 1)
    throw InvalidArgument("evaluation: cmc_ranks and block must be >= 1, negatives >= 0");
}

/// The first vertex of smallest distance (NaN distances never win).
Eigen::Index argmin_of(const Eigen::VectorXd& distances) {
  Eigen::Index best = 0;
  for (Eigen::Index y = 1; y < distances.size(); ++y)
    if (distances[y] < distances[best] || std::isnan(distances[best])) best = y;
  return best;
}

Progress sub_progress(const Progress& progress, double from, double to) {
  if (!progress) return {};
  return [=](double f) { return progress(from + (to - from) * f); };
}

Eigen::VectorXd cmc_curve(std::span<const QueryRecord> results, bool symmetric, int ranks) {
  Eigen::VectorXd cmc = Eigen::VectorXd::Zero(ranks);
  for (const QueryRecord& r : results) {
    const int rank = symmetric ? r.rank_symmetric : r.rank;
    for (int k = rank; k <= ranks; ++k) cmc[k - 1] += 1.0;
  }
  return cmc / static_cast<double>(results.size());
}

ProtocolResults protocols(std::span<const QueryRecord> results, bool symmetric,
                          const EvaluationOptions& options) {
  ProtocolResults out;
  out.cmc = cmc_curve(results, symmetric, options.cmc_ranks);
  std::vector<double> positives, negatives, errors;
  for (const QueryRecord& r : results) {
    positives.push_back(symmetric ? r.positive_symmetric : r.positive);
    const auto& n = symmetric ? r.negatives_symmetric : r.negatives;
    negatives.insert(negatives.end(), n.begin(), n.end());
    errors.push_back(symmetric ? r.error_symmetric : r.error);
  }
  out.roc = roc_curve(positives, negatives);
  out.princeton = princeton_curve(errors, options.princeton_max, options.princeton_step);
  return out;
}

}  // namespace

RocCurve roc_curve(std::span<const double> positives, std::span<const double> negatives) {
  RocCurve roc;
  roc.positives = static_cast<long long>(positives.size());
  roc.negatives = static_cast<long long>(negatives.size());
  std::vector<std::pair<double, bool>> all;  // (distance, positive?)
  for (const double d : positives) all.emplace_back(d, true);
  for (const double d : negatives) all.emplace_back(d, false);
  std::sort(all.begin(), all.end());
  const double np = std::max<double>(1.0, static_cast<double>(positives.size()));
  const double nn = std::max<double>(1.0, static_cast<double>(negatives.size()));
  std::vector<double> t = {-kInf}, tpr = {0.0}, fpr = {0.0};
  double tp = 0, fp = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    (all[i].second ? tp : fp) += 1.0;
    if (i + 1 < all.size() && all[i + 1].first == all[i].first) continue;
    t.push_back(all[i].first);
    tpr.push_back(tp / np);
    fpr.push_back(fp / nn);
  }
  roc.thresholds = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  roc.tpr = Eigen::Map<const Eigen::VectorXd>(tpr.data(), static_cast<Eigen::Index>(tpr.size()));
  roc.fpr = Eigen::Map<const Eigen::VectorXd>(fpr.data(), static_cast<Eigen::Index>(fpr.size()));
  if (positives.empty() || negatives.empty()) {
    roc.eer = std::numeric_limits<double>::quiet_NaN();
    return roc;
  }
  // FPR − FNR rises from −1 at (0, 0) to +1 at (1, 1); interpolate its zero.
  for (size_t i = 1; i < t.size(); ++i) {
    const double now = fpr[i] - (1.0 - tpr[i]);
    if (now < 0) continue;
    const double before = fpr[i - 1] - (1.0 - tpr[i - 1]);
    const double s = now > before ? -before / (now - before) : 1.0;
    roc.eer = fpr[i - 1] + s * (fpr[i] - fpr[i - 1]);
    break;
  }
  for (size_t i = 0; i < t.size(); ++i) {
    if (fpr[i] <= 0.01) roc.tpr_at_fpr_1 = std::max(roc.tpr_at_fpr_1, tpr[i]);
    if (fpr[i] <= 0.001) roc.tpr_at_fpr_01 = std::max(roc.tpr_at_fpr_01, tpr[i]);
  }
  return roc;
}

PrincetonCurve princeton_curve(std::span<const double> errors, double max_radius, double step) {
  if (!(step > 0) || !(max_radius >= 0))
    throw InvalidArgument("princeton curve: the step must be positive and the maximum >= 0");
  // Points of the curve: a million is far beyond any plot (the protocol's is 61).
  constexpr double kMaxPoints = 1e6;
  if (!(max_radius / step < kMaxPoints))
    throw InvalidArgument("princeton curve: maximum / step must be below 1000000 points");
  PrincetonCurve curve;
  const auto n = static_cast<Eigen::Index>(std::floor(max_radius / step + 1e-9)) + 1;
  curve.radii.resize(n);
  curve.fraction.resize(n);
  const double count = std::max<double>(1.0, static_cast<double>(errors.size()));
  const auto fraction_within = [&](double r) {
    return static_cast<double>(
               std::count_if(errors.begin(), errors.end(), [r](double e) { return e <= r; })) /
           count;
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    curve.radii[i] = static_cast<double>(i) * step;
    curve.fraction[i] = fraction_within(curve.radii[i]);
  }
  curve.c0 = fraction_within(0.0);
  curve.c005 = fraction_within(0.05);
  curve.c01 = fraction_within(0.1);
  curve.c025 = fraction_within(0.25);
  double sum = 0.0;
  for (const double e : errors) sum += e;
  curve.mean_error = sum / count;
  return curve;
}

std::vector<QueryRecord> evaluate_queries(const Descriptor& descriptor,
                                          const FeatureMatrix& reference_rows,
                                          const FeatureMatrix& target_rows, const Correspondence& c,
                                          const GeodesicSolver& target_solver, size_t first_query,
                                          size_t last_query, const EvaluationOptions& options) {
  const Mesh& target = target_solver.mesh();
  const int n_target = target.n_vertices();
  check_inputs(descriptor, reference_rows, target_rows, c, n_target);
  check_options(options);
  if (first_query > last_query || last_query > c.size())
    throw InvalidArgument("evaluation: queries " + std::to_string(first_query) + " to " +
                          std::to_string(last_query) + " are not a range of the " +
                          std::to_string(c.size()) + " pairs");
  const double sqrt_area = std::sqrt(target.total_area());
  const double min_distance = options.negative_min_distance * sqrt_area;
  const bool symmetric = c.has_symmetry();
  const auto dims = static_cast<size_t>(descriptor.dimensions());
  const auto row = [dims](const FeatureMatrix& m, Eigen::Index i) {
    return std::span<const float>(m.row(i).data(), dims);
  };

  std::vector<QueryRecord> results(last_query - first_query);
  const auto block = static_cast<size_t>(options.block);
  detail::parallel_batches(
      results.size(), block, options.threads, options.progress, [&](size_t b0, size_t b1) {
        const size_t first = first_query + b0, last = first_query + b1;
        // Geodesic fields on the target from y* (and s(y*)) of every query in the block.
        std::vector<Source> sources;
        for (size_t q = first; q < last; ++q) {
          sources.push_back(Source::vertex(c.target[q]));
          if (symmetric) sources.push_back(Source::vertex(c.symmetric[q]));
        }
        std::vector<Eigen::VectorXd> fields(sources.size());
        target_solver.solve_many(
            sources, [&](size_t i, DistanceField&& f) { fields[i] = std::move(f.values); },
            {.threads = 1});
        Eigen::VectorXd distances(n_target);
        for (size_t q = first; q < last; ++q) {
          const size_t f = (q - first) * (symmetric ? 2 : 1);
          const Eigen::VectorXd& from_truth = fields[f];
          for (Eigen::Index y = 0; y < n_target; ++y)
            distances[y] = descriptor.distance(row(reference_rows, static_cast<Eigen::Index>(q)),
                                               row(target_rows, y));
          QueryRecord& r = results[q - first_query];
          const Eigen::Index argmin = argmin_of(distances);
          r.rank = rank_of(distances, c.target[q]);
          r.positive = distances[c.target[q]];
          r.error = from_truth[argmin] / sqrt_area;
          std::vector<int> eligible;
          for (int y = 0; y < n_target; ++y)
            if (from_truth[y] >= min_distance) eligible.push_back(y);
          const std::uint64_t seed = options.seed * 0x100000001b3ULL + 2 * q;
          r.negatives = sample_negatives(eligible, distances, options.negatives_per_query, seed);
          if (!symmetric) continue;
          const Eigen::VectorXd& from_mirror = fields[f + 1];
          r.rank_symmetric = symmetric_rank_of(distances, c.target[q], c.symmetric[q]);
          r.positive_symmetric = std::min(r.positive, distances[c.symmetric[q]]);
          r.error_symmetric = std::min(r.error, from_mirror[argmin] / sqrt_area);
          eligible.clear();
          for (int y = 0; y < n_target; ++y)
            if (from_truth[y] >= min_distance && from_mirror[y] >= min_distance)
              eligible.push_back(y);
          r.negatives_symmetric =
              sample_negatives(eligible, distances, options.negatives_per_query, seed + 1);
        }
      });

  return results;
}

EvaluationResult summarize_queries(std::span<const QueryRecord> records, bool symmetric,
                                   int target_vertices, const EvaluationOptions& options) {
  check_options(options);
  if (records.empty()) throw InvalidArgument("evaluation: no query records to summarize");
  EvaluationResult out;
  out.queries = static_cast<int>(records.size());
  out.target_vertices = target_vertices;
  out.plain = protocols(records, false, options);
  if (symmetric) out.symmetric = protocols(records, true, options);
  return out;
}

EvaluationResult evaluate(const Descriptor& descriptor, const FeatureMatrix& reference_rows,
                          const FeatureMatrix& target_rows, const Correspondence& c,
                          const GeodesicSolver& target_solver, const EvaluationOptions& options) {
  const std::vector<QueryRecord> records = evaluate_queries(descriptor, reference_rows, target_rows,
                                                            c, target_solver, 0, c.size(), options);
  return summarize_queries(records, c.has_symmetry(), target_solver.mesh().n_vertices(), options);
}

EvaluationResult evaluate(const Descriptor& descriptor, const GeodesicSolver& reference_solver,
                          const GeodesicSolver& target_solver, const Correspondence& c,
                          const EvaluationOptions& options) {
  const FeatureMatrix reference_rows =
      descriptor.compute(reference_solver.mesh(), c.reference,
                         {.solver = &reference_solver,
                          .threads = options.threads,
                          .progress = sub_progress(options.progress, 0.0, 0.2)});
  const FeatureMatrix target_rows =
      descriptor.compute(target_solver.mesh(), {},
                         {.solver = &target_solver,
                          .threads = options.threads,
                          .progress = sub_progress(options.progress, 0.2, 0.8)});
  EvaluationOptions rest = options;
  rest.progress = sub_progress(options.progress, 0.8, 1.0);
  return evaluate(descriptor, reference_rows, target_rows, c, target_solver, rest);
}

}  // namespace gics
