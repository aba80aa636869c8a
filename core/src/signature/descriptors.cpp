// SPDX-License-Identifier: MIT
#include "gics/core/signature/descriptors.h"

#include "gics/core/support/error.h"
#include "support/parallel_batches.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace gics {

Signature Descriptors::signature(Eigen::Index k) const {
  Signature s;
  s.dmax = dmax[k];
  s.radii = options.normalized ? unit_radii : Eigen::VectorXd(unit_radii * dmax[k]);
  s.lengths = lengths.row(k).transpose().cast<double>();
  return s;
}

int field_batch(const GeodesicSolver& solver) {
  double seconds_per_vertex = 20e-6;  // exact
  switch (solver.method()) {
    case Method::heat:
      seconds_per_vertex = 0.05e-6;  // in a batch: 2.2 ms a field at 44k
      break;
    case Method::fmm:
      seconds_per_vertex = 2e-6;
      break;
    case Method::dijkstra:
      seconds_per_vertex = 0.5e-6;
      break;
    case Method::exact:
      break;
  }
  const double per_field = seconds_per_vertex * std::max(1, solver.mesh().n_vertices());
  return static_cast<int>(std::clamp(std::floor(0.1 / per_field), 1.0, 32.0));
}

Descriptors compute_descriptors(const GeodesicSolver& solver, std::span<const int> vertices,
                                const DescriptorOptions& options) {
  const Mesh& mesh = solver.mesh();
  Descriptors out;
  if (vertices.empty()) {
    out.vertices.resize(static_cast<size_t>(mesh.n_vertices()));
    std::iota(out.vertices.begin(), out.vertices.end(), 0);
  } else {
    out.vertices.assign(vertices.begin(), vertices.end());
    std::sort(out.vertices.begin(), out.vertices.end());
    out.vertices.erase(std::unique(out.vertices.begin(), out.vertices.end()), out.vertices.end());
    for (const int v : out.vertices)
      if (v < 0 || v >= mesh.n_vertices())
        throw InvalidArgument("vertex " + std::to_string(v) + " out of range (mesh has " +
                              std::to_string(mesh.n_vertices()) + " vertices)");
  }
  SignatureOptions sig = options.signature;
  sig.components = false;
  out.options = sig;
  out.method = solver.method();
  out.mesh_checksum = mesh.checksum();
  out.unit_radii = signature_radii(1.0, sig);
  const auto rows = static_cast<Eigen::Index>(out.vertices.size());
  out.lengths.resize(rows, sig.samples);
  out.dmax.resize(rows);
  const Eigen::VectorXd cone_angles =
      sig.cone_radius > 0.0 ? vertex_angle_sums(mesh) : Eigen::VectorXd();

  detail::parallel_batches(
      out.vertices.size(),
      static_cast<size_t>(options.batch > 0 ? options.batch : field_batch(solver)), options.threads,
      options.progress, [&](size_t first, size_t last) {
        std::vector<Source> sources;
        sources.reserve(last - first);
        for (size_t k = first; k < last; ++k) sources.push_back(Source::vertex(out.vertices[k]));
        // One worker per batch: the solver runs it on this thread.
        solver.solve_many(sources,
                          [&](size_t i, DistanceField&& field) {
                            const auto row = static_cast<Eigen::Index>(first + i);
                            const double cone =
                                sig.cone_radius > 0.0 ? cone_angles[out.vertices[first + i]] : 0.0;
                            const Signature s = gics::signature(mesh, field.values, sig, cone);
                            out.lengths.row(row) = s.lengths.transpose().cast<float>();
                            out.dmax[row] = s.dmax;
                          },
                          {.threads = 1});
      });
  return out;
}

Eigen::VectorXd distance_map(const Signature& source, const Descriptors& target) {
  if (source.lengths.size() != target.unit_radii.size())
    throw InvalidArgument(
        "distance map: the source signature has " + std::to_string(source.lengths.size()) +
        " samples, the target descriptors " + std::to_string(target.unit_radii.size()));
  // Compare at the precision of the descriptors: radii as unit_radii · d_max and float32
  // lengths, so that a vertex's own descriptor row is at distance exactly 0.
  Signature src;
  src.dmax = source.dmax;
  src.radii = target.options.normalized ? target.unit_radii
                                        : Eigen::VectorXd(target.unit_radii * source.dmax);
  src.lengths = source.lengths.cast<float>().cast<double>();
  const auto rows = static_cast<Eigen::Index>(target.vertices.size());
  Eigen::VectorXd d(rows);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, rows, 256), [&](const auto& range) {
    for (Eigen::Index k = range.begin(); k != range.end(); ++k)
      d[k] = signature_distance(src, target.signature(k));
  });
  return d;
}

