// SPDX-License-Identifier: MIT
#include "gics/core/applications/soft_map.h"

#include "support/parallel_batches.h"

#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/geodesic/cholesky.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/geodesic/intrinsic_delaunay.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/support/error.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>

namespace gics {

struct HeatKernel::Impl {
  Eigen::VectorXd mass;
  double t = 0.0;
  std::optional<SparseCholesky> factor;  // M + tL

  /// (M + tL)⁻¹ X, 64 columns per block of triangular solves.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& X) const {
    const auto& perm = factor->permutation();
    const int n = factor->size();
    const int k = static_cast<int>(X.cols());
    RowMajorBlock Y(n, k);
    for (int i = 0; i < n; ++i) Y.row(i) = X.row(perm[static_cast<std::size_t>(i)]);
    for (int c = 0; c < k; c += 64) factor->solve_permuted(Y.data() + c, std::min(64, k - c), k);
    Eigen::MatrixXd out(n, k);
    for (int i = 0; i < n; ++i) out.row(perm[static_cast<std::size_t>(i)]) = Y.row(i);
    return out;
  }
};

HeatKernel::HeatKernel(const Mesh& mesh, double t_factor) : impl_(std::make_unique<Impl>()) {
  if (!(t_factor > 0.0) || !std::isfinite(t_factor))
    throw InvalidArgument("heat kernel: t_factor must be positive, got " +
                          std::to_string(t_factor));
  const EdgeLengthMesh intrinsic = intrinsic_delaunay(mesh).triangles;
  const Eigen::SparseMatrix<double> L = cotan_laplacian(intrinsic);
  impl_->mass = lumped_mass(intrinsic);
  const double h = mesh.mean_edge_length();
  impl_->t = t_factor * h * h;
  Eigen::SparseMatrix<double> A = impl_->t * L;
  for (int i = 0; i < A.rows(); ++i)
    A.coeffRef(i, i) += impl_->mass[i] > 0.0 ? impl_->mass[i] : 1.0;  // unreferenced: identity
  impl_->factor.emplace(A);
}

HeatKernel::~HeatKernel() = default;
HeatKernel::HeatKernel(HeatKernel&&) noexcept = default;

int HeatKernel::size() const {
  return impl_->factor->size();
}
double HeatKernel::time() const {
  return impl_->t;
}
const Eigen::VectorXd& HeatKernel::mass() const {
  return impl_->mass;
}

Eigen::MatrixXd HeatKernel::apply(const Eigen::MatrixXd& X) const {
  return impl_->solve(impl_->mass.asDiagonal() * X);
}

Eigen::MatrixXd HeatKernel::apply_transpose(const Eigen::MatrixXd& X) const {
  return impl_->mass.asDiagonal() * impl_->solve(X);
}

std::string_view to_string(Compatibility c) {
  return c == Compatibility::gics ? "gics" : "wks";
}

Compatibility parse_compatibility(std::string_view name) {
  if (name == "gics") return Compatibility::gics;
  if (name == "wks") return Compatibility::wks;
  throw InvalidArgument("unknown compatibility '" + std::string(name) + "' (gics or wks)");
}

namespace {

/// Runs body(row) for every row in parallel (threads = 0: TBB's default).
template <class Body>
void parallel_rows(Eigen::Index rows, int threads, const Body& body) {
  std::optional<tbb::global_control> limit;
  if (threads > 0)
    limit.emplace(tbb::global_control::max_allowed_parallelism,
                  static_cast<std::size_t>(detail::worker_count(threads)));
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, rows, 16), [&](const auto& range) {
    for (Eigen::Index i = range.begin(); i < range.end(); ++i) body(i);
  });
}

