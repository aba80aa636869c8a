// SPDX-License-Identifier: MIT
// Point descriptors built on geodesic distance fields: HOG, Tevs et al. 2011 and the GICS
// adapter (METHOD.md "Baselines"). Fields come from any GeodesicSolver, streamed per batch.
#include "descriptor_support.h"

#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/signature/isocontour.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace gics {
namespace {

class Hog final : public Descriptor {
 public:
  explicit Hog(HogOptions options) : options_(options) {
    if (options_.bins < 1 || options_.bins > SignatureOptions::kMaxSamples)
      throw InvalidArgument("hog: needs 1 to " + std::to_string(SignatureOptions::kMaxSamples) +
                            " bins");
  }
  std::string name() const override { return "hog"; }
  int dimensions() const override { return options_.bins; }

  FeatureMatrix compute(const Mesh& mesh, std::span<const int> vertices,
                        const DescriptorComputeOptions& o) const override {
    const std::vector<int> rows = detail::described_vertices(mesh, vertices);
    std::unique_ptr<GeodesicSolver> owned;
    const GeodesicSolver& solver = detail::descriptor_solver(mesh, o, owned);
    FeatureMatrix out(static_cast<Eigen::Index>(rows.size()), options_.bins);
    const Eigen::VectorXd& area = mesh.vertex_areas();
    detail::for_each_field(solver, rows, o, [&](size_t row, const Eigen::VectorXd& d) {
      double dmax = 0.0;
      for (Eigen::Index v = 0; v < d.size(); ++v)
        if (std::isfinite(d[v])) dmax = std::max(dmax, d[v]);
      Eigen::VectorXd h = Eigen::VectorXd::Zero(options_.bins);
      for (Eigen::Index v = 0; v < d.size(); ++v) {
        if (!std::isfinite(d[v])) continue;
        const double x = dmax > 0 ? d[v] / dmax * options_.bins : 0.0;
        const auto bin = std::clamp(static_cast<Eigen::Index>(x), Eigen::Index{0},
                                    Eigen::Index{options_.bins - 1});
        h[bin] += area[v];
      }
      const double total = h.sum();
      if (total > 0) h /= total;
      out.row(static_cast<Eigen::Index>(row)) = h.transpose().cast<float>();
    });
    return out;
  }

  double distance(std::span<const float> a, std::span<const float> b) const override {
    double sum = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
      const double x = a[i], y = b[i];
      if (x + y > 0) sum += (x - y) * (x - y) / (x + y);
    }
    return 0.5 * sum;
  }

 private:
  HogOptions options_;
};

class Tevs final : public Descriptor {
 public:
  explicit Tevs(TevsOptions options) : options_(options) {
    if (options_.radii < 1 || !(options_.radius_fraction > 0) || !(options_.radius >= 0) ||
        !std::isfinite(options_.radius))
      throw InvalidArgument("tevs: needs at least 1 radius, a positive radius fraction and R >= 0");
    // Like GICS's n: a row per vertex of `radii` floats, bounded before any allocation.
    if (options_.radii > SignatureOptions::kMaxSamples)
      throw InvalidArgument("tevs: at most " + std::to_string(SignatureOptions::kMaxSamples) +
                            " radii");
  }
  std::string name() const override { return "tevs"; }
  int dimensions() const override { return options_.radii; }

  FeatureMatrix compute(const Mesh& mesh, std::span<const int> vertices,
                        const DescriptorComputeOptions& o) const override {
    const std::vector<int> rows = detail::described_vertices(mesh, vertices);
    std::unique_ptr<GeodesicSolver> owned;
    const GeodesicSolver& solver = detail::descriptor_solver(mesh, o, owned);
    const double R = options_.radius > 0
                         ? options_.radius
                         : options_.radius_fraction * mesh.bounding_box().extent().maxCoeff();
    std::vector<double> radii(static_cast<size_t>(options_.radii));
    for (int j = 1; j <= options_.radii; ++j)
      radii[static_cast<size_t>(j - 1)] = j * R / options_.radii;
    FeatureMatrix out(static_cast<Eigen::Index>(rows.size()), options_.radii);
    detail::for_each_field(solver, rows, o, [&](size_t row, const Eigen::VectorXd& d) {
      const LevelSetMeasures m = level_set_measures(mesh, d, radii, false);
      out.row(static_cast<Eigen::Index>(row)) = m.lengths.transpose().cast<float>();
    });
    return out;
  }

  double distance(std::span<const float> a, std::span<const float> b) const override {
    return detail::normalized_l1(a, b);
  }

 private:
  TevsOptions options_;
};

class Gics final : public Descriptor {
 public:
  explicit Gics(SignatureOptions options)
      : options_(std::move(options)), unit_radii_(signature_radii(1.0, options_)) {
    options_.components = false;
  }
  std::string name() const override {
    std::string name = "gics:" + options_.sampling.name;
    if (options_.cone_radius > 0.0) {
      char cone[32];
      std::snprintf(cone, sizeof cone, "r%g", options_.cone_radius);
      name += cone;
    }
    return name;
  }
  int dimensions() const override { return options_.samples + 1; }

  FeatureMatrix compute(const Mesh& mesh, std::span<const int> vertices,
                        const DescriptorComputeOptions& o) const override {
    const std::vector<int> rows = detail::described_vertices(mesh, vertices);
    std::unique_ptr<GeodesicSolver> owned;
    const GeodesicSolver& solver = detail::descriptor_solver(mesh, o, owned);
    const Descriptors d = compute_descriptors(
        solver, rows,
        {.signature = options_, .threads = o.threads, .batch = 0, .progress = o.progress});
    // compute_descriptors() sorts and deduplicates; put the rows back in the asked order.
    FeatureMatrix out(static_cast<Eigen::Index>(rows.size()), dimensions());
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto k =
          std::lower_bound(d.vertices.begin(), d.vertices.end(), rows[i]) - d.vertices.begin();
      const auto r = static_cast<Eigen::Index>(i);
      out.row(r).head(options_.samples) = d.lengths.row(k);
      out(r, options_.samples) = static_cast<float>(d.dmax[k]);
    }
    return out;
  }

  double distance(std::span<const float> a, std::span<const float> b) const override {
    return signature_distance(row_signature(a), row_signature(b));
  }

 private:
  Signature row_signature(std::span<const float> row) const {
    Signature s;
    s.dmax = row[static_cast<size_t>(options_.samples)];
    s.radii = options_.normalized ? unit_radii_ : Eigen::VectorXd(unit_radii_ * s.dmax);
    s.lengths.resize(options_.samples);
    for (int i = 0; i < options_.samples; ++i) s.lengths[i] = row[static_cast<size_t>(i)];
    return s;
  }

  SignatureOptions options_;
  Eigen::VectorXd unit_radii_;
};

}  // namespace

std::unique_ptr<Descriptor> make_hog(HogOptions options) {
  return std::make_unique<Hog>(options);
}
std::unique_ptr<Descriptor> make_tevs(TevsOptions options) {
  return std::make_unique<Tevs>(options);
}
std::unique_ptr<Descriptor> make_gics(SignatureOptions options) {
  return std::make_unique<Gics>(std::move(options));
}

}  // namespace gics
