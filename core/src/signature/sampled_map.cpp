// SPDX-License-Identifier: MIT
#include "gics/core/signature/sampled_map.h"

#include "gics/core/signature/descriptor_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>
#include <queue>
#include <string>
#include <utility>

namespace gics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The edge graph in compressed rows: the neighbours of v are to[first[v] .. first[v+1]).
struct Graph {
  std::vector<int> first, to;
  std::vector<double> length;
};

Graph edge_graph(const Mesh& mesh) {
  Graph g;
  const int n = mesh.n_vertices();
  g.first.assign(static_cast<size_t>(n) + 1, 0);
  for (Eigen::Index e = 0; e < mesh.E().rows(); ++e) {
    ++g.first[static_cast<size_t>(mesh.E()(e, 0)) + 1];
    ++g.first[static_cast<size_t>(mesh.E()(e, 1)) + 1];
  }
  std::partial_sum(g.first.begin(), g.first.end(), g.first.begin());
  g.to.resize(static_cast<size_t>(g.first.back()));
  g.length.resize(g.to.size());
  std::vector<int> fill(g.first.begin(), g.first.end() - 1);
  for (Eigen::Index e = 0; e < mesh.E().rows(); ++e) {
    const int a = mesh.E()(e, 0), b = mesh.E()(e, 1);
    const double l = mesh.edge_lengths()[e];
    g.to[static_cast<size_t>(fill[static_cast<size_t>(a)])] = b;
    g.length[static_cast<size_t>(fill[static_cast<size_t>(a)]++)] = l;
    g.to[static_cast<size_t>(fill[static_cast<size_t>(b)])] = a;
    g.length[static_cast<size_t>(fill[static_cast<size_t>(b)]++)] = l;
  }
  return g;
}

/// Farthest-point sampling, keeping each vertex's k nearest samples. Each sample's Dijkstra
/// stops where it is not among a vertex's k nearest: the k-th nearest distance is 1-Lipschitz
/// along edges, so no vertex beyond could take it either. `progress` gets the fraction of
/// samples placed every 8 samples (each costs a scan of the vertices); false throws Cancelled.
void farthest_points(const Graph& g, int count, SampledTarget& t, const Progress& progress) {
  const auto n = static_cast<Eigen::Index>(g.first.size() - 1);
  const auto k = t.nearest.cols();
  std::vector<int> stamp(static_cast<size_t>(n), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  // The first sample: the vertex farthest from vertex 0 (a Dijkstra from it, kept apart).
  std::vector<double> from_zero(static_cast<size_t>(n), kInf);
  from_zero[0] = 0.0;
  heap.emplace(0.0, 0);
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > from_zero[static_cast<size_t>(v)]) continue;
    for (int p = g.first[static_cast<size_t>(v)]; p < g.first[static_cast<size_t>(v) + 1]; ++p) {
      const double nd = d + g.length[static_cast<size_t>(p)];
      if (nd < from_zero[static_cast<size_t>(g.to[static_cast<size_t>(p)])]) {
        from_zero[static_cast<size_t>(g.to[static_cast<size_t>(p)])] = nd;
        heap.emplace(nd, g.to[static_cast<size_t>(p)]);
      }
    }
  }
  const auto farthest = [&](const auto& distance_of) {
    Eigen::Index best = 0;
    for (Eigen::Index v = 1; v < n; ++v)
      if (distance_of(v) > distance_of(best)) best = v;
    return static_cast<int>(best);
  };
  int next = farthest([&](Eigen::Index v) { return from_zero[static_cast<size_t>(v)]; });
  for (int s = 0; s < count; ++s) {
    if (progress && s % 8 == 0 && !progress(static_cast<double>(s) / count)) throw Cancelled();
    t.samples.push_back(next);
    heap.emplace(0.0, next);
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (stamp[static_cast<size_t>(v)] == s || !(d < t.distance(v, k - 1))) continue;
      stamp[static_cast<size_t>(v)] = s;
      // Insert (s, d) into v's sorted list.
      Eigen::Index at = k - 1;
      while (at > 0 && t.distance(v, at - 1) > d) {
        t.distance(v, at) = t.distance(v, at - 1);
        t.nearest(v, at) = t.nearest(v, at - 1);
        --at;
      }
      t.distance(v, at) = d;
      t.nearest(v, at) = s;
      for (int p = g.first[static_cast<size_t>(v)]; p < g.first[static_cast<size_t>(v) + 1]; ++p) {
        const int u = g.to[static_cast<size_t>(p)];
        const double nd = d + g.length[static_cast<size_t>(p)];
        if (stamp[static_cast<size_t>(u)] != s && nd < t.distance(u, k - 1)) heap.emplace(nd, u);
      }
    }
    next = farthest([&](Eigen::Index v) { return t.distance(v, 0); });
  }
}

