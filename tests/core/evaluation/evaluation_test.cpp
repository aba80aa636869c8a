// SPDX-License-Identifier: MIT
// Evaluation protocols on cases whose answers are known: a descriptor equal to the vertex
// coordinates on identical shapes is perfect; a shuffled ground truth is chance; mirror-
// invariant features are perfect only in the symmetric variant. ROC and Princeton curves of
// given distances. And one real pair (TOSCA wolf0/wolf1) measured for GICS x⁴ against WKS.
#include "gics/core/evaluation/evaluation.h"
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <random>
#include <string>

namespace gics {
namespace {

/// Rows are the vertex positions, optionally with x mirrored about `mirror_x` (|x − m|), so
/// that a shape symmetric under x ↦ 2m − x gives equal rows to mirrored vertices.
class CoordinateDescriptor final : public Descriptor {
 public:
  explicit CoordinateDescriptor(double mirror_x = std::nan("")) : mirror_x_(mirror_x) {}
  std::string name() const override { return "coordinates"; }
  int dimensions() const override { return 3; }
  FeatureMatrix compute(const Mesh& mesh, std::span<const int> vertices,
                        const DescriptorComputeOptions&) const override {
    std::vector<int> ids(vertices.begin(), vertices.end());
    if (ids.empty()) {
      ids.resize(static_cast<size_t>(mesh.n_vertices()));
      std::iota(ids.begin(), ids.end(), 0);
    }
    FeatureMatrix f(static_cast<Eigen::Index>(ids.size()), 3);
    for (size_t i = 0; i < ids.size(); ++i) {
      Eigen::RowVector3d p = mesh.V().row(ids[i]);
      if (!std::isnan(mirror_x_)) p.x() = std::abs(p.x() - mirror_x_);
      f.row(static_cast<Eigen::Index>(i)) = p.cast<float>();
    }
    return f;
  }
  double distance(std::span<const float> a, std::span<const float> b) const override {
    double sum = 0;
    for (size_t i = 0; i < 3; ++i) sum += (a[i] - b[i]) * static_cast<double>(a[i] - b[i]);
    return std::sqrt(sum);
  }

