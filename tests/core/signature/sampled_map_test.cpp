// SPDX-License-Identifier: MIT
// Sampled distance maps: farthest-point samples whose nearest-sample lists are true edge-graph
// distances, a map that equals the full one wherever it is computed (every vertex when all are
// samples; at the samples and in the refined cells otherwise) and is a weighted mean of sample
// values elsewhere.
#include "gics/core/signature/sampled_map.h"
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

namespace gics {
namespace {

DescriptorOptions small() {
  DescriptorOptions o;
  o.signature.samples = 16;
  return o;
}

TEST(SampledMap, SamplesAreSpreadAndTheirListsAreGraphDistances) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 30, 12);
  const HeatSolver solver(mesh);
  const DijkstraSolver graph(mesh);
  const SampledTarget t = sample_target(solver, {.samples = 40, .neighbours = 3}, small());
  ASSERT_EQ(t.samples.size(), 40u);
  EXPECT_EQ(std::set<int>(t.samples.begin(), t.samples.end()).size(), 40u);
  EXPECT_EQ(t.descriptors.vertices.size(), 40u);
  for (size_t i = 0; i < t.samples.size(); ++i)
    EXPECT_EQ(t.descriptors.vertices[static_cast<size_t>(t.row_of_sample[i])], t.samples[i]);
  // Every vertex's lists: the 3 nearest samples by edge-graph distance, ascending.
  std::vector<Eigen::VectorXd> from;
  for (const int s : t.samples) from.push_back(graph.solve(Source::vertex(s)).values);
  for (int v = 0; v < mesh.n_vertices(); v += 7) {
    std::vector<double> all;
    for (const auto& f : from) all.push_back(f[v]);
    std::sort(all.begin(), all.end());
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(t.distance(v, j), all[static_cast<size_t>(j)], 1e-12) << v << " " << j;
      EXPECT_NEAR(from[static_cast<size_t>(t.nearest(v, j))][v], t.distance(v, j), 1e-12);
    }
  }
  // Farthest-point order: each sample is at least as far from the earlier ones as any later.
  double last = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < t.samples.size(); ++i) {
    double nearest_earlier = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < i; ++j)
      nearest_earlier = std::min(nearest_earlier, from[j][t.samples[i]]);
    EXPECT_LE(nearest_earlier, last + 1e-12);
    last = nearest_earlier;
  }
}

TEST(SampledMap, EqualsTheFullMapWhereComputedAndInterpolatesElsewhere) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 30, 12);
  const HeatSolver solver(mesh);
  const Descriptors full = compute_descriptors(solver, {}, small());
  const Signature source = signature(solver, Source::vertex(17), small().signature);
  const Eigen::VectorXd truth = distance_map(source, full);

  // Every vertex a sample: the full map exactly.
  const SampledMapOptions all{.samples = mesh.n_vertices() + 5, .refine_cells = 0};
  const SampledTarget every = sample_target(solver, all, small());
  EXPECT_TRUE(
      (sampled_distance_map(source, every, solver, all, small()).array() == truth.array()).all());

  const SampledMapOptions few{.samples = 30, .neighbours = 3, .refine_cells = 4};
  const SampledTarget t = sample_target(solver, few, small());
  const Eigen::VectorXd map = sampled_distance_map(source, t, solver, few, small());
  const Eigen::VectorXd coarse =
      sampled_distance_map(source, t, solver, {.samples = 30, .refine_cells = 0}, small());
  int refined = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (t.distance(v, 0) == 0.0) {
      EXPECT_EQ(map[v], truth[v]) << "sample " << v;
      continue;
    }
    // Elsewhere before refinement: a convex combination of its samples' values.
    double lo = INFINITY, hi = -INFINITY;
    for (int j = 0; j < 3; ++j) {
      lo = std::min(lo, truth[t.samples[static_cast<size_t>(t.nearest(v, j))]]);
      hi = std::max(hi, truth[t.samples[static_cast<size_t>(t.nearest(v, j))]]);
    }
    EXPECT_GE(coarse[v], lo - 1e-12);
    EXPECT_LE(coarse[v], hi + 1e-12);
    if (map[v] != coarse[v]) {
      EXPECT_EQ(map[v], truth[v]) << "refined " << v;
      ++refined;
    }
  }
  EXPECT_GT(refined, 0);
  // The refined best match is the full map's when it lies in a refined cell.
  Eigen::Index best_full = 0, best_map = 0;
  truth.minCoeff(&best_full);
  map.minCoeff(&best_map);
  if (map[best_full] == truth[best_full]) {
    EXPECT_EQ(best_map, best_full);
  }
}

