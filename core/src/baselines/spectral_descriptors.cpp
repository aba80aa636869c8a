// SPDX-License-Identifier: MIT
// WKS (Aubry, Schlickewei, Cremers 2011) and scaled HKS (Sun, Ovsjanikov, Guibas 2009) on the
// Laplace–Beltrami eigenpairs of the unit-area mesh (spectrum.h), METHOD.md "Baselines".
#include "descriptor_support.h"

#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/baselines/spectrum.h"
#include "gics/core/support/error.h"

#include <cmath>
#include <numbers>
#include <string>

namespace gics {
namespace {

/// n values evenly spaced from a to b (both included); n ≥ 2.
Eigen::VectorXd linspace(int n, double a, double b) {
  Eigen::VectorXd out(n);
  for (int j = 0; j < n; ++j) out[j] = a + (b - a) * j / (n - 1);
  return out;
}

/// The eigenpairs a spectral descriptor is built from: the eigensolver reports [0, 0.8] of
/// the progress and stops at once on a cancel (it is nearly all the work).
Spectrum checked_spectrum(const Mesh& mesh, int eigenpairs, const DescriptorComputeOptions& o) {
  SpectrumOptions options;
  options.count = eigenpairs;
  if (o.progress) options.progress = [&o](double f) { return o.progress(0.8 * f); };
  Spectrum s = laplacian_spectrum(mesh, options);
  if (o.progress && !o.progress(0.8)) throw Cancelled();
  return s;
}

/// Rows Σ_k φ_k(v)² · weights(k, j) for the described vertices, weights K×N.
FeatureMatrix squared_eigenvector_rows(const Spectrum& s, const std::vector<int>& vertices,
                                       const Eigen::MatrixXd& weights,
                                       const DescriptorComputeOptions& o) {
  Eigen::MatrixXd phi2(static_cast<Eigen::Index>(vertices.size()), s.eigenvectors.cols());
  for (size_t i = 0; i < vertices.size(); ++i)
    phi2.row(static_cast<Eigen::Index>(i)) = s.eigenvectors.row(vertices[i]).array().square();
  FeatureMatrix out = (phi2 * weights).cast<float>();
  if (o.progress && !o.progress(1.0)) throw Cancelled();
  return out;
}

class Wks final : public Descriptor {
 public:
  explicit Wks(WksOptions options) : options_(options) {
    if (options_.eigenpairs < 2 || options_.energies < 2 || !(options_.variance > 0))
      throw InvalidArgument("wks: needs at least 2 eigenpairs, 2 energies and a positive variance");
  }
  std::string name() const override { return "wks"; }
  int dimensions() const override { return options_.energies; }

  FeatureMatrix compute(const Mesh& mesh, std::span<const int> vertices,
                        const DescriptorComputeOptions& o) const override {
    const std::vector<int> rows = detail::described_vertices(mesh, vertices);
    const Spectrum s = checked_spectrum(mesh, options_.eigenpairs, o);
    const Eigen::Index first = first_nonzero_eigenvalue(s);
    const Eigen::Index K = s.eigenvalues.size();
    const Eigen::VectorXd log_lambda = s.eigenvalues.array().log();
    const Eigen::VectorXd e =
        linspace(options_.energies, log_lambda[first], log_lambda[K - 1] / 1.02);
    const double sigma = options_.variance * std::abs(e[1] - e[0]);
    if (!(sigma > 0)) throw InvalidArgument("wks: the spectrum spans no energy range");
    Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(K, options_.energies);
    for (int j = 0; j < options_.energies; ++j) {
      for (Eigen::Index k = first; k < K; ++k) {
        const double x = e[j] - log_lambda[k];
        weights(k, j) = std::exp(-x * x / (2.0 * sigma * sigma));
      }
      weights.col(j) /= weights.col(j).sum();
    }
    return squared_eigenvector_rows(s, rows, weights, o);
  }

  double distance(std::span<const float> a, std::span<const float> b) const override {
    return detail::normalized_l1(a, b);
  }

 private:
  WksOptions options_;
};

class Hks final : public Descriptor {
 public:
  explicit Hks(HksOptions options) : options_(options) {
    if (options_.eigenpairs < 2 || options_.times < 2)
      throw InvalidArgument("hks: needs at least 2 eigenpairs and 2 times");
  }
  std::string name() const override { return "hks"; }
  int dimensions() const override { return options_.times; }

  FeatureMatrix compute(const Mesh& mesh, std::span<const int> vertices,
                        const DescriptorComputeOptions& o) const override {
    const std::vector<int> rows = detail::described_vertices(mesh, vertices);
    const Spectrum s = checked_spectrum(mesh, options_.eigenpairs, o);
    const Eigen::Index first = first_nonzero_eigenvalue(s);
    const Eigen::Index K = s.eigenvalues.size();
    const double c = 4.0 * std::numbers::ln10;
    const Eigen::VectorXd log_t = linspace(options_.times, std::log(c / s.eigenvalues[K - 1]),
                                           std::log(c / s.eigenvalues[first]));
    Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(K, options_.times);
    for (int j = 0; j < options_.times; ++j) {
      const double t = std::exp(log_t[j]);
      double trace = 0.0;  // heat trace over all K eigenpairs, the zero ones included
      for (Eigen::Index k = 0; k < K; ++k) {
        const double h = std::exp(-s.eigenvalues[k] * t);
        trace += h;
        if (k >= first) weights(k, j) = h;
      }
      weights.col(j) /= trace;
    }
    return squared_eigenvector_rows(s, rows, weights, o);
  }

  double distance(std::span<const float> a, std::span<const float> b) const override {
    double sum = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
      const double d = static_cast<double>(a[i]) - static_cast<double>(b[i]);
      sum += d * d;
    }
    return std::sqrt(sum);
  }

 private:
  HksOptions options_;
};

}  // namespace

std::unique_ptr<Descriptor> make_wks(WksOptions options) {
  return std::make_unique<Wks>(options);
}
std::unique_ptr<Descriptor> make_hks(HksOptions options) {
  return std::make_unique<Hks>(options);
}

}  // namespace gics
