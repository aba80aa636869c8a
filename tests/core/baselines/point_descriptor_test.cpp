// SPDX-License-Identifier: MIT
// Point descriptors: WKS and HKS invariant under rigid motion and uniform scaling, HOG a
// probability histogram, Tevs lengths 2πr on a plane, the GICS adapter equal to
// compute_descriptors(), distances zero on equal rows and symmetric, cancellation, names.
#include "gics/core/baselines/point_descriptor.h"
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace gics {
namespace {

std::span<const float> row(const FeatureMatrix& m, Eigen::Index i) {
  return {m.row(i).data(), static_cast<size_t>(m.cols())};
}

/// Exact geodesics of a flat mesh: Euclidean distance from a vertex source.
class EuclideanSolver final : public GeodesicSolver {
 public:
  explicit EuclideanSolver(const Mesh& mesh) : GeodesicSolver(mesh) {}
  Method method() const override { return Method::exact; }
  DistanceField solve(const Source& source) const override {
    const Eigen::RowVector3d p = mesh().V().row(std::get<int>(source.elements.at(0)));
    return {(mesh().V().rowwise() - p).rowwise().norm(), Method::exact};
  }
};

/// An irregular planar patch (no symmetry, so no repeated eigenvalues) and a rotated,
/// translated, 3.5× scaled copy. Rotation invariance also guards against edge lengths from
/// one coordinate only (the bug of Aubry's published script).
class SpectralInvarianceTest : public ::testing::Test {
 protected:
  Mesh a_ = procedural::plane_patch(1.0, 1.37, 20, 24, 0.3, 7);
  Mesh b_ = moved(a_);

  static Mesh moved(const Mesh& m) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
    Eigen::MatrixX3d V = (m.V() * R.transpose() * 3.5).rowwise() + Eigen::RowVector3d(4, -2, 9);
    return make_mesh(V, m.F());
  }

  void expect_invariant(const Descriptor& d) const {
    const FeatureMatrix fa = d.compute(a_), fb = d.compute(b_);
    ASSERT_EQ(fa.rows(), a_.n_vertices());
    ASSERT_EQ(fa.cols(), d.dimensions());
    const double relative =
        (fa - fb).cwiseAbs().maxCoeff() / static_cast<double>(fa.cwiseAbs().maxCoeff());
    EXPECT_LT(relative, 1e-4) << d.name();
    // Distinct vertices are told apart far more than the copies differ.
    EXPECT_LT(d.distance(row(fa, 10), row(fb, 10)), 1e-2 * d.distance(row(fa, 10), row(fa, 200)));
  }
};

TEST_F(SpectralInvarianceTest, WksUnderRigidMotionAndScaling) {
  expect_invariant(*make_wks());
}
TEST_F(SpectralInvarianceTest, HksUnderRigidMotionAndScaling) {
  expect_invariant(*make_hks());
}

TEST(SpectralDescriptors, AreaWeightedSumsFollowFromOrthonormality) {
  // Σ_x A(x) φ_k(x)² = 1 on the unit-area mesh, so Σ_x A(x) WKS(x, e) = 1 for every energy
  // (the weights of each energy sum to 1) and Σ_x A(x) HKS(x, t) = 1 − 1/Σ_k exp(−λ_k t) < 1.
  const Mesh m = procedural::plane_patch(1.0, 1.37, 16, 18, 0.3, 9);
  const Eigen::VectorXd a = m.vertex_areas() / m.total_area();
  const Eigen::RowVectorXd wks = a.transpose() * make_wks()->compute(m).cast<double>();
  EXPECT_LT((wks.array() - 1.0).abs().maxCoeff(), 1e-5);
  const Eigen::RowVectorXd hks = a.transpose() * make_hks()->compute(m).cast<double>();
  EXPECT_LT(hks.maxCoeff(), 1.0);
  EXPECT_GT(hks.minCoeff(), 0.0);
  for (Eigen::Index j = 1; j < hks.size(); ++j) EXPECT_LT(hks[j], hks[j - 1]);  // t ascends
}

TEST(SpectralDescriptors, WksRowsArePositiveAndDistancesBehave) {
  const Mesh m = procedural::plane_patch(1.0, 1.37, 12, 14, 0.3, 5);
  for (const auto& d : {make_wks(), make_hks()}) {
    const FeatureMatrix f = d->compute(m, std::vector<int>{3, 50, 3});
    ASSERT_EQ(f.rows(), 3);
    EXPECT_GT(f.minCoeff(), 0.0f) << d->name();
    EXPECT_EQ(f.row(0), f.row(2));
    EXPECT_EQ(d->distance(row(f, 0), row(f, 2)), 0.0);
    EXPECT_GT(d->distance(row(f, 0), row(f, 1)), 0.0);
    EXPECT_EQ(d->distance(row(f, 0), row(f, 1)), d->distance(row(f, 1), row(f, 0)));
  }
}

TEST(HogDescriptor, HistogramsAreAreaWeightedProbabilities) {
  const Mesh m = procedural::torus(2.0, 0.8, 24, 12);
  const DijkstraSolver solver(m);
  const auto hog = make_hog();
  const FeatureMatrix f = hog->compute(m, {}, {.solver = &solver});
  ASSERT_EQ(f.cols(), 100);
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    EXPECT_NEAR(f.row(i).cast<double>().sum(), 1.0, 1e-5);
    EXPECT_GE(f.row(i).minCoeff(), 0.0f);
  }
  // The torus is symmetric under rotation about its axis: vertex j·24 + i matches j·24 + i';
  // 144 is on the inner equator, 0 on the outer one.
  EXPECT_LT(hog->distance(row(f, 0), row(f, 12)), 1e-6);
  EXPECT_EQ(hog->distance(row(f, 0), row(f, 0)), 0.0);
  EXPECT_GT(hog->distance(row(f, 0), row(f, 144)), 0.0);
  EXPECT_DOUBLE_EQ(hog->distance(row(f, 0), row(f, 144)), hog->distance(row(f, 144), row(f, 0)));
  // χ² is at most 1 for probability vectors.
  EXPECT_LE(hog->distance(row(f, 0), row(f, 144)), 1.0);
}