void check(const SampledMapOptions& o) {
  if (o.samples < 1) throw InvalidArgument("sampled map: samples must be >= 1");
  if (o.neighbours < 1 || o.neighbours > 8)
    throw InvalidArgument("sampled map: neighbours must be 1 to 8, got " +
                          std::to_string(o.neighbours));
  if (o.refine_cells < 0) throw InvalidArgument("sampled map: refine_cells must be >= 0");
  if (o.refine_vertices < 0) throw InvalidArgument("sampled map: refine_vertices must be >= 0");
  if (o.descent_steps < 0) throw InvalidArgument("sampled map: descent_steps must be >= 0");
  if (o.descent_starts < 0) throw InvalidArgument("sampled map: descent_starts must be >= 0");
}

/// Whether `d` holds rows of this solver's mesh and method with these signature options.
bool describes(const Descriptors& d, const GeodesicSolver& solver, const SignatureOptions& o) {
  return d.mesh_checksum == solver.mesh().checksum() && d.method == solver.method() &&
         same_signature_options(d.options, o);
}

/// Descriptors of `vertices` (ascending, not empty): the rows `known` has, the others computed.
Descriptors describe(const GeodesicSolver& solver, const std::vector<int>& vertices,
                     const DescriptorOptions& options, const Descriptors* known) {
  if (!known || !describes(*known, solver, options.signature))
    return compute_descriptors(solver, vertices, options);
  Descriptors kept = *known;  // its rows among `vertices`
  kept.vertices.clear();
  std::vector<int> missing;
  Eigen::Index row = 0;
  for (const int v : vertices) {
    const auto it = std::lower_bound(known->vertices.begin(), known->vertices.end(), v);
    if (it == known->vertices.end() || *it != v) {
      missing.push_back(v);
      continue;
    }
    const auto from = static_cast<Eigen::Index>(it - known->vertices.begin());
    kept.vertices.push_back(v);
    kept.lengths.row(row) = known->lengths.row(from);
    kept.dmax[row++] = known->dmax[from];
  }
  kept.lengths.conservativeResize(row, Eigen::NoChange);
  kept.dmax.conservativeResize(row);
  if (missing.empty()) return kept;
  const Descriptors computed = compute_descriptors(solver, missing, options);
  const std::array<const Descriptors*, 2> parts = {&kept, &computed};
  return merge_descriptors(parts);
}

/// Progress of one part of a job: [lo, hi) of the whole.
Progress part_of(const Progress& progress, double lo, double hi) {
  if (!progress) return {};
  return [progress, lo, hi](double f) { return progress(lo + (hi - lo) * f); };
}

}  // namespace

int default_map_samples(int n_vertices) {
  return n_vertices >= kSampledMapFrom ? kSampledMapSamples : 0;
}

std::filesystem::path sampled_cache_path(const std::filesystem::path& cache_dir, const Mesh& mesh,
                                         const SignatureOptions& options, Method method,
                                         int samples) {
  std::filesystem::path path = descriptor_cache_path(cache_dir, mesh, options, method);
  const int count = std::clamp(samples, 1, std::max(1, mesh.n_vertices()));
  path.replace_filename(path.stem().string() + "-s" + std::to_string(count) + ".npy");
  return path;
}

SampledTarget sample_target(const GeodesicSolver& solver, const SampledMapOptions& options,
                            const DescriptorOptions& descriptor_options) {
  return cached_sample_target(solver, options, descriptor_options, {});
}