// A torus whose vertices are moved a little along their normals, so that no two vertices have
// equal signatures (the plain torus is symmetric about its axis).
Mesh bumpy_torus() {
  const Mesh t = procedural::torus(2.0, 0.7, 40, 16);
  Eigen::MatrixX3d V = t.V();
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    const Eigen::Vector3d axis_point = 2.0 * Eigen::Vector3d(p.x(), p.y(), 0.0).normalized();
    const double bump = 0.08 * std::sin(0.7 * static_cast<double>(v)) + 0.05 * std::cos(p.x());
    V.row(v) += (bump * (p - axis_point).normalized()).transpose();
  }
  return make_mesh(V, t.F());
}

TEST(SampledMap, RefinementIsBoundedAndEndsAtAnExactLocalMinimum) {
  const Mesh mesh = bumpy_torus();
  const HeatSolver solver(mesh);
  const Descriptors full = compute_descriptors(solver, {}, small());
  const Signature source = signature(solver, Source::vertex(301), small().signature);
  const Eigen::VectorXd truth = distance_map(source, full);
  // 12 samples: cells of ~53 vertices, 4 of them refined but at most 30 vertices, no descent.
  const SampledMapOptions few{
      .samples = 12, .refine_cells = 4, .refine_vertices = 30, .descent_steps = 0};
  const SampledTarget t = sample_target(solver, few, small());
  const Eigen::VectorXd coarse = interpolated_distance_map(source, t, mesh);
  Eigen::VectorXd map = coarse;
  refine_distance_map(map, source, t, solver, few, small());
  EXPECT_TRUE((map.array() == sampled_distance_map(source, t, solver, few, small()).array()).all());
  std::vector<int> refined;
  double farthest_refined = 0.0;
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (t.distance(v, 0) > 0.0 && map[v] != coarse[v]) {
      EXPECT_EQ(map[v], truth[v]) << v;
      refined.push_back(v);
      farthest_refined = std::max(farthest_refined, t.distance(v, 0));
    }
  EXPECT_GT(refined.size(), 20u);
  EXPECT_LE(refined.size(), 30u);
  // Discs: every vertex of a refined cell nearer its sample than a refined one is refined.
  std::set<int> cells;
  for (const int v : refined) cells.insert(t.nearest(v, 0));
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (t.distance(v, 0) > 0.0 && cells.contains(t.nearest(v, 0)) &&
        t.distance(v, 0) < farthest_refined) {
      EXPECT_EQ(map[v], truth[v]) << "inside the disc " << v;
    }

  // With the descent the best vertex is an exact local minimum: its whole 1-ring is exact and
  // none is lower.
  SampledMapOptions descend = few;
  descend.descent_steps = 1000;
  const Eigen::VectorXd walked = sampled_distance_map(source, t, solver, descend, small());
  Eigen::Index best = 0;
  walked.minCoeff(&best);
  EXPECT_EQ(walked[best], truth[best]);
  int ring = 0;
  for (Eigen::Index e = 0; e < mesh.E().rows(); ++e)
    for (int end = 0; end < 2; ++end)
      if (mesh.E()(e, end) == best) {
        const int u = mesh.E()(e, 1 - end);
        EXPECT_EQ(walked[u], truth[u]) << "neighbour " << u;
        EXPECT_GE(truth[u], truth[best]);
        ++ring;
      }
  EXPECT_GE(ring, 3);
  // No worse than without it.
  EXPECT_LE(walked.minCoeff(), map.minCoeff());
}