TEST(HogDescriptor, SameRowsForOneAndTwoThreads) {
  const Mesh m = procedural::icosphere(1.0, 2);
  const DijkstraSolver solver(m);
  const auto hog = make_hog();
  EXPECT_EQ(hog->compute(m, {}, {.solver = &solver, .threads = 1}),
            hog->compute(m, {}, {.solver = &solver, .threads = 2}));
}

TEST(TevsDescriptor, LengthsOnAPlaneAreCircumferences) {
  const Mesh m = procedural::plane_patch(2.0, 2.0, 160, 160);
  const EuclideanSolver solver(m);
  const int centre = 80 * 161 + 80;
  const auto tevs = make_tevs();
  const FeatureMatrix f = tevs->compute(m, std::vector<int>{centre}, {.solver = &solver});
  ASSERT_EQ(f.cols(), 16);
  const double R = 0.05 * 2.0, h = 2.0 / 160;
  for (int j = 1; j <= 16; ++j) {
    const double r = j * R / 16;
    if (r < 3 * h) continue;  // the chord error of the piecewise-linear field is O(h²/r)
    EXPECT_NEAR(f(0, j - 1) / (2 * std::numbers::pi * r), 1.0, 0.02) << "radius " << r;
  }
}

TEST(TevsDescriptor, AFixedRadiusOverridesTheBoundingBox) {
  const Mesh m = procedural::plane_patch(2.0, 2.0, 160, 160);
  const EuclideanSolver solver(m);
  const int centre = 80 * 161 + 80;
  const auto tevs = make_tevs({.radius = 0.5});
  const FeatureMatrix f = tevs->compute(m, std::vector<int>{centre}, {.solver = &solver});
  for (int j = 1; j <= 16; ++j) {
    const double r = j * 0.5 / 16;
    EXPECT_NEAR(f(0, j - 1) / (2 * std::numbers::pi * r), 1.0, 0.02) << "radius " << r;
  }
  EXPECT_THROW(make_tevs({.radius = -1.0}), InvalidArgument);
}

TEST(TevsDescriptor, DistanceIsZeroOnEqualRowsAndSymmetric) {
  const Mesh m = procedural::icosphere(1.0, 3);
  const DijkstraSolver solver(m);
  const auto tevs = make_tevs();
  const FeatureMatrix f = tevs->compute(m, std::vector<int>{0, 1, 0}, {.solver = &solver});
  EXPECT_EQ(tevs->distance(row(f, 0), row(f, 2)), 0.0);
  EXPECT_DOUBLE_EQ(tevs->distance(row(f, 0), row(f, 1)), tevs->distance(row(f, 1), row(f, 0)));
}

TEST(GicsDescriptor, RowsAndDistancesAreThoseOfComputeDescriptors) {
  const Mesh m = procedural::torus(2.0, 0.8, 20, 10);
  const DijkstraSolver solver(m);
  const auto gics = make_descriptor("gics:x2");
  EXPECT_EQ(gics->name(), "gics:x2");
  ASSERT_EQ(gics->dimensions(), 101);
  const std::vector<int> vertices = {17, 4, 99};
  const FeatureMatrix f = gics->compute(m, vertices, {.solver = &solver});
  SignatureOptions options;
  options.sampling = Sampling::power(2.0);
  const Descriptors d = compute_descriptors(solver, vertices, {.signature = options});
  // d is sorted: 4, 17, 99.
  const int order[3] = {1, 0, 2};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(f.row(i).head(100), d.lengths.row(order[i]));
    EXPECT_EQ(f(i, 100), static_cast<float>(d.dmax[order[i]]));
  }
  const double expected = signature_distance(d.signature(1), d.signature(0));
  EXPECT_NEAR(gics->distance(row(f, 0), row(f, 1)), expected, 1e-6 * expected);
  EXPECT_EQ(gics->distance(row(f, 2), row(f, 2)), 0.0);
}

TEST(PointDescriptor, CancelThrowsCancelled) {
  const Mesh m = procedural::icosphere(1.0, 2);
  const DijkstraSolver solver(m);
  const auto stop = [](double) { return false; };
  for (const char* name : {"wks", "hks", "hog", "tevs", "gics"})
    EXPECT_THROW(make_descriptor(name)->compute(m, {}, {.solver = &solver, .progress = stop}),
                 Cancelled)
        << name;
}

TEST(PointDescriptor, NamesAndBadInput) {
  EXPECT_EQ(make_descriptor("wks")->name(), "wks");
  EXPECT_EQ(make_descriptor("gics")->name(), "gics:x4");
  EXPECT_EQ(make_descriptor("gics:x")->name(), "gics:x");
  EXPECT_EQ(make_descriptor("tevs")->dimensions(), 16);
  EXPECT_THROW(make_descriptor("sift"), InvalidArgument);
  EXPECT_THROW(make_descriptor("gics:x-1"), InvalidArgument);
  const Mesh m = procedural::icosphere(1.0, 1);
  const Mesh other = procedural::icosphere(1.0, 1);
  const DijkstraSolver solver(other);
  EXPECT_THROW(make_hog()->compute(m, {}, {.solver = &solver}), InvalidArgument);
  EXPECT_THROW(make_hog()->compute(m, std::vector<int>{m.n_vertices()}), InvalidArgument);
}

}  // namespace
}  // namespace gics
