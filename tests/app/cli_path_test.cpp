// SPDX-License-Identifier: MIT
// `gics path` end to end: a .poly path is a source whose field vanishes along it, the .json
// length is the exact distance, and bad targets fail with one line and write nothing.
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gics {
namespace {

namespace fs = std::filesystem;
using test::run_command;

constexpr int kN = 8;  // cells per side of the test plane

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

/// An OFF file of a kN × kN grid on [0, 1]², each cell cut along the diagonal from (i, j) to
/// (i+1, j+1): the main diagonal runs through vertices 0, kN+2, 2(kN+2), ...
fs::path grid_off() {
  const fs::path path = test::temp_dir() / "grid.off";
  if (fs::exists(path)) return path;
  std::ostringstream off;
  off << "OFF\n" << (kN + 1) * (kN + 1) << ' ' << 2 * kN * kN << " 0\n";
  for (int j = 0; j <= kN; ++j)
    for (int i = 0; i <= kN; ++i) off << double(i) / kN << ' ' << double(j) / kN << " 0\n";
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      const int a = j * (kN + 1) + i, b = a + 1, c = b + kN + 1, d = a + kN + 1;
      off << "3 " << a << ' ' << b << ' ' << c << "\n3 " << a << ' ' << c << ' ' << d << '\n';
    }
  return test::write_temp_file("grid.off", off.str());
}

fs::path torus() {
  const fs::path path = test::temp_dir() / "torus.off";
  if (!fs::exists(path)) test::write_temp_mesh("torus.off", procedural::torus(2.0, 0.8, 24, 10));
  return path;
}

/// Two triangles far apart: vertices 0-2 and 3-5 are different components.
fs::path two_islands() {
  return test::write_temp_file("islands.off",
                               "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n"
                               "3 0 1 2\n3 3 4 5\n");
}

std::vector<double> parse_lines(const std::string& text) {
  std::vector<double> values;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) values.push_back(std::stod(line));
  return values;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

/// The run failed with exit 1, one "gics: error:" line (the last of stderr: a progress bar
/// may precede it) that mentions `expected`, and `out` was not written.
void expect_refused(const std::string& args, const std::string& expected, const fs::path& out) {
  const auto r = run_command(gics(args));
  EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
  const std::vector<std::string> lines = lines_of(r.err);
  ASSERT_FALSE(lines.empty()) << args;
  EXPECT_EQ(lines.back().rfind("gics: error: ", 0), 0u) << r.err;
  EXPECT_NE(lines.back().find(expected), std::string::npos) << r.err;
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) { return l.starts_with("gics:"); }),
            1)
      << r.err;
  EXPECT_EQ(r.out, "") << args;
  EXPECT_FALSE(fs::exists(out)) << args;
}

