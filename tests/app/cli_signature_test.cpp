// SPDX-License-Identifier: MIT
// `gics signature`, `descriptors`, `distance-map` and `isocontours` end to end.
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/signature/descriptor_io.h"
#include "gics/core/signature/isocontour.h"
#include "gics/core/signature/signature.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace gics {
namespace {

using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

/// A small torus written as OFF into the test folder.
std::filesystem::path torus_file(const std::string& name = "torus.off") {
  return test::write_temp_mesh(name, procedural::torus(2.0, 0.8, 36, 16));
}

TEST(CliSignature, CsvMatchesTheLibrary) {
  const auto mesh = torus_file();
  const auto r = run_command(gics("signature " + mesh.string() + " -s v:5 -n 30 --sampling x2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "radius,length,components");
  const Mesh m = load_mesh(mesh).mesh;
  // The default method of a single field is exact.
  const Signature s =
      signature(ExactSolver(m), Source::vertex(5), {.samples = 30, .sampling = Sampling::power(2)});
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(std::getline(lines, line));
    double radius = 0, length = 0;
    int components = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%d", &radius, &length, &components), 3) << line;
    EXPECT_DOUBLE_EQ(radius, s.radii[i]);
    EXPECT_DOUBLE_EQ(length, s.lengths[i]);
    EXPECT_EQ(components, s.components[i]);
  }
  EXPECT_FALSE(std::getline(lines, line));
}

TEST(CliSignature, JsonAndBadOptions) {
  const auto mesh = torus_file();
  const auto j =
      nlohmann::json::parse(run_command(gics("signature " + mesh.string() + " -s v:0 --json")).out);
  EXPECT_EQ(j["lengths"].size(), 100u);
  EXPECT_EQ(j["options"]["sampling"], "x4");
  EXPECT_EQ(j["options"]["method"], "exact");
  const auto bad = run_command(gics("signature " + mesh.string() + " -s v:0 --sampling x3"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("unknown function 'x3'"), std::string::npos) << bad.err;
  EXPECT_EQ(run_command(gics("signature " + mesh.string() + " -s v:99999")).exit_code, 1);
  EXPECT_EQ(run_command(gics("signature " + mesh.string() + " -s v:0 -n 0")).exit_code, 1);
}

TEST(CliDescriptors, WritesTheMatrixAndItsSidecar) {
  const auto mesh = torus_file();
  const auto out = test::temp_dir() / "d.npy";
  const auto r = run_command(
      gics("descriptors " + mesh.string() + " --vertices 0,3-5 -n 12 --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("100%"), std::string::npos) << "no progress shown: " << r.err;
  const Descriptors d = load_descriptors(out);
  EXPECT_EQ(d.vertices, (std::vector<int>{0, 3, 4, 5}));
  EXPECT_EQ(d.lengths.cols(), 12);
  const Mesh m = load_mesh(mesh).mesh;
  const Signature s = signature(HeatSolver(m), Source::vertex(4), {.samples = 12});
  EXPECT_EQ(d.lengths.row(2), s.lengths.transpose().cast<float>());
  const auto bad = run_command(gics("descriptors " + mesh.string() + " --vertices 2-1 --out " +
                                    (test::temp_dir() / "e.npy").string()));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(test::temp_dir() / "e.npy"));
}

TEST(CliDistanceMap, OneFilePerTargetZeroAtTheSource) {
  const auto a = torus_file("a.off");
  const auto b = torus_file("b.off");
  const auto cache = test::temp_dir() / "cache";
  const auto r = run_command(gics("distance-map " + a.string() + " -s v:7 -t " + a.string() + " " +
                                  b.string() + " -n 20 --out-dir " + test::temp_dir().string() +
                                  " --cache-dir " + cache.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"a.npy", "b.npy"}) {
    std::ifstream in(test::temp_dir() / name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t header =
        static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    ASSERT_EQ(bytes.size(), 10 + header + 8 * 576u) << name;
    double at_source = -1;
    std::memcpy(&at_source, bytes.data() + 10 + header + 8 * 7, sizeof at_source);
    EXPECT_EQ(at_source, 0.0) << name;  // the same shape: the source's own signature
  }
  EXPECT_FALSE(std::filesystem::is_empty(cache));
  const auto twice = run_command(
      gics("distance-map " + a.string() + " -s v:7 -t " + a.string() + " " + a.string()));
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_NE(twice.err.find("collide"), std::string::npos) << twice.err;
}

TEST(CliDistanceMap, ASampledMapIsExactAroundItsBestMatch) {
  // 40 samples of the 576 vertices: the source's own vertex lies in a refined cell (its row is
  // at distance 0, so its nearest sample is among the best), hence 0 there and the minimum.
  const auto a = torus_file("a.off");
  const auto out = test::temp_dir() / "sampled";
  std::filesystem::create_directories(out);
  const auto r = run_command(gics("distance-map " + a.string() + " -s v:7 -t " + a.string() +
                                  " -n 20 --map-samples 40 --out-dir " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("sampled map from 40 of 576 vertices"), std::string::npos) << r.err;
  std::ifstream in(out / "a.npy", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t header =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  ASSERT_EQ(bytes.size(), 10 + header + 8 * 576u);
  std::vector<double> map(576);
  std::memcpy(map.data(), bytes.data() + 10 + header, 8 * map.size());
  EXPECT_EQ(map[7], 0.0);
  EXPECT_EQ(*std::min_element(map.begin(), map.end()), 0.0);
  for (const double d : map) EXPECT_TRUE(std::isfinite(d) && d >= 0.0);
  const auto bad = run_command(gics("distance-map " + a.string() + " -s v:7 -t " + a.string() +
                                    " --map-samples lots --out-dir " + out.string()));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--map-samples"), std::string::npos) << bad.err;
}

TEST(CliIsocontours, WritesObjAndPlyCurves) {
  const auto mesh = torus_file();
  const auto obj = test::temp_dir() / "c.obj";
  ASSERT_EQ(run_command(gics("isocontours " + mesh.string() + " -s v:0 -r 1.0 -o " + obj.string()))
                .exit_code,
            0);
  std::ifstream in(obj);
  int v = 0, l = 0;
  for (std::string line; std::getline(in, line);) {
    v += line.rfind("v ", 0) == 0;
    l += line.rfind("l ", 0) == 0;
  }
  const Mesh m = load_mesh(mesh).mesh;
  const Isocontours c = isocontours(m, ExactSolver(m).solve(Source::vertex(0)).values, 1.0);
  EXPECT_EQ(l, c.components());
  EXPECT_GT(v, 10);
  // By default the exact curves: the linear level set's crossings with 8 segments per face (the
  // core test checks that their points lie on the exact level set); --linear writes the
  // piecewise-linear one itself.
  std::size_t crossings = 0;
  for (const IsoCurve& curve : c.curves) crossings += curve.points.size();
  EXPECT_EQ(static_cast<std::size_t>(v), 8 * crossings);
  const auto count_vertices = [](const std::filesystem::path& file) {
    std::ifstream lines(file);
    int n = 0;
    for (std::string line; std::getline(lines, line);) n += line.rfind("v ", 0) == 0;
    return n;
  };
  const auto linear = test::temp_dir() / "linear.obj";
  ASSERT_EQ(run_command(gics("isocontours " + mesh.string() + " -s v:0 -r 1.0 --linear -o " +
                             linear.string()))
                .exit_code,
            0);
  EXPECT_EQ(static_cast<std::size_t>(count_vertices(linear)), crossings);
  ASSERT_EQ(run_command(gics("isocontours " + mesh.string() + " -s v:0 -r 1.0 --subdivide 3 -o " +
                             linear.string()))
                .exit_code,
            0);
  EXPECT_EQ(static_cast<std::size_t>(count_vertices(linear)), 3 * crossings);
  const auto ply = test::temp_dir() / "c.ply";
  ASSERT_EQ(run_command(gics("isocontours " + mesh.string() + " -s v:0 -r 1.0 -o " + ply.string()))
                .exit_code,
            0);
  const auto bad = test::temp_dir() / "c.txt";
  EXPECT_EQ(run_command(gics("isocontours " + mesh.string() + " -s v:0 -r 1.0 -o " + bad.string()))
                .exit_code,
            1);
  EXPECT_FALSE(std::filesystem::exists(bad));
  // a NaN radius: one line, exit 1, no file (it was an empty file and exit 0)
  const auto nan_obj = test::temp_dir() / "nan.obj";
  const auto r =
      run_command(gics("isocontours " + mesh.string() + " -s v:0 -r nan -o " + nan_obj.string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("finite"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(nan_obj));
}

}  // namespace
}  // namespace gics
