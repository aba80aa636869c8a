// SPDX-License-Identifier: MIT
// The descriptor cache, end to end through `gics distance-map`: an entry that fails validation
// in any way is recomputed and replaced, never fatal, and the temporaries that killed writers
// left are removed when the cache is opened.
#include "gics/core/mesh/procedural.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace gics {
namespace {

namespace fs = std::filesystem;
using test::run_command;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

class CliCache : public ::testing::Test {
 protected:
  fs::path mesh_ = test::write_temp_mesh("torus.off", procedural::torus(2.0, 0.8, 24, 10));
  fs::path cache_ = test::temp_dir() / "cache";
  fs::path out_ = test::temp_dir() / "out";

  void SetUp() override { fs::create_directories(out_); }

  /// distance-map onto the torus itself; returns its exit code, stderr in `err`.
  int distance_map(std::string* err = nullptr) {
    const auto r = run_command(test::cli_path().string() + " distance-map " + mesh_.string() +
                               " -s v:0 -t " + mesh_.string() + " -n 10 --out-dir " +
                               out_.string() + " --cache-dir " + cache_.string());
    if (err) *err = r.err;
    return r.exit_code;
  }

  /// The one cache entry (the .npy beside its .json).
  fs::path entry() const {
    for (const auto& e : fs::directory_iterator(cache_))
      if (e.path().extension() == ".npy" && e.path().filename().string()[0] != '.') return e.path();
    return {};
  }
};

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

TEST_F(CliCache, AnEntryThatFailsValidationIsRecomputedAndReplaced) {
  ASSERT_EQ(distance_map(), 0);
  const fs::path npy = entry();
  ASSERT_FALSE(npy.empty());
  const std::string good = slurp(npy);
  const std::string map = slurp(out_ / "torus.npy");
  const std::vector<std::pair<std::string, std::function<void()>>> damages = {
      {"a header claiming shape (2^62, 4)",
       [&] {
         std::ofstream(npy, std::ios::binary) << npy_header("<f4", "(4611686018427387904, 4)");
       }},
      {"another dtype",
       [&] { std::ofstream(npy, std::ios::binary) << npy_header("<i8", "(240, 10)"); }},
      {"truncated", [&] { std::ofstream(npy, std::ios::binary) << good.substr(0, 200); }},
      {"a folder in its place",
       [&] {
         fs::remove(npy);
         fs::create_directory(npy);
       }},
  };
  for (const auto& [what, damage] : damages) {
    damage();
    std::string err;
    EXPECT_EQ(distance_map(&err), 0) << what << ": " << err;  // exit 3 before
    EXPECT_EQ(slurp(out_ / "torus.npy"), map) << what;
    EXPECT_EQ(slurp(npy), good) << what << ": the entry was not replaced";
  }
}

TEST_F(CliCache, TheTemporariesOfKilledWritersAreRemovedWhenTheCacheIsOpened) {
  fs::create_directories(cache_);
  // What a SIGKILL during a cache write leaves: an unlocked temporary, last written long ago.
  const fs::path stale = cache_ / ".d4f98c11f452c904-eca953444d632d19.npy.tmp-0badf00d";
  std::ofstream(stale) << "half of a matrix";
  fs::last_write_time(stale, fs::file_time_type::clock::now() - std::chrono::hours(1));
  // One written a moment ago may belong to a writer that has not locked it yet: kept.
  const fs::path recent = cache_ / ".other.npy.tmp-00c0ffee";
  std::ofstream(recent) << "just begun";
  ASSERT_EQ(distance_map(), 0);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(recent));
  EXPECT_FALSE(entry().empty());
}

}  // namespace
}  // namespace gics