TEST(SampledMap, AFinerSamplingReusesACoarserOnesDescriptors) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 30, 12);
  const HeatSolver solver(mesh);
  const SampledTarget coarse = sample_target(solver, {.samples = 10}, small());
  const SampledTarget scratch = sample_target(solver, {.samples = 40}, small());
  // Farthest-point samples are nested.
  ASSERT_EQ(scratch.samples.size(), 40u);
  EXPECT_TRUE(std::equal(coarse.samples.begin(), coarse.samples.end(), scratch.samples.begin()));
  int fields = 0;
  DescriptorOptions counting = small();
  counting.batch = 1;
  counting.threads = 1;
  counting.progress = [&fields](double fraction) {
    if (fraction > 0.05) ++fields;  // the first 5% are the sampling's reports
    return true;
  };
  const SampledTarget reused =
      cached_sample_target(solver, {.samples = 40}, counting, {}, &coarse.descriptors);
  EXPECT_EQ(reused.descriptors.vertices, scratch.descriptors.vertices);
  EXPECT_TRUE((reused.descriptors.lengths.array() == scratch.descriptors.lengths.array()).all());
  EXPECT_TRUE((reused.descriptors.dmax.array() == scratch.descriptors.dmax.array()).all());
  EXPECT_LE(fields, 31);  // the 30 new samples (and a final report), not 40
  // Rows of other options are not reused.
  DescriptorOptions other = small();
  other.signature.normalized = true;
  const SampledTarget fresh =
      cached_sample_target(solver, {.samples = 40}, other, {}, &coarse.descriptors);
  EXPECT_TRUE(fresh.descriptors.options.normalized);
  EXPECT_FALSE((fresh.descriptors.lengths.array() == scratch.descriptors.lengths.array()).all());
}

TEST(SampledMap, BigMeshesAreSampledByDefault) {
  EXPECT_EQ(default_map_samples(kSampledMapFrom - 1), 0);
  EXPECT_EQ(default_map_samples(kSampledMapFrom), kSampledMapSamples);
  EXPECT_EQ(default_map_samples(711'420), kSampledMapSamples);
}

TEST(SampledMap, SampleDescriptorsAreCachedUnderTheirOwnName) {
  const Mesh mesh = procedural::torus(2.0, 0.7, 30, 12);
  const HeatSolver solver(mesh);
  const auto cache = std::filesystem::temp_directory_path() / "gics_sampled_map_cache";
  std::filesystem::remove_all(cache);
  const SampledMapOptions o{.samples = 25};
  const SampledTarget first = cached_sample_target(solver, o, small(), cache);
  std::filesystem::path entry;
  for (const auto& f : std::filesystem::directory_iterator(cache))
    if (f.path().extension() == ".npy") entry = f.path();
  ASSERT_FALSE(entry.empty());
  EXPECT_NE(entry.filename().string().find("-s25.npy"), std::string::npos) << entry;
  EXPECT_EQ(load_descriptors(entry).vertices, first.descriptors.vertices);  // the sidecar's samples
  // A hit gives the same rows; a damaged entry is recomputed, the same again.
  const auto written = std::filesystem::last_write_time(entry);
  const SampledTarget again = cached_sample_target(solver, o, small(), cache);
  EXPECT_EQ(std::filesystem::last_write_time(entry), written);
  EXPECT_TRUE((again.descriptors.lengths.array() == first.descriptors.lengths.array()).all());
  std::filesystem::resize_file(entry, 100);
  const SampledTarget rebuilt = cached_sample_target(solver, o, small(), cache);
  EXPECT_TRUE((rebuilt.descriptors.lengths.array() == first.descriptors.lengths.array()).all());
  EXPECT_EQ(load_descriptors(entry).vertices, first.descriptors.vertices);
  // Other sample counts are other entries.
  (void)cached_sample_target(solver, {.samples = 30}, small(), cache);
  int entries = 0;
  for (const auto& f : std::filesystem::directory_iterator(cache))
    entries += f.path().extension() == ".npy";
  EXPECT_EQ(entries, 2);
  std::filesystem::remove_all(cache);
}

TEST(SampledMap, RejectsBadOptionsAndAnotherMesh) {
  const Mesh mesh = procedural::icosphere(1.0, 2);
  const HeatSolver solver(mesh);
  EXPECT_THROW(sample_target(solver, {.samples = 0}, small()), InvalidArgument);
  EXPECT_THROW(sample_target(solver, {.samples = 10, .neighbours = 9}, small()), InvalidArgument);
  EXPECT_THROW(sample_target(solver, {.samples = 10, .refine_vertices = -1}, small()),
               InvalidArgument);
  const SampledTarget t = sample_target(solver, {.samples = 10}, small());
  const Mesh other = procedural::icosphere(1.0, 1);
  const HeatSolver other_solver(other);
  const Signature s = signature(solver, Source::vertex(0), small().signature);
  EXPECT_THROW(sampled_distance_map(s, t, other_solver, {}, small()), InvalidArgument);
}

}  // namespace
}  // namespace gics