SampledTarget cached_sample_target(const GeodesicSolver& solver, const SampledMapOptions& options,
                                   const DescriptorOptions& descriptor_options,
                                   const std::filesystem::path& cache_dir,
                                   const Descriptors* known) {
  check(options);
  const Mesh& mesh = solver.mesh();
  const int n = mesh.n_vertices();
  const int count = std::min(options.samples, n);
  SampledTarget t;
  t.nearest = Eigen::MatrixXi::Constant(n, options.neighbours, -1);
  t.distance = Eigen::MatrixXd::Constant(n, options.neighbours, kInf);
  // Sampling is a few percent of the work (a scan of the vertices a sample), descriptors the rest.
  const Progress& progress = descriptor_options.progress;
  farthest_points(edge_graph(mesh), count, t, part_of(progress, 0.0, 0.05));
  std::vector<int> sorted = t.samples;
  std::sort(sorted.begin(), sorted.end());
  t.row_of_sample.resize(t.samples.size());
  for (size_t i = 0; i < t.samples.size(); ++i)
    t.row_of_sample[i] = static_cast<int>(
        std::lower_bound(sorted.begin(), sorted.end(), t.samples[i]) - sorted.begin());

  std::filesystem::path path;
  if (!cache_dir.empty()) {
    const SignatureOptions& o = descriptor_options.signature;
    path = sampled_cache_path(cache_dir, mesh, o, solver.method(), count);
    remove_stale_temporaries(cache_dir);
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
      try {
        Descriptors d = load_descriptors(path);
        if (describes(d, solver, o) && d.vertices == sorted) {
          t.descriptors = std::move(d);
          return t;
        }
      } catch (const std::exception&) {
        // Any entry that fails validation is a miss, recomputed and replaced.
      }
    }
  }
  DescriptorOptions rest = descriptor_options;
  rest.progress = part_of(progress, 0.05, 1.0);
  t.descriptors = describe(solver, sorted, rest, known);
  if (!path.empty()) {
    try {
      std::error_code ec;
      std::filesystem::create_directories(cache_dir, ec);
      save_descriptors(path, t.descriptors);
    } catch (const Error&) {
      // Caching is an optimization: an unwritable cache does not fail the map.
    }
  }
  return t;
}

Eigen::VectorXd interpolated_distance_map(const Signature& source, const SampledTarget& target,
                                          const Mesh& mesh) {
  const Eigen::Index n = mesh.n_vertices();
  if (target.nearest.rows() != n || target.distance.rows() != n ||
      target.descriptors.mesh_checksum != mesh.checksum())
    throw InvalidArgument("sampled map: the target was sampled on another mesh");
  const Eigen::VectorXd rows = distance_map(source, target.descriptors);
  Eigen::VectorXd at_sample(static_cast<Eigen::Index>(target.samples.size()));
  for (size_t i = 0; i < target.samples.size(); ++i)
    at_sample[static_cast<Eigen::Index>(i)] = rows[target.row_of_sample[i]];

  Eigen::VectorXd out(n);
  for (Eigen::Index v = 0; v < n; ++v) {
    if (target.nearest(v, 0) < 0) {
      out[v] = kInf;
    } else if (target.distance(v, 0) == 0.0) {  // a sample
      out[v] = at_sample[target.nearest(v, 0)];
    } else {
      double sum = 0.0, weights = 0.0;
      for (Eigen::Index j = 0; j < target.nearest.cols() && target.nearest(v, j) >= 0; ++j) {
        const double w = 1.0 / (target.distance(v, j) * target.distance(v, j));
        sum += w * at_sample[target.nearest(v, j)];
        weights += w;
      }
      out[v] = sum / weights;
    }
  }
  return out;
}

