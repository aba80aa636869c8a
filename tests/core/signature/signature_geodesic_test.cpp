// SPDX-License-Identifier: MIT
// Signatures on real geodesic fields: the torus's split and merge events (the paper's
// Figure 2), invariance under rigid motion and bending, and matching across TOSCA poses.
#include "gics/core/geodesic/fmm_solver.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/descriptors.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace gics {
namespace {

TEST(SignatureGeodesic, TorusContourSplitsThenMerges) {
  // From a point on the outer equator the geodesic circle first is one loop, splits in two when
  // it wraps around the tube, and merges again on the far side of the hole.
  const Mesh torus = procedural::torus(3.0, 1.0, 120, 40);
  const FmmSolver solver(torus);
  const Signature s =
      signature(solver, Source::vertex(0), {.samples = 200, .sampling = Sampling::power(1)});
  int first_split = -1, merge_after = -1;
  for (int i = 0; i < 199; ++i) {
    if (first_split < 0 && s.components[i] == 2) first_split = i;
    if (first_split >= 0 && i > first_split && s.components[i] == 1) {
      merge_after = i;
      break;
    }
  }
  EXPECT_EQ(s.components[5], 1);
  ASSERT_GE(first_split, 0) << "never split";
  ASSERT_GE(merge_after, 0) << "never merged again";
  // The split happens once the circle wraps the tube: at about half the tube's circumference.
  EXPECT_NEAR(s.radii[first_split], 3.14159, 0.5);
}

TEST(SignatureGeodesic, InvariantUnderRigidMotion) {
  const Mesh m = procedural::icosphere(1.0, 4);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.2).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d V =
      ((m.V() * R.transpose()) * 2.0).rowwise() + Eigen::RowVector3d(1, 2, 3);
  const Mesh moved = make_mesh(V, m.F());
  // A rigid motion with uniform scale 2: lengths and radii double, the shape of l(r) is kept.
  const Signature a = signature(HeatSolver(m), Source::vertex(17), {.normalized = true});
  const Signature b = signature(HeatSolver(moved), Source::vertex(17), {.normalized = true});
  EXPECT_LT((a.lengths - b.lengths).cwiseAbs().maxCoeff(), 1e-6 * a.lengths.maxCoeff());
  const Mesh turned =
      make_mesh((m.V() * R.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3), m.F());
  const Signature c = signature(HeatSolver(turned), Source::vertex(17));
  const Signature d = signature(HeatSolver(m), Source::vertex(17));
  EXPECT_LT((c.lengths - d.lengths).cwiseAbs().maxCoeff(), 1e-8 * d.lengths.maxCoeff());
}

TEST(SignatureGeodesic, InvariantUnderIsometricBending) {
  const Mesh flat = procedural::plane_patch(6.0, 1.5, 120, 30);
  const Mesh bent = procedural::bent_strip(6.0, 1.5, 120, 30, 4.0);
  const int v = 15 * 121 + 20;  // row 15, column 20
  const SignatureOptions o{.samples = 50, .sampling = Sampling::power(2)};
  const Signature a = signature(FmmSolver(flat), Source::vertex(v), o);
  const Signature b = signature(FmmSolver(bent), Source::vertex(v), o);
  EXPECT_NEAR(b.dmax, a.dmax, 0.01 * a.dmax);
  EXPECT_LT((a.lengths - b.lengths).cwiseAbs().maxCoeff(), 0.02 * a.lengths.maxCoeff());
  // ... and much closer than the signature of another point of the same strip.
  const Signature other = signature(FmmSolver(flat), Source::vertex(15 * 121 + 60), o);
  EXPECT_LT(signature_distance(a, b), 0.25 * signature_distance(a, other));
}

TEST(SignatureGeodesic, DescriptorsThroughBatchedHeatAreThreadIndependent) {
  const Mesh m = procedural::torus(2.0, 0.7, 40, 16);
  const HeatSolver solver(m);
  const Descriptors one = compute_descriptors(solver, {}, {.threads = 1, .batch = 8});
  const Descriptors two = compute_descriptors(solver, {}, {.threads = 2, .batch = 32});
  EXPECT_EQ(one.lengths, two.lengths);
  EXPECT_EQ(one.dmax, two.dmax);
  const Signature single = signature(solver, Source::vertex(123), {.components = false});
  EXPECT_EQ(one.lengths.row(123), single.lengths.transpose().cast<float>());
}

TEST(SignatureGeodesic, ToscaWolfPointsAreNearestTheirPartnerInAnotherPose) {
  GICS_REQUIRE_DATA();
  const Mesh a = load_mesh(test::data_dir() / "tosca_hires/wolf0.off").mesh;
  const Mesh b = load_mesh(test::data_dir() / "tosca_hires/wolf2.off").mesh;
  ASSERT_EQ(a.n_vertices(), 4344);
  ASSERT_EQ(b.n_vertices(), 4344);  // identity ground truth: vertex i matches vertex i
  const HeatSolver sa(a), sb(b);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, a.n_vertices() - 1);
  std::vector<int> queries, randoms;
  for (int k = 0; k < 60; ++k) {
    queries.push_back(pick(rng));
    randoms.push_back(pick(rng));
  }
  const Descriptors da = compute_descriptors(sa, queries);
  std::vector<int> wanted = queries;
  wanted.insert(wanted.end(), randoms.begin(), randoms.end());
  const Descriptors db = compute_descriptors(sb, wanted);
  const auto row = [](const Descriptors& d, int v) {
    return static_cast<Eigen::Index>(std::lower_bound(d.vertices.begin(), d.vertices.end(), v) -
                                     d.vertices.begin());
  };
  int nearer = 0;
  for (int k = 0; k < 60; ++k) {
    const Signature x = da.signature(row(da, queries[k]));
    const double to_partner = signature_distance(x, db.signature(row(db, queries[k])));
    const double to_random = signature_distance(x, db.signature(row(db, randoms[k])));
    nearer += to_partner < to_random;
  }
  EXPECT_GE(nearer, 51) << "of 60";  // "most points": at least 85%
}

}  // namespace
}  // namespace gics