Eigen::MatrixXd gics_compatibility(const Mesh& a, const Mesh& b, const CompatibilityOptions& o) {
  const auto half = [&](double offset) -> Progress {
    if (!o.progress) return {};
    return [&, offset](double f) { return o.progress(offset + 0.45 * f); };
  };
  DescriptorOptions d{.signature = o.signature, .threads = o.threads};
  d.signature.components = false;
  d.progress = half(0.0);
  const Descriptors da = compute_descriptors(*make_solver(a, o.method), {}, d);
  d.progress = half(0.45);
  const Descriptors db = compute_descriptors(*make_solver(b, o.method), {}, d);
  std::vector<Signature> sb;
  for (Eigen::Index j = 0; j < db.lengths.rows(); ++j) sb.push_back(db.signature(j));
  Eigen::MatrixXd C(a.n_vertices(), b.n_vertices());
  parallel_rows(C.rows(), o.threads, [&](Eigen::Index i) {
    const Signature si = da.signature(i);
    for (Eigen::Index j = 0; j < C.cols(); ++j) C(i, j) = signature_distance(si, sb[j]);
  });
  if (o.progress && !o.progress(1.0)) throw Cancelled();
  return C;
}

Eigen::MatrixXd wks_compatibility(const Mesh& a, const Mesh& b, const CompatibilityOptions& o) {
  const auto wks = make_wks();
  const FeatureMatrix fa = wks->compute(a, {}, {.threads = o.threads});
  if (o.progress && !o.progress(0.45)) throw Cancelled();
  const FeatureMatrix fb = wks->compute(b, {}, {.threads = o.threads});
  if (o.progress && !o.progress(0.9)) throw Cancelled();
  Eigen::MatrixXd C(fa.rows(), fb.rows());
  const auto row = [](const FeatureMatrix& f, Eigen::Index i) {
    return std::span<const float>(f.data() + i * f.cols(), static_cast<std::size_t>(f.cols()));
  };
  parallel_rows(C.rows(), o.threads, [&](Eigen::Index i) {
    for (Eigen::Index j = 0; j < C.cols(); ++j) C(i, j) = wks->distance(row(fa, i), row(fb, j));
  });
  return C;
}

void check_size(const Mesh& m, const char* which, int limit) {
  if (m.n_vertices() > limit)
    throw InvalidArgument(std::string("soft map: the ") + which + " shape has " +
                          std::to_string(m.n_vertices()) + " vertices, more than the limit of " +
                          std::to_string(limit) +
                          " (the map is dense); decimate it to 1-2k vertices first, e.g. 'gics "
                          "decimate MESH --vertices 1500 --out SMALL.off'");
}

/// Mean over landmarks of |d_a(x, a_k) − d_b(y, b_k)|, #Va×#Vb.
Eigen::MatrixXd landmark_cost(const Mesh& a, const Mesh& b, const std::vector<Landmark>& marks) {
  std::vector<Source> sa, sb;
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const Landmark& l = marks[k];
    if (l.source < 0 || l.source >= a.n_vertices() || l.target < 0 || l.target >= b.n_vertices())
      throw InvalidArgument("soft map: landmark " + std::to_string(k) + " (" +
                            std::to_string(l.source) + ", " + std::to_string(l.target) +
                            ") out of range (" + std::to_string(a.n_vertices()) + " and " +
                            std::to_string(b.n_vertices()) + " vertices)");
    sa.push_back(Source::vertex(l.source));
    sb.push_back(Source::vertex(l.target));
  }
  const auto da = HeatSolver(a).solve_many(sa), db = HeatSolver(b).solve_many(sb);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(a.n_vertices(), b.n_vertices());
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const Eigen::VectorXd fa = da[k].values.array().isFinite().select(da[k].values, 0.0);
    const Eigen::VectorXd fb = db[k].values.array().isFinite().select(db[k].values, 0.0);
    C += (fa.replicate(1, C.cols()) - fb.transpose().replicate(C.rows(), 1)).cwiseAbs();
  }
  return C / static_cast<double>(marks.size());
}

}  // namespace

Eigen::MatrixXd compatibility_matrix(const Mesh& a, const Mesh& b,
                                     const CompatibilityOptions& options) {
  return options.kind == Compatibility::gics ? gics_compatibility(a, b, options)
                                             : wks_compatibility(a, b, options);
}

void check_soft_map_size(const Mesh& a, const Mesh& b, int max_vertices) {
  check_size(a, "source", max_vertices);
  check_size(b, "target", max_vertices);
}

