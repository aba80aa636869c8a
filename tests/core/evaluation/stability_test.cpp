// SPDX-License-Identifier: MIT
// Stability under decimation: zero for a mesh against itself, normalized distances within
// [0, 1] for the bounded descriptors, and bad maps refused.
#include "gics/core/evaluation/stability.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/decimation.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <numeric>

namespace gics {
namespace {

std::vector<int> identity(int n) {
  std::vector<int> ids(static_cast<size_t>(n));
  std::iota(ids.begin(), ids.end(), 0);
  return ids;
}

TEST(Stability, IdenticalMeshIsPerfectlyStable) {
  const Mesh torus = procedural::torus(2.0, 0.8, 30, 12);
  const HeatSolver solver(torus);
  for (const char* name : {"gics:x4", "wks", "hog"}) {
    const auto descriptor = make_descriptor(name);
    const StabilityResult r = stability(*descriptor, solver, solver, identity(torus.n_vertices()));
    EXPECT_EQ(r.distance.size(), torus.n_vertices()) << name;
    EXPECT_EQ(r.max, 0.0) << name;
    EXPECT_EQ(r.mean, 0.0) << name;
  }
}

TEST(Stability, DecimatedDistancesAreNormalizedByTheirBound) {
  const Mesh high = procedural::icosphere(1.0, 3);
  const Decimation d = decimate(high, 250);
  const HeatSolver high_solver(high), low_solver(d.mesh);
  const auto gics = make_descriptor("gics:x4");
  const auto wks = make_descriptor("wks");
  EXPECT_EQ(distance_bound(*gics), 100.0);
  EXPECT_EQ(distance_bound(*wks), 100.0);
  EXPECT_EQ(distance_bound(*make_descriptor("tevs")), 16.0);
  EXPECT_EQ(distance_bound(*make_descriptor("hog")), 1.0);
  for (const auto* descriptor : {gics.get(), wks.get()}) {
    const StabilityResult r = stability(*descriptor, high_solver, low_solver, d.vertex_map);
    EXPECT_GT(r.max, 0.0) << descriptor->name() << ": decimation changes the descriptor";
    EXPECT_LE(r.max, 1.0) << descriptor->name();
    EXPECT_GE(r.normalized.minCoeff(), 0.0) << descriptor->name();
    EXPECT_LE(r.mean, r.max);
    EXPECT_EQ(r.normalized, r.distance / r.bound);
  }
}

TEST(Stability, RefusesBadMaps) {
  const Mesh high = procedural::icosphere(1.0, 2);
  const HeatSolver solver(high);
  const auto gics = make_descriptor("gics:x2");
  EXPECT_THROW(stability(*gics, solver, solver, identity(5)), InvalidArgument);
  std::vector<int> map = identity(high.n_vertices());
  map[3] = high.n_vertices();
  EXPECT_THROW(stability(*gics, solver, solver, map), InvalidArgument);
}

}  // namespace
}  // namespace gics