void refine_distance_map(Eigen::VectorXd& map, const Signature& source, const SampledTarget& target,
                         const GeodesicSolver& solver, const SampledMapOptions& options,
                         const DescriptorOptions& descriptor_options) {
  check(options);
  const Mesh& mesh = solver.mesh();
  const Eigen::Index n = mesh.n_vertices();
  if (map.size() != n || target.nearest.rows() != n ||
      target.descriptors.mesh_checksum != mesh.checksum())
    throw InvalidArgument("sampled map: the map or target is of another mesh");
  const auto n_samples = static_cast<Eigen::Index>(target.samples.size());
  const auto cells = std::min<Eigen::Index>(options.refine_cells, n_samples);
  if (cells == 0 || options.refine_vertices == 0) return;
  std::vector<char> exact(static_cast<size_t>(n), 0);
  for (const int s : target.samples) exact[static_cast<size_t>(s)] = 1;
  const auto set_exact = [&](const std::vector<int>& vertices, const Progress& progress) {
    DescriptorOptions o = descriptor_options;
    o.progress = progress;
    const Descriptors local = compute_descriptors(solver, vertices, o);
    const Eigen::VectorXd values = distance_map(source, local);
    for (size_t i = 0; i < local.vertices.size(); ++i) {
      map[local.vertices[i]] = values[static_cast<Eigen::Index>(i)];
      exact[static_cast<size_t>(local.vertices[i])] = 1;
    }
  };

  // The cells of the best samples get their own descriptors: the best match is found there.
  std::vector<int> order(target.samples.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return map[target.samples[static_cast<size_t>(a)]] <
           map[target.samples[static_cast<size_t>(b)]];
  });
  std::vector<char> best(target.samples.size(), 0);
  for (Eigen::Index i = 0; i < cells; ++i)
    best[static_cast<size_t>(order[static_cast<size_t>(i)])] = 1;
  std::vector<int> refine;
  for (Eigen::Index v = 0; v < n; ++v)
    if (target.nearest(v, 0) >= 0 && !exact[static_cast<size_t>(v)] &&
        best[static_cast<size_t>(target.nearest(v, 0))])
      refine.push_back(static_cast<int>(v));
  if (std::ssize(refine) > options.refine_vertices) {
    // Equal discs about the best samples: the vertices nearest their sample (ties by id).
    const auto nearer = [&](int a, int b) {
      return std::pair(target.distance(a, 0), a) < std::pair(target.distance(b, 0), b);
    };
    std::nth_element(refine.begin(), refine.begin() + options.refine_vertices, refine.end(),
                     nearer);
    refine.resize(static_cast<size_t>(options.refine_vertices));
    std::sort(refine.begin(), refine.end());
  }
  const Progress& progress = descriptor_options.progress;
  if (!refine.empty()) set_exact(refine, part_of(progress, 0.0, 0.9));

  // Descents, from the best computed vertex of each of the best cells: to a better 1-ring
  // neighbour while there is one. Several starts, because equal discs leave the cells' rims
  // out: a cell's own minimum may lie there, reached from its disc's best vertex.
  if (options.descent_steps == 0 || options.descent_starts == 0) return;
  const Graph g = edge_graph(mesh);
  std::vector<int> best_of_cell(target.samples.size(), -1);
  for (Eigen::Index v = 0; v < n; ++v) {
    const int cell = target.nearest(v, 0);
    if (cell < 0 || !best[static_cast<size_t>(cell)] || !exact[static_cast<size_t>(v)]) continue;
    int& b = best_of_cell[static_cast<size_t>(cell)];
    if (b < 0 || map[v] < map[b]) b = static_cast<int>(v);
  }
  std::vector<int> starts;
  for (const int b : best_of_cell)
    if (b >= 0) starts.push_back(b);
  std::stable_sort(starts.begin(), starts.end(), [&](int a, int b) { return map[a] < map[b]; });
  if (std::ssize(starts) > options.descent_starts)
    starts.resize(static_cast<size_t>(options.descent_starts));
  for (size_t start = 0; start < starts.size(); ++start) {
    if (progress &&
        !progress(0.9 + 0.1 * static_cast<double>(start) / static_cast<double>(starts.size())))
      throw Cancelled();
    int at = starts[start];
    for (int step = 0; step < options.descent_steps; ++step) {
      std::vector<int> unknown;
      for (int p = g.first[static_cast<size_t>(at)]; p < g.first[static_cast<size_t>(at) + 1]; ++p)
        if (!exact[static_cast<size_t>(g.to[static_cast<size_t>(p)])])
          unknown.push_back(g.to[static_cast<size_t>(p)]);
      std::sort(unknown.begin(), unknown.end());
      if (!unknown.empty()) set_exact(unknown, {});
      int next = at;
      for (int p = g.first[static_cast<size_t>(at)]; p < g.first[static_cast<size_t>(at) + 1]; ++p)
        if (map[g.to[static_cast<size_t>(p)]] < map[next]) next = g.to[static_cast<size_t>(p)];
      if (next == at) break;
      at = next;
    }
  }
}

Eigen::VectorXd sampled_distance_map(const Signature& source, const SampledTarget& target,
                                     const GeodesicSolver& solver, const SampledMapOptions& options,
                                     const DescriptorOptions& descriptor_options) {
  check(options);
  Eigen::VectorXd map = interpolated_distance_map(source, target, solver.mesh());
  refine_distance_map(map, source, target, solver, options, descriptor_options);
  return map;
}

}  // namespace gics
