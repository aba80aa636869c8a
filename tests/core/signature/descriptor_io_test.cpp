// SPDX-License-Identifier: MIT
// Descriptor files round-trip, are readable as plain .npy, refuse damage, and serve as a cache.
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace gics {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class DescriptorIo : public ::testing::Test {
 protected:
  Mesh mesh_ = procedural::icosphere(1.0, 2);
  DijkstraSolver solver_{mesh_};
  Descriptors d_ =
      compute_descriptors(solver_, std::vector<int>{1, 7, 30}, {.signature = {.samples = 20}});
};

TEST_F(DescriptorIo, RoundTrips) {
  const auto path = test::temp_dir() / "d.npy";
  save_descriptors(path, d_);
  const Descriptors back = load_descriptors(path);
  EXPECT_EQ(back.vertices, d_.vertices);
  EXPECT_EQ(back.lengths, d_.lengths);
  EXPECT_EQ(back.dmax, d_.dmax);
  EXPECT_EQ(back.unit_radii, d_.unit_radii);
  EXPECT_EQ(back.mesh_checksum, mesh_.checksum());
  EXPECT_EQ(back.method, Method::dijkstra);
  EXPECT_EQ(back.options.samples, 20);
  EXPECT_EQ(back.options.sampling.name, "x4");
}

TEST_F(DescriptorIo, TheMatrixIsAPlainNpyFile) {
  const auto path = test::temp_dir() / "d.npy";
  save_descriptors(path, d_);
  const std::string bytes = slurp(path);
  ASSERT_EQ(bytes.compare(0, 6, "\x93NUMPY"), 0);
  const size_t header =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_EQ((10 + header) % 64, 0u);
  const std::string dict = bytes.substr(10, header);
  EXPECT_NE(dict.find("'descr': '<f4'"), std::string::npos) << dict;
  EXPECT_NE(dict.find("'fortran_order': False"), std::string::npos) << dict;
  EXPECT_NE(dict.find("'shape': (3, 20)"), std::string::npos) << dict;
  EXPECT_EQ(bytes.size(), 10 + header + 3 * 20 * sizeof(float));
  float first = 0;
  std::memcpy(&first, bytes.data() + 10 + header, sizeof first);
  EXPECT_EQ(first, d_.lengths(0, 0));
}

TEST_F(DescriptorIo, RefusesDamagedOrMismatchedPairs) {
  const auto path = test::temp_dir() / "d.npy";
  save_descriptors(path, d_);
  std::string bytes = slurp(path);
  bytes[bytes.size() - 1] ^= 0x40;  // one float changed: the sidecar's checksum no longer holds
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_THROW(load_descriptors(path), FormatError);
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() - 8);
  EXPECT_THROW(load_descriptors(path), FormatError);
  std::filesystem::remove(sidecar_path(path));
  EXPECT_THROW(load_descriptors(path), IoError);
  EXPECT_THROW(save_descriptors(test::temp_dir() / "d.csv", d_), InvalidArgument);
}

TEST_F(DescriptorIo, CacheIsReusedAndKeyedByMeshAndOptions) {
  const auto cache = test::temp_dir() / "cache";
  int calls = 0;
  DescriptorOptions o{.signature = {.samples = 10},
                      .progress = [&](double) { return ++calls > 0; }};
  const Descriptors first = cached_descriptors(solver_, o, cache);
  EXPECT_GT(calls, 0);
  const auto path = descriptor_cache_path(cache, mesh_, o.signature, Method::dijkstra);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_TRUE(descriptors_match(first, mesh_, o.signature, Method::dijkstra));

  calls = 0;
  const Descriptors again = cached_descriptors(solver_, o, cache);
  EXPECT_EQ(calls, 0) << "recomputed although the cache matched";
  EXPECT_EQ(again.lengths, first.lengths);

  // Other options, or another mesh, never hit this entry.
  SignatureOptions other = o.signature;
  other.samples = 11;
  EXPECT_NE(descriptor_cache_path(cache, mesh_, other, Method::dijkstra), path);
  EXPECT_NE(descriptor_cache_path(cache, mesh_, o.signature, Method::heat), path);
  const Mesh bigger = procedural::icosphere(1.1, 2);
  EXPECT_NE(descriptor_cache_path(cache, bigger, o.signature, Method::dijkstra), path);
  EXPECT_FALSE(descriptors_match(first, bigger, o.signature, Method::dijkstra));

  // A damaged entry is recomputed and replaced.
  std::ofstream(path, std::ios::binary) << "garbage";
  calls = 0;
  EXPECT_EQ(cached_descriptors(solver_, o, cache).lengths, first.lengths);
  EXPECT_GT(calls, 0);
}

/// An .npy 1.0 header for `descr` data of `shape`, without data.
std::string npy_header(const std::string& descr, const std::string& shape) {
  std::string h = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  h.append(64 - (10 + h.size() + 1) % 64, ' ');
  h.push_back('\n');
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  bytes += static_cast<char>(h.size() & 0xffu);
  bytes += static_cast<char>(h.size() >> 8);
  return bytes + h;
}

TEST_F(DescriptorIo, ACacheEntryThatFailsValidationInAnyWayIsRecomputed) {
  const auto cache = test::temp_dir() / "cache";
  const DescriptorOptions o{.signature = {.samples = 10}};
  const Descriptors fresh = cached_descriptors(solver_, o, cache);
  const auto path = descriptor_cache_path(cache, mesh_, o.signature, Method::dijkstra);
  const std::string good = slurp(path);
  namespace fs = std::filesystem;
  const std::vector<std::pair<std::string, std::function<void()>>> damages = {
      {"a shape whose bytes overflow",
       [&] {
         std::ofstream(path, std::ios::binary) << npy_header("<f4", "(4611686018427387904, 4)");
       }},
      {"another dtype",
       [&] { std::ofstream(path, std::ios::binary) << npy_header("<f8", "(1, 10)"); }},
      {"truncated",
       [&] { std::ofstream(path, std::ios::binary) << good.substr(0, good.size() / 2); }},
      {"an empty folder",
       [&] {
         fs::remove(path);
         fs::create_directory(path);
       }},
      {"a sidecar that is a folder",
       [&] {
         fs::remove(sidecar_path(path));
         fs::create_directory(sidecar_path(path));
       }},
  };
  for (const auto& [what, damage] : damages) {
    damage();
    Descriptors d;
    ASSERT_NO_THROW(d = cached_descriptors(solver_, o, cache)) << what;
    EXPECT_EQ(d.lengths, fresh.lengths) << what;
    EXPECT_EQ(load_descriptors(path).lengths, fresh.lengths) << what << ": not replaced";
  }
  // A folder with files in it is left alone: recomputed, not cached, never fatal.
  fs::remove(path);
  fs::create_directories(path / "inside");
  EXPECT_EQ(cached_descriptors(solver_, o, cache).lengths, fresh.lengths);
  EXPECT_TRUE(fs::is_directory(path / "inside"));
}

TEST_F(DescriptorIo, OpeningTheCacheRemovesTheTemporariesOfKilledWriters) {
  const auto cache = test::temp_dir() / "cache";
  std::filesystem::create_directories(cache);
  const auto stale = cache / ".d.npy.tmp-0badf00d";
  std::ofstream(stale) << "half a matrix";
  std::filesystem::last_write_time(
      stale, std::filesystem::file_time_type::clock::now() - std::chrono::hours(1));
  cached_descriptors(solver_, {.signature = {.samples = 10}}, cache);
  EXPECT_FALSE(std::filesystem::exists(stale));
}

}  // namespace
}  // namespace gics
