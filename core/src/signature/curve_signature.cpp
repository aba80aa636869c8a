// SPDX-License-Identifier: MIT
#include "gics/core/signature/curve_signature.h"

#include "gics/core/support/error.h"
#include "support/parallel_batches.h"

#include <algorithm>
#include <numeric>
#include <string>

namespace gics {

std::vector<Signature> curve_signatures(const GeodesicSolver& solver,
                                        std::span<const SurfacePolyline> curves,
                                        const SignatureOptions& options, const Progress& progress) {
  std::vector<Source> sources;
  sources.reserve(curves.size());
  for (std::size_t i = 0; i < curves.size(); ++i) {
    sources.push_back(Source::polyline(curves[i]));
    try {
      validate(sources.back(), solver.mesh());
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("curve " + std::to_string(i) + ": " + e.what());
    }
  }
  signature_radii(1.0, options);  // reject bad options before solving anything
  std::vector<Signature> out(curves.size());
  solver.solve_many(sources,
                    [&](std::size_t i, DistanceField&& field) {
                      out[i] = source_signature(solver.mesh(), field.values, sources[i], options);
                    },
                    {.progress = progress});
  return out;
}

Eigen::MatrixXd signature_distance_matrix(std::span<const Signature> a,
                                          std::span<const Signature> b, const Progress& progress,
                                          int threads) {
  Eigen::MatrixXd d(a.size(), b.size());
  // Rows in blocks of about 2^16 pairs (a pair is 1-2 µs at n = 100: ~0.1 s a block), so
  // that a cancel takes effect at once whatever the sizes.
  const std::size_t rows_per_block =
      std::max<std::size_t>(1, (std::size_t{1} << 16) / std::max<std::size_t>(1, b.size()));
  detail::parallel_batches(a.size(), rows_per_block, threads, progress,
                           [&](std::size_t first, std::size_t last) {
                             for (std::size_t i = first; i < last; ++i)
                               for (std::size_t j = 0; j < b.size(); ++j)
                                 d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
                                     signature_distance(a[i], b[j]);
                           });
  return d;
}

std::vector<std::vector<int>> rank_rows(const Eigen::MatrixXd& distances) {
  std::vector<std::vector<int>> ranks(distances.rows());
  for (Eigen::Index i = 0; i < distances.rows(); ++i) {
    auto& r = ranks[i];
    r.resize(distances.cols());
    std::iota(r.begin(), r.end(), 0);
    std::stable_sort(r.begin(), r.end(),
                     [&](int x, int y) { return distances(i, x) < distances(i, y); });
  }
  return ranks;
}

}  // namespace gics