 private:
  double mirror_x_;
};

/// Vertex (i, j) of procedural::plane_patch(·, ·, nx, ny) mirrors to (nx − i, j).
std::vector<int> patch_mirror(int nx, int ny) {
  std::vector<int> mirror(static_cast<size_t>((nx + 1) * (ny + 1)));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      mirror[static_cast<size_t>(j * (nx + 1) + i)] = j * (nx + 1) + nx - i;
  return mirror;
}

TEST(Evaluation, CoordinatesOnIdenticalShapesArePerfect) {
  const Mesh m = procedural::icosphere(1.0, 3);
  const DijkstraSolver solver(m);
  const CoordinateDescriptor d;
  const Correspondence c = identity_correspondence(m.n_vertices(), m.n_vertices());
  const EvaluationResult r = evaluate(d, solver, solver, c, {.threads = 2});
  EXPECT_EQ(r.queries, m.n_vertices());
  ASSERT_EQ(r.plain.cmc.size(), 100);
  EXPECT_EQ(r.plain.cmc[0], 1.0);
  EXPECT_EQ(r.plain.cmc[99], 1.0);
  EXPECT_EQ(r.plain.roc.eer, 0.0);
  EXPECT_EQ(r.plain.roc.tpr_at_fpr_01, 1.0);
  EXPECT_EQ(r.plain.roc.negatives, 100LL * m.n_vertices());
  EXPECT_EQ(r.plain.princeton.c0, 1.0);
  EXPECT_EQ(r.plain.princeton.mean_error, 0.0);
  EXPECT_EQ(r.plain.princeton.radii.size(), 61);
  EXPECT_EQ(r.symmetric.cmc.size(), 0);  // no symmetric map given
}

TEST(Evaluation, ShuffledGroundTruthIsChance) {
  const Mesh m = procedural::icosphere(1.0, 3);
  const DijkstraSolver solver(m);
  const CoordinateDescriptor d;
  Correspondence c = identity_correspondence(m.n_vertices(), m.n_vertices());
  std::mt19937 rng(5);
  std::shuffle(c.target.begin(), c.target.end(), rng);
  const EvaluationResult r = evaluate(d, solver, solver, c);
  const double n = m.n_vertices();
  // CMC(k) of a random true match is k/#V, up to a few standard deviations of the sample.
  for (const int k : {1, 10, 100}) {
    const double p = k / n, sd = std::sqrt(p * (1 - p) / n);
    EXPECT_NEAR(r.plain.cmc[k - 1], p, 4 * sd + 1.5 / n) << "k = " << k;
  }
  EXPECT_NEAR(r.plain.roc.eer, 0.5, 0.1);
  for (Eigen::Index k = 1; k < 100; ++k) EXPECT_GE(r.plain.cmc[k], r.plain.cmc[k - 1]);
}

TEST(Evaluation, MirrorInvariantFeaturesArePerfectOnlyWhenSymmetric) {
  // Vertex (i, j) of the patch mirrors to (nx − i, j) under x ↦ width − x.
  const int nx = 20, ny = 9;
  const Mesh m = procedural::plane_patch(2.0, 1.0, nx, ny);
  const DijkstraSolver solver(m);
  const std::vector<int> mirror = patch_mirror(nx, ny);
  Correspondence c = identity_correspondence(m.n_vertices(), m.n_vertices());
  set_symmetry(c, mirror);
  const CoordinateDescriptor d(1.0);
  const EvaluationResult r = evaluate(d, solver, solver, c);
  // Plain: y* ties with its mirror image and ranks second, except on the axis i = nx/2.
  const double on_axis = 1.0 / (nx + 1);
  EXPECT_NEAR(r.plain.cmc[0], on_axis, 1e-12);
  EXPECT_EQ(r.plain.cmc[1], 1.0);
  EXPECT_EQ(r.symmetric.cmc[0], 1.0);
  EXPECT_EQ(r.symmetric.roc.eer, 0.0);
  EXPECT_EQ(r.symmetric.princeton.c0, 1.0);
  // The argmin is the smaller id of each mirrored pair: y* itself for i <= nx/2.
  EXPECT_NEAR(r.plain.princeton.c0, (nx / 2 + 1.0) / (nx + 1), 1e-12);
  EXPECT_GT(r.plain.princeton.mean_error, 0.0);
  for (Eigen::Index k = 0; k < 100; ++k) EXPECT_GE(r.symmetric.cmc[k], r.plain.cmc[k]);
}

TEST(Evaluation, SameResultsForOneAndTwoThreads) {
  const Mesh m = procedural::torus(2.0, 0.8, 24, 12);
  const DijkstraSolver solver(m);
  const auto hog = make_hog();
  const Correspondence c = subsample(identity_correspondence(m.n_vertices(), m.n_vertices()), 40);
  const EvaluationResult a = evaluate(*hog, solver, solver, c, {.block = 3, .threads = 1});
  const EvaluationResult b = evaluate(*hog, solver, solver, c, {.block = 5, .threads = 2});
  EXPECT_EQ(a.plain.cmc, b.plain.cmc);
  EXPECT_EQ(a.plain.roc.tpr, b.plain.roc.tpr);
  EXPECT_EQ(a.plain.roc.fpr, b.plain.roc.fpr);
  EXPECT_EQ(a.plain.princeton.fraction, b.plain.princeton.fraction);
}

TEST(Evaluation, QueriesEvaluatedInBlocksSummarizeToTheSameCurves) {
  // The distributed evaluation's contract: records of disjoint query ranges, concatenated in
  // query order, give exactly the curves of one evaluate() of all queries (negatives included).
  const int nx = 16, ny = 7;
  const Mesh m = procedural::plane_patch(2.0, 1.0, nx, ny);
  const DijkstraSolver solver(m);
  const std::vector<int> mirror = patch_mirror(nx, ny);
  Correspondence c = subsample(identity_correspondence(m.n_vertices(), m.n_vertices()), 50);
  std::mt19937 rng(3);
  std::shuffle(c.target.begin(), c.target.end(), rng);  // imperfect, so every curve has steps
  set_symmetry(c, mirror);
  const auto hog = make_hog({16});
  const FeatureMatrix all = hog->compute(m, {}, {.solver = &solver});
  FeatureMatrix reference_rows(static_cast<Eigen::Index>(c.size()), all.cols());
  for (size_t k = 0; k < c.size(); ++k)
    reference_rows.row(static_cast<Eigen::Index>(k)) = all.row(c.reference[k]);
  const EvaluationOptions options{.negatives_per_query = 7, .seed = 11, .threads = 1};
  const EvaluationResult whole = evaluate(*hog, reference_rows, all, c, solver, options);

  std::vector<QueryRecord> records;
  for (const auto& [first, last] : std::vector<std::pair<size_t, size_t>>{
           {0, 13}, {13, 14}, {14, 14}, {14, 40}, {40, c.size()}}) {
    const std::vector<QueryRecord> part =
        evaluate_queries(*hog, reference_rows, all, c, solver, first, last, options);
    ASSERT_EQ(part.size(), last - first);
    records.insert(records.end(), part.begin(), part.end());
  }
  const EvaluationResult joined = summarize_queries(records, true, m.n_vertices(), options);
  EXPECT_EQ(joined.queries, whole.queries);
  for (const auto& [a, b] :
       {std::pair{&whole.plain, &joined.plain}, std::pair{&whole.symmetric, &joined.symmetric}}) {
    EXPECT_EQ(a->cmc, b->cmc);
    EXPECT_EQ(a->roc.thresholds, b->roc.thresholds);
    EXPECT_EQ(a->roc.tpr, b->roc.tpr);
    EXPECT_EQ(a->roc.fpr, b->roc.fpr);
    EXPECT_EQ(a->roc.negatives, 7LL * 50);
    EXPECT_EQ(a->princeton.fraction, b->princeton.fraction);
    EXPECT_EQ(a->princeton.mean_error, b->princeton.mean_error);
  }
  EXPECT_LT(whole.plain.cmc[0], 1.0);
  EXPECT_THROW(evaluate_queries(*hog, reference_rows, all, c, solver, 10, 51, options),
               InvalidArgument);
  EXPECT_THROW(evaluate_queries(*hog, reference_rows, all, c, solver, 5, 4, options),
               InvalidArgument);
  EXPECT_THROW(summarize_queries({}, false, m.n_vertices(), options), InvalidArgument);
}

TEST(Evaluation, RocOfSeparatedAndOfEqualDistributions) {
  const std::vector<double> pos = {0.1, 0.2, 0.3}, neg = {0.5, 0.6, 0.7, 0.8};
  const RocCurve separated = roc_curve(pos, neg);
  EXPECT_EQ(separated.eer, 0.0);
  EXPECT_EQ(separated.tpr_at_fpr_1, 1.0);
  EXPECT_EQ(separated.tpr[0], 0.0);
  EXPECT_EQ(separated.fpr[separated.fpr.size() - 1], 1.0);
  const RocCurve reversed = roc_curve(neg, pos);
  EXPECT_EQ(reversed.eer, 1.0);
  EXPECT_EQ(reversed.tpr_at_fpr_1, 0.0);
  std::vector<double> same(1000);
  for (size_t i = 0; i < same.size(); ++i) same[i] = static_cast<double>(i);
  EXPECT_NEAR(roc_curve(same, same).eer, 0.5, 1e-3);
}

TEST(Evaluation, PrincetonCurveCountsErrorsWithinEachRadius) {
  const std::vector<double> errors = {0.0, 0.04, 0.05, 0.2, 1.0};
  const PrincetonCurve p = princeton_curve(errors, 0.3, 0.005);
  EXPECT_EQ(p.radii.size(), 61);
  EXPECT_DOUBLE_EQ(p.radii[60], 0.3);
  EXPECT_EQ(p.c0, 0.2);
  EXPECT_EQ(p.c005, 0.6);
  EXPECT_EQ(p.c01, 0.6);
  EXPECT_EQ(p.c025, 0.8);
  EXPECT_NEAR(p.mean_error, 1.29 / 5, 1e-12);
  for (Eigen::Index i = 1; i < p.fraction.size(); ++i) EXPECT_GE(p.fraction[i], p.fraction[i - 1]);
}

TEST(Evaluation, RejectsMismatchedInputAndCancels) {
  const Mesh m = procedural::icosphere(1.0, 1);
  const DijkstraSolver solver(m);
  const CoordinateDescriptor d;
  const Correspondence c = identity_correspondence(m.n_vertices(), m.n_vertices());
  const FeatureMatrix rows = d.compute(m, {}, {});
  EXPECT_THROW(evaluate(d, rows.topRows(3), rows, c, solver), InvalidArgument);
  Correspondence bad = c;
  bad.target[0] = m.n_vertices();
  EXPECT_THROW(evaluate(d, rows, rows, bad, solver), InvalidArgument);
  EXPECT_THROW(evaluate(d, rows, rows, c, solver, {.progress = [](double) { return false; }}),
               Cancelled);
}

TEST(Evaluation, ToscaWolvesGicsAgainstWks) {
  GICS_REQUIRE_DATA();
  const Mesh wolf0 = load_mesh(test::data_dir() / "tosca_hires" / "wolf0.off").mesh;
  const Mesh wolf1 = load_mesh(test::data_dir() / "tosca_hires" / "wolf1.off").mesh;
  ASSERT_EQ(wolf0.n_vertices(), 4344);
  ASSERT_EQ(wolf1.n_vertices(), 4344);
  const HeatSolver s0(wolf0), s1(wolf1);
  const Correspondence c =
      subsample(identity_correspondence(wolf0.n_vertices(), wolf1.n_vertices()), 200);
  const double chance = 100.0 / wolf1.n_vertices();
  // The paper's comparison by default; every descriptor with GICS_EVAL_ALL_DESCRIPTORS=1, plus
  // Tevs with the reference's R on both shapes ("tevs:R0") instead of each mesh's own.
  std::vector<std::string> names = {"gics:x4", "wks", "hog"};
  if (std::getenv("GICS_EVAL_ALL_DESCRIPTORS"))
    names = {"gics:x4", "gics:x2", "gics:x", "tevs", "tevs:R0", "wks", "hks", "hog"};
  for (const std::string& name : names) {
    const double reference_R = 0.05 * wolf0.bounding_box().extent().maxCoeff();
    const auto d = name == "tevs:R0" ? make_tevs({.radius = reference_R}) : make_descriptor(name);
    const EvaluationResult r = evaluate(*d, s0, s1, c);
    std::printf(
        "%-8s CMC@1 %.3f CMC@10 %.3f CMC@100 %.3f EER %.3f TPR@1%% %.3f TPR@0.1%% %.3f "
        "Princeton C(0) %.3f C(0.05) %.3f C(0.1) %.3f C(0.25) %.3f mean %.4f\n",
        name.c_str(), r.plain.cmc[0], r.plain.cmc[9], r.plain.cmc[99], r.plain.roc.eer,
        r.plain.roc.tpr_at_fpr_1, r.plain.roc.tpr_at_fpr_01, r.plain.princeton.c0,
        r.plain.princeton.c005, r.plain.princeton.c01, r.plain.princeton.c025,
        r.plain.princeton.mean_error);
    for (Eigen::Index k = 1; k < 100; ++k) ASSERT_GE(r.plain.cmc[k], r.plain.cmc[k - 1]) << name;
    EXPECT_GE(r.plain.cmc[99], r.plain.cmc[0]) << name;
    EXPECT_GE(r.plain.princeton.c025, r.plain.princeton.c0) << name;
    if (name.starts_with("gics")) {
      EXPECT_GT(r.plain.cmc[99], 5 * chance) << name;
      EXPECT_LT(r.plain.roc.eer, 0.5) << name;
    }
  }
}

/// Symmetric protocols on the sampled BCICP ground truth of the same wolves (.vts and .sym.vts):
/// the symmetric variant can only be better, whatever the descriptor.
TEST(Evaluation, ToscaWolvesSymmetricGroundTruth) {
  GICS_REQUIRE_DATA();
  const auto dir = test::data_dir() / "tosca_5k_bcicp" / "vtx_5k";
  const Mesh wolf0 = load_mesh(dir / "wolf0.off").mesh;
  const Mesh wolf1 = load_mesh(dir / "wolf1.off").mesh;
  const Correspondence c =
      subsample(read_vts_correspondence(dir / "corres" / "wolf0.vts", wolf0.n_vertices(),
                                        dir / "corres" / "wolf1.vts", wolf1.n_vertices(),
                                        dir / "corres" / "wolf1.sym.vts"),
                200);
  ASSERT_TRUE(c.has_symmetry());
  const HeatSolver s0(wolf0), s1(wolf1);
  const EvaluationResult r = evaluate(*make_descriptor("gics:x4"), s0, s1, c);
  for (const auto* p : {&r.plain, &r.symmetric})
    std::printf(
        "gics:x4 %-9s CMC@1 %.3f CMC@10 %.3f CMC@100 %.3f EER %.3f Princeton C(0) %.3f "
        "C(0.05) %.3f C(0.25) %.3f mean %.4f\n",
        p == &r.plain ? "plain" : "symmetric", p->cmc[0], p->cmc[9], p->cmc[99], p->roc.eer,
        p->princeton.c0, p->princeton.c005, p->princeton.c025, p->princeton.mean_error);
  for (Eigen::Index k = 0; k < 100; ++k) EXPECT_GE(r.symmetric.cmc[k], r.plain.cmc[k]);
  for (Eigen::Index i = 0; i < r.plain.princeton.fraction.size(); ++i)
    EXPECT_GE(r.symmetric.princeton.fraction[i], r.plain.princeton.fraction[i]);
  EXPECT_LE(r.symmetric.princeton.mean_error, r.plain.princeton.mean_error);
}

}  // namespace
}  // namespace gics