std::vector<int> parse_vertex_list(std::string_view list, int n_vertices) {
  // Items are kept as ranges and merged, so repeated ranges cost nothing: the result has at
  // most n_vertices ids, however long the list.
  std::vector<std::pair<int, int>> ranges;
  const auto parse = [&](std::string_view item, std::string_view whole) {
    int value = 0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (ec != std::errc() || ptr != item.data() + item.size() || item.empty())
      throw InvalidArgument("vertex list: '" + std::string(whole) +
                            "' is not an id or a range a-b");
    if (value < 0 || value >= n_vertices)
      throw InvalidArgument("vertex list: vertex " + std::to_string(value) +
                            " out of range (mesh has " + std::to_string(n_vertices) + " vertices)");
    return value;
  };
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string_view::npos) end = list.size();
    const std::string_view item = list.substr(start, end - start);
    const size_t dash = item.find('-');
    if (dash == std::string_view::npos) {
      const int v = parse(item, item);
      ranges.emplace_back(v, v);
    } else {
      const int a = parse(item.substr(0, dash), item), b = parse(item.substr(dash + 1), item);
      if (b < a)
        throw InvalidArgument("vertex list: range '" + std::string(item) + "' is descending");
      ranges.emplace_back(a, b);
    }
    start = end + 1;
  }
  std::sort(ranges.begin(), ranges.end());
  std::vector<int> ids;
  int next = 0;  // the smallest id not yet taken
  for (const auto& [a, b] : ranges) {
    for (int v = std::max(a, next); v <= b; ++v) ids.push_back(v);
    next = std::max(next, b + 1);
  }
  return ids;
}

Descriptors merge_descriptors(std::span<const Descriptors* const> parts) {
  if (parts.empty()) throw InvalidArgument("merge_descriptors: no parts given");
  const Descriptors& first = *parts.front();
  struct Row {
    int vertex;
    std::size_t part;
    Eigen::Index row;
  };
  std::vector<Row> rows;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const Descriptors& d = *parts[p];
    const std::string which = "merge_descriptors: part " + std::to_string(p);
    if (d.mesh_checksum != first.mesh_checksum)
      throw InvalidArgument(which + " describes another mesh (checksum " + d.mesh_checksum +
                            ", part 0 has " + first.mesh_checksum + ")");
    if (d.method != first.method)
      throw InvalidArgument(which + " was computed with " + std::string(to_string(d.method)) +
                            ", part 0 with " + std::string(to_string(first.method)));
    if (!same_signature_options(d.options, first.options) || d.unit_radii != first.unit_radii ||
        d.lengths.cols() != first.lengths.cols())
      throw InvalidArgument(which + " has other signature options than part 0");
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(d.vertices.size()); ++k)
      rows.push_back({d.vertices[static_cast<std::size_t>(k)], p, k});
  }
  std::sort(rows.begin(), rows.end(),
            [](const Row& a, const Row& b) { return a.vertex < b.vertex; });
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].vertex == rows[i - 1].vertex)
      throw InvalidArgument("merge_descriptors: vertex " + std::to_string(rows[i].vertex) +
                            " is in parts " + std::to_string(rows[i - 1].part) + " and " +
                            std::to_string(rows[i].part));
  Descriptors out;
  out.options = first.options;
  out.method = first.method;
  out.mesh_checksum = first.mesh_checksum;
  out.unit_radii = first.unit_radii;
  const auto n = static_cast<Eigen::Index>(rows.size());
  out.lengths.resize(n, first.lengths.cols());
  out.dmax.resize(n);
  out.vertices.reserve(rows.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const Row& r = rows[static_cast<std::size_t>(i)];
    out.vertices.push_back(r.vertex);
    out.lengths.row(i) = parts[r.part]->lengths.row(r.row);
    out.dmax[i] = parts[r.part]->dmax[r.row];
  }
  return out;
}

}  // namespace gics
