// SPDX-License-Identifier: MIT
#include "gics/core/baselines/point_descriptor.h"

#include "descriptor_support.h"
#include "support/parallel_batches.h"

#include "gics/core/signature/descriptors.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <string>

namespace gics {
namespace detail {

std::vector<int> described_vertices(const Mesh& mesh, std::span<const int> vertices) {
  std::vector<int> out;
  if (vertices.empty()) {
    out.resize(static_cast<size_t>(mesh.n_vertices()));
    std::iota(out.begin(), out.end(), 0);
    return out;
  }
  out.assign(vertices.begin(), vertices.end());
  for (const int v : out)
    if (v < 0 || v >= mesh.n_vertices()) {
      std::string message = "descriptor: vertex ";
      message += std::to_string(v);
      message += " out of range (mesh has ";
      message += std::to_string(mesh.n_vertices());
      message += " vertices)";
      throw InvalidArgument(message);
    }
  return out;
}

const GeodesicSolver& descriptor_solver(const Mesh& mesh, const DescriptorComputeOptions& options,
                                        std::unique_ptr<GeodesicSolver>& owned) {
  if (options.solver) {
    if (&options.solver->mesh() != &mesh)
      throw InvalidArgument("descriptor: the geodesic solver is bound to another mesh");
    return *options.solver;
  }
  owned = make_solver(mesh, options.method);
  return *owned;
}

void for_each_field(const GeodesicSolver& solver, const std::vector<int>& vertices,
                    const DescriptorComputeOptions& options, const RowFromField& row_from_field) {
  // Sources per multi-right-hand-side solve, about 0.1 s of work: the wait of a cancel.
  const auto batch = static_cast<size_t>(field_batch(solver));
  parallel_batches(
      vertices.size(), batch, options.threads, options.progress, [&](size_t first, size_t last) {
        std::vector<Source> sources;
        for (size_t k = first; k < last; ++k) sources.push_back(Source::vertex(vertices[k]));
        solver.solve_many(
            sources,
            [&](size_t i, DistanceField&& field) { row_from_field(first + i, field.values); },
            {.threads = 1});
      });
}

double normalized_l1(std::span<const float> a, std::span<const float> b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double x = a[i], y = b[i], denominator = std::abs(x + y);
    if (denominator > 0) sum += std::abs(x - y) / denominator;
  }
  return sum;
}

}  // namespace detail

std::unique_ptr<Descriptor> make_descriptor(std::string_view name) {
  if (name == "wks") return make_wks();
  if (name == "hks") return make_hks();
  if (name == "hog") return make_hog();
  if (name == "tevs") return make_tevs();
  if (name == "gics") return make_gics();
  if (name.starts_with("gics:x")) {
    // gics:xP, and gics:xPr[C]: the cone model below C mean edges (kDefaultConeRadius).
    std::string_view p = name.substr(6), cone;
    const std::size_t r = p.find('r');
    bool valid = true;
    if (r != std::string_view::npos) {
      cone = p.substr(r + 1);
      p = p.substr(0, r);
    }
    SignatureOptions options;
    const auto number = [&](std::string_view text, double& value) {
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (ec != std::errc() || ptr != text.data() + text.size() || !(value > 0)) valid = false;
    };
    double exponent = 1.0;
    if (!p.empty()) number(p, exponent);
    if (r != std::string_view::npos) {
      options.cone_radius = kDefaultConeRadius;
      if (!cone.empty()) number(cone, options.cone_radius);
    }
    if (valid && std::isfinite(exponent) && std::isfinite(options.cone_radius)) {
      options.sampling = Sampling::power(exponent);
      return make_gics(options);
    }
  }
  std::string message = "unknown descriptor '";
  message += name;
  message +=
      "' (expected wks, hks, hog, tevs, gics, gics:x, gics:x2, gics:x4, gics:xP, gics:x4r or "
      "gics:xPrC)";
  throw InvalidArgument(message);
}

}  // namespace gics