SoftMap soft_map(const Mesh& a, const Mesh& b, const Eigen::MatrixXd& compatibility,
                 const SoftMapOptions& o) {
  check_soft_map_size(a, b, o.max_vertices);
  if (compatibility.rows() != a.n_vertices() || compatibility.cols() != b.n_vertices())
    throw InvalidArgument("soft map: compatibility is " + std::to_string(compatibility.rows()) +
                          "x" + std::to_string(compatibility.cols()) + ", expected " +
                          std::to_string(a.n_vertices()) + "x" + std::to_string(b.n_vertices()));
  if (!compatibility.allFinite() || compatibility.minCoeff() < 0.0)
    throw InvalidArgument("soft map: compatibility must be finite and non-negative");
  if (!(o.gamma > 0.0) || !(o.tolerance > 0.0) || o.max_iterations < 1 ||
      !(o.landmark_weight >= 0.0))
    throw InvalidArgument("soft map: gamma and tolerance must be > 0, max_iterations >= 1");
  const double mean = compatibility.mean();
  Eigen::MatrixXd cost = mean > 0.0 ? Eigen::MatrixXd(compatibility / mean) : compatibility;
  if (!o.landmarks.empty() && o.landmark_weight > 0.0) {
    const Eigen::MatrixXd lc = landmark_cost(a, b, o.landmarks);
    const double lm = lc.mean();
    if (lm > 0.0) cost += (o.landmark_weight / lm) * lc;
  }
  // Shift by the minimum: a constant factor of G, absorbed by the scalings u, v.
  const Eigen::MatrixXd G = (-(cost.array() - cost.minCoeff()) / o.gamma).exp().matrix();
  cost.resize(0, 0);

  const HeatKernel Ha(a, o.t_factor), Hb(b, o.t_factor);
  SoftMap out;
  out.source_mass = Ha.mass() / Ha.mass().sum();
  out.target_mass = Hb.mass() / Hb.mass().sum();
  const auto& mu_a = out.source_mass;
  const auto& mu_b = out.target_mass;
  constexpr double tiny = 1e-300;
  // K v = Ha G Hbᵀ v and Kᵀ u = Hb Gᵀ Haᵀ u, applied without forming K.
  const auto K = [&](const Eigen::VectorXd& v) {
    return Ha.apply(G * Hb.apply_transpose(v)).col(0).cwiseMax(tiny).eval();
  };
  const auto Kt = [&](const Eigen::VectorXd& u) {
    return Hb.apply(G.transpose() * Ha.apply_transpose(u)).col(0).cwiseMax(tiny).eval();
  };
  Eigen::VectorXd u = Eigen::VectorXd::Ones(a.n_vertices());
  Eigen::VectorXd v = Eigen::VectorXd::Ones(b.n_vertices());
  u = mu_a.cwiseQuotient(K(v));
  for (out.iterations = 1; out.iterations <= o.max_iterations; ++out.iterations) {
    const Eigen::VectorXd ktu = Kt(u);
    out.marginal_error = (v.cwiseProduct(ktu) - mu_b).lpNorm<1>();
    if (out.marginal_error <= o.tolerance) break;
    v = mu_b.cwiseQuotient(ktu);
    u = mu_a.cwiseQuotient(K(v));
    if (o.progress && !o.progress(static_cast<double>(out.iterations) / o.max_iterations))
      throw Cancelled();
  }
  out.iterations = std::min(out.iterations, o.max_iterations);
  // π = diag(u) Ha G Hbᵀ diag(v); K = Ha (G Hbᵀ) = Ha (Hb Gᵀ)ᵀ, then rows divided by μ_a.
  const Eigen::MatrixXd GHbt = Hb.apply(G.transpose()).transpose();
  out.probabilities = Ha.apply(GHbt).cwiseMax(0.0);
  out.probabilities = u.asDiagonal() * out.probabilities * v.asDiagonal();
  out.marginal_error = (out.probabilities.colwise().sum().transpose() - mu_b).lpNorm<1>();
  for (Eigen::Index i = 0; i < out.probabilities.rows(); ++i) {
    const double s = out.probabilities.row(i).sum();
    if (s > 0.0) out.probabilities.row(i) /= s;
  }
  return out;
}

}  // namespace gics
