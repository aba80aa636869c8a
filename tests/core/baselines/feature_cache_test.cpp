// SPDX-License-Identifier: MIT
// The descriptor row cache returns what a computation returns, recomputes what is damaged or
// stale, and keys entries by mesh, descriptor and method.
#include "gics/core/baselines/feature_cache.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/procedural.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace gics {
namespace {

TEST(FeatureCache, SecondCallHitsAndEqualsTheComputation) {
  const Mesh torus = procedural::torus(2.0, 0.8, 24, 10);
  const HeatSolver solver(torus);
  const auto cache = test::temp_dir() / "cache";
  const auto gics = make_descriptor("gics:x2");
  bool cached = true;
  const FeatureMatrix first = cached_features(*gics, solver, cache, 0, {}, &cached);
  EXPECT_FALSE(cached);
  EXPECT_EQ(first, gics->compute(torus, {}, {.solver = &solver}));
  const FeatureMatrix second = cached_features(*gics, solver, cache, 0, {}, &cached);
  EXPECT_TRUE(cached);
  EXPECT_EQ(second, first);
  EXPECT_TRUE(std::filesystem::exists(feature_cache_path(cache, torus, *gics, Method::heat)));
}

TEST(FeatureCache, KeysAndDamagedEntries) {
  const Mesh torus = procedural::torus(2.0, 0.8, 24, 10);
  const Mesh other = procedural::torus(2.0, 0.7, 24, 10);
  const auto cache = test::temp_dir() / "cache";
  const auto x2 = make_descriptor("gics:x2"), x4 = make_descriptor("gics:x4");
  EXPECT_NE(feature_cache_path(cache, torus, *x2, Method::heat),
            feature_cache_path(cache, torus, *x4, Method::heat));
  EXPECT_NE(feature_cache_path(cache, torus, *x2, Method::heat),
            feature_cache_path(cache, torus, *x2, Method::exact));
  EXPECT_NE(feature_cache_path(cache, torus, *x2, Method::heat),
            feature_cache_path(cache, other, *x2, Method::heat));

  const HeatSolver solver(torus);
  const FeatureMatrix rows = cached_features(*x2, solver, cache);
  const auto path = feature_cache_path(cache, torus, *x2, Method::heat);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);  // a torn write
  bool cached = true;
  EXPECT_EQ(cached_features(*x2, solver, cache, 0, {}, &cached), rows);
  EXPECT_FALSE(cached);
  EXPECT_EQ(cached_features(*x2, solver, {}, 0, {}, &cached), rows) << "no cache folder";
  EXPECT_FALSE(cached);
}

TEST(FeatureCache, AnEntryThatIsAFolderOrOverflowsIsRecomputed) {
  const Mesh torus = procedural::torus(2.0, 0.8, 24, 10);
  const HeatSolver solver(torus);
  const auto cache = test::temp_dir() / "cache";
  const auto x2 = make_descriptor("gics:x2");
  const FeatureMatrix rows = cached_features(*x2, solver, cache);
  const auto path = feature_cache_path(cache, torus, *x2, Method::heat);
  std::string header =
      "{'descr': '<f4', 'fortran_order': False, 'shape': (4611686018427387904, 4), }";
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header += '\n';
  std::ofstream(path, std::ios::binary)
      << std::string("\x93NUMPY\x01\x00", 8) << static_cast<char>(header.size()) << '\0' << header;
  bool cached = true;
  EXPECT_EQ(cached_features(*x2, solver, cache, 0, {}, &cached), rows);
  EXPECT_FALSE(cached);
  std::filesystem::remove(path);
  std::filesystem::create_directory(path);
  EXPECT_EQ(cached_features(*x2, solver, cache, 0, {}, &cached), rows);
  EXPECT_FALSE(cached);
  EXPECT_TRUE(std::filesystem::is_regular_file(path)) << "the empty folder was not replaced";
}

}  // namespace
}  // namespace gics
