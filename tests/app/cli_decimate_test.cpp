// SPDX-License-Identifier: MIT
// `gics decimate` and `gics stability` end to end: the vertex count asked for, survivors at
// their original positions, a vertex map that pairs them, zero instability of a mesh against
// itself, and one-line errors.
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace gics {
namespace {

namespace fs = std::filesystem;
using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

fs::path spot() {
  return test::resources_dir() / "meshes" / "spot.obj";
}

TEST(CliDecimate, WritesTheMeshAndItsVertexMap) {
  const fs::path out = test::temp_dir() / "spot_500.off";
  const auto r =
      run_command(gics("decimate " + spot().string() + " --vertices 500 --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh high = load_mesh(spot()).mesh;
  const Mesh low = load_mesh(out).mesh;
  EXPECT_EQ(low.n_vertices(), 500);
  const fs::path vmap = test::temp_dir() / "spot_500.vmap";
  const std::vector<int> map = read_vts(vmap, high.n_vertices());
  ASSERT_EQ(map.size(), 500u);
  for (size_t k = 0; k < map.size(); ++k)
    EXPECT_EQ(low.V().row(static_cast<Eigen::Index>(k)), high.V().row(map[k])) << k;
}

TEST(CliStability, MeshAgainstItselfIsZeroAndDecimatedIsBounded) {
  // spot decimated twice (2930 -> 900 -> 400 vertices) keeps the test fast.
  const fs::path dir = test::temp_dir();
  const fs::path high = dir / "high.off", low = dir / "low.off";
  ASSERT_EQ(
      run_command(gics("decimate " + spot().string() + " -n 900 -o " + high.string())).exit_code,
      0);
  ASSERT_EQ(run_command(gics("decimate " + high.string() + " -n 400 -o " + low.string())).exit_code,
            0);
  fs::copy_file(high, dir / "same.off");  // no .vmap: paired by nearest vertex (identity)
  const fs::path out = dir / "stab";
  const auto r =
      run_command(gics("stability " + high.string() + " " + low.string() + " " +
                       (dir / "same.off").string() + " -d gics:x4 -d wks --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "stability.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["results"].size(), 2u);
  const auto& decimated = j["results"][0];
  const auto& same = j["results"][1];
  EXPECT_EQ(decimated["low_vertices"], 400);
  EXPECT_NE(decimated["map"].get<std::string>().find("low.vmap"), std::string::npos);
  EXPECT_EQ(same["map"], "nearest");
  for (const char* name : {"gics:x4", "wks"}) {
    EXPECT_EQ(same["descriptors"][name]["max"], 0.0) << name;
    const auto& d = decimated["descriptors"][name];
    EXPECT_GT(d["max"].get<double>(), 0.0) << name;
    EXPECT_LE(d["max"].get<double>(), 1.0) << name;
    EXPECT_LE(d["mean"].get<double>(), d["max"].get<double>()) << name;
    EXPECT_TRUE(fs::exists(out / d["per_vertex"].get<std::string>())) << name;
    EXPECT_EQ(fs::file_size(out / d["per_vertex"].get<std::string>()), 128u + 8u * 400u);
  }
}

TEST(CliDecimate, BadInputIsOneLineAndExitCodeOne) {
  const fs::path dir = test::temp_dir();
  const auto few =
      run_command(gics("decimate " + spot().string() + " -n 3 -o " + (dir / "x.off").string()));
  EXPECT_EQ(few.exit_code, 1);
  EXPECT_NE(few.err.find("at least 4"), std::string::npos) << few.err;
  const auto ext =
      run_command(gics("decimate " + spot().string() + " -n 100 -o " + (dir / "x.obj").string()));
  EXPECT_EQ(ext.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir / "x.obj"));

  // A vertex map that belongs to another mesh is refused, naming the file and line.
  const fs::path low = dir / "low.off";
  ASSERT_EQ(
      run_command(gics("decimate " + spot().string() + " -n 300 -o " + low.string())).exit_code, 0);
  {
    std::ofstream wrong(dir / "low.vmap");
    for (int k = 0; k < 300; ++k) wrong << 2930 - k << '\n';
  }
  const auto r = run_command(gics("stability " + spot().string() + " " + low.string() +
                                  " -d hog --out " + (dir / "s").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("low.vmap:"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

}  // namespace
}  // namespace gics