TEST(CliPath, APolyPathIsASourceWhoseFieldVanishesAlongIt) {
  const fs::path poly = test::temp_dir() / "diagonal.poly";
  const int corner = (kN + 1) * (kN + 1) - 1;
  const auto r =
      run_command(gics("path " + grid_off().string() + " -s v:0 -t v:" + std::to_string(corner) +
                       " -o " + poly.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> summary = lines_of(r.out);
  ASSERT_EQ(summary.size(), 1u) << r.out;
  EXPECT_EQ(summary[0].rfind("v:" + std::to_string(corner) + ": length ", 0), 0u) << r.out;
  // Read back as a source, it starts at the source and ends at the target.
  const Mesh mesh = load_mesh(grid_off()).mesh;
  const Source s = parse_source("poly:" + poly.string(), mesh);
  const auto& points = std::get<SurfacePolyline>(s.elements.at(0)).points;
  EXPECT_LT((position(mesh, points.front()) - mesh.V().row(0).transpose()).norm(), 1e-12);
  EXPECT_LT((position(mesh, points.back()) - mesh.V().row(corner).transpose()).norm(), 1e-12);
  // On the plane the shortest path is the straight diagonal: the field of the path as a source
  // is zero at every vertex on the diagonal and the distance to the diagonal elsewhere.
  const auto g =
      run_command(gics("geodesic " + grid_off().string() + " -m exact -s poly:" + poly.string()));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const std::vector<double> d = parse_lines(g.out);
  ASSERT_EQ(static_cast<int>(d.size()), mesh.n_vertices());
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const int i = v % (kN + 1), j = v / (kN + 1);
    EXPECT_NEAR(d[static_cast<std::size_t>(v)], std::abs(i - j) / (kN * std::sqrt(2.0)), 1e-12)
        << v;
  }
}

TEST(CliPath, APathFromAFacePointReadsBackAsASource) {
  const fs::path poly = test::temp_dir() / "from_point.poly";
  const auto r = run_command(gics("path " + grid_off().string() + " -s f:7:0.2,0.3 -t v:60 -m " +
                                  "exact -o " + poly.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto g = run_command(gics("geodesic " + grid_off().string() + " -s poly:" + poly.string()));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_NEAR(parse_lines(g.out).at(60), 0.0, 1e-12);  // the target lies on the polyline
}

TEST(CliPath, JsonLengthIsTheExactDistanceToTheTarget) {
  const fs::path json = test::temp_dir() / "paths.json";
  const std::vector<int> targets = {100, 137, 239};
  std::string args = "path " + torus().string() + " -s v:0";
  for (const int t : targets) args += " -t v:" + std::to_string(t);
  const auto r = run_command(gics(args + " -o " + json.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines_of(r.out).size(), targets.size()) << r.out;
  const auto g = run_command(gics("geodesic " + torus().string() + " -s v:0 -m exact"));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const std::vector<double> d = parse_lines(g.out);
  const Mesh mesh = load_mesh(torus()).mesh;
  const auto j = read_json(json);
  EXPECT_EQ(j["method"], "exact");
  ASSERT_EQ(j["paths"].size(), targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const auto& p = j["paths"][i];
    const double want = d.at(static_cast<std::size_t>(targets[i]));
    EXPECT_EQ(p["target"], "v:" + std::to_string(targets[i]));
    EXPECT_TRUE(p["exact"].get<bool>());
    EXPECT_NEAR(p["length"].get<double>(), want, 1e-12 * want) << targets[i];
    const auto& positions = p["points"]["positions"];
    const auto& faces = p["points"]["faces"];
    const auto& bary = p["points"]["barycentric"];
    ASSERT_GE(positions.size(), 2u);
    ASSERT_EQ(faces.size(), positions.size());
    ASSERT_EQ(bary.size(), positions.size());
    const auto at = [&](std::size_t k) {
      return Eigen::Vector3d(positions[k][0], positions[k][1], positions[k][2]);
    };
    double polyline = 0.0;
    for (std::size_t k = 0; k < positions.size(); ++k) {
      // Every point lies on the surface: its position is its face's barycentric combination.
      const SurfacePoint sp{faces[k].get<int>(),
                            Eigen::Vector3d(bary[k][0], bary[k][1], bary[k][2])};
      EXPECT_NEAR(sp.bary.sum(), 1.0, 1e-12);
      EXPECT_GE(sp.bary.minCoeff(), -1e-12);
      EXPECT_LT((position(mesh, sp) - at(k)).norm(), 1e-12) << k;
      if (k > 0) polyline += (at(k) - at(k - 1)).norm();
    }
    EXPECT_NEAR(polyline, want, 1e-9 * want);  // the segments' lengths in space
    EXPECT_LT((at(0) - mesh.V().row(0).transpose()).norm(), 1e-12);
    EXPECT_LT((at(positions.size() - 1) - mesh.V().row(targets[i]).transpose()).norm(), 1e-12);
    const double straight = (at(positions.size() - 1) - at(0)).norm();
    EXPECT_NEAR(p["straight_line"].get<double>(), straight, 1e-12 * straight);
    EXPECT_NEAR(p["ratio"].get<double>(), want / straight, 1e-12 * want / straight);
    EXPECT_GE(p["ratio"].get<double>(), 1.0 - 1e-12);  // no path is shorter than the chord
  }
}

TEST(CliPath, ObjHasOnePolylineATarget) {
  const fs::path obj = test::temp_dir() / "paths.obj";
  const auto r = run_command(
      gics("path " + torus().string() + " -s v:3 -t v:50 -t f:11:0.3,0.3 -o " + obj.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(obj);
  std::string line;
  int vertices = 0, indices = 0, polylines = 0;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string kind;
    words >> kind;
    if (kind == "v") ++vertices;
    if (kind != "l") continue;
    ++polylines;
    int count = 0;
    for (int index = 0; words >> index; ++count) EXPECT_EQ(index, indices + count + 1) << line;
    EXPECT_GE(count, 2) << line;
    indices += count;
  }
  EXPECT_EQ(polylines, 2);
  EXPECT_EQ(indices, vertices);  // each path's own points, in order
}

TEST(CliPath, DescentPathsAreApproximateAndNoShorterThanTheChord) {
  const fs::path json = test::temp_dir() / "heat.json";
  const auto r = run_command(gics("path " + grid_off().string() +
                                  " -s v:0 -t v:" + std::to_string(4 * (kN + 1) + 7) +
                                  " -m heat -o " + json.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto p = read_json(json)["paths"].at(0);
  EXPECT_FALSE(p["exact"].get<bool>());
  EXPECT_GE(p["length"].get<double>(), p["straight_line"].get<double>() * (1.0 - 1e-12));
  EXPECT_NE(r.out.find("approximate"), std::string::npos) << r.out;
}

TEST(CliPath, BadTargetsAndOutputsFailWithOneLineAndWriteNothing) {
  const fs::path dir = test::temp_dir();
  const std::string grid = grid_off().string();
  expect_refused("path " + grid + " -s v:0 -t v:100000 -o " + (dir / "a.json").string(),
                 "target 'v:100000': vertex 100000 out of range", dir / "a.json");
  expect_refused("path " + grid + " -s v:0 -t f:3:0.7,0.7 -o " + (dir / "b.obj").string(),
                 "target 'f:3:0.7,0.7'", dir / "b.obj");
  expect_refused("path " + grid + " -s v:0 -t poly:x.poly -o " + (dir / "c.obj").string(),
                 "bad target 'poly:x.poly'", dir / "c.obj");
  expect_refused("path " + grid + " -s v:0 -t v:5 -o " + (dir / "d.txt").string(),
                 "d.txt: paths are written as .obj, .poly or .json", dir / "d.txt");
  expect_refused("path " + grid + " -s v:0 -t v:5 -t v:6 -o " + (dir / "e.poly").string(),
                 "a .poly file holds one polyline", dir / "e.poly");
  expect_refused(
      "path " + two_islands().string() + " -s v:0 -t v:4 -o " + (dir / "f.json").string(),
      "target 'v:4' is unreachable", dir / "f.json");
  expect_refused("path " + two_islands().string() + " -s v:0 -t v:1 -t v:4 -m heat -o " +
                     (dir / "g.obj").string(),
                 "target 'v:4' is unreachable", dir / "g.obj");
}

}  // namespace
}  // namespace gics
