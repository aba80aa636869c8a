// SPDX-License-Identifier: MIT
// `gics geodesic` end to end: the binary's output equals the library's solve on the same file.
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/fmm_solver.h"
#include "gics/core/mesh/mesh_io.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gics {
namespace {

constexpr int kN = 8;  // cells per side of the test plane
constexpr int kVertices = (kN + 1) * (kN + 1);

/// An OFF file of a kN × kN grid on [0, 1]², each cell cut along a diagonal.
std::filesystem::path grid_off() {
  std::ostringstream off;
  off << "OFF\n" << kVertices << ' ' << 2 * kN * kN << " 0\n";
  for (int j = 0; j <= kN; ++j)
    for (int i = 0; i <= kN; ++i) off << double(i) / kN << ' ' << double(j) / kN << " 0\n";
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      const int a = j * (kN + 1) + i, b = a + 1, c = b + kN + 1, d = a + kN + 1;
      off << "3 " << a << ' ' << b << ' ' << c << "\n3 " << a << ' ' << c << ' ' << d << '\n';
    }
  return test::write_temp_file("grid.off", off.str());
}

std::string gics_geodesic(const std::string& args) {
  return test::cli_path().string() + " geodesic " + args;
}

std::vector<double> parse_lines(const std::string& text) {
  std::vector<double> values;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) values.push_back(std::stod(line));
  return values;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void expect_equal(const std::vector<double>& got, const Eigen::VectorXd& want) {
  ASSERT_EQ(static_cast<Eigen::Index>(got.size()), want.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_EQ(got[i], want[static_cast<Eigen::Index>(i)]) << i;
}

int lines_of(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliGeodesic, PrintsOneDistanceAVertex) {
  const auto mesh_path = grid_off();
  const auto r =
      test::run_command(gics_geodesic(mesh_path.string() + " --source v:10 --method dijkstra"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh mesh = load_mesh(mesh_path).mesh;
  expect_equal(parse_lines(r.out), DijkstraSolver(mesh).solve(Source::vertex(10)).values);
}

TEST(CliGeodesic, ExactMethodGivesEuclideanDistancesOnThePlane) {
  const auto mesh_path = grid_off();
  const auto r =
      test::run_command(gics_geodesic(mesh_path.string() + " --source v:10 --method exact"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh mesh = load_mesh(mesh_path).mesh;
  const std::vector<double> got = parse_lines(r.out);
  expect_equal(got, ExactSolver(mesh).solve(Source::vertex(10)).values);
  for (int v = 0; v < kVertices; ++v)
    EXPECT_NEAR(got[static_cast<std::size_t>(v)], (mesh.V().row(v) - mesh.V().row(10)).norm(),
                1e-12)
        << v;
}

TEST(CliGeodesic, WritesNpy) {
  const auto mesh_path = grid_off();
  const auto out = test::temp_dir() / "d.npy";
  const auto r = test::run_command(
      gics_geodesic(mesh_path.string() + " -s f:7:0.2,0.3 -m fmm --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const std::string bytes = slurp(out);
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t length =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  const std::string header = bytes.substr(10, length);
  EXPECT_NE(header.find("'descr': '<f8'"), std::string::npos);
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos);
  EXPECT_NE(header.find("'shape': (" + std::to_string(kVertices) + ",)"), std::string::npos);
  ASSERT_EQ(bytes.size(), 10 + length + 8 * kVertices);
  std::vector<double> values;
  for (int i = 0; i < kVertices; ++i) {
    std::uint64_t bits = 0;
    for (int b = 7; b >= 0; --b)
      bits = (bits << 8) | static_cast<unsigned char>(bytes[10 + length + 8 * i + b]);
    values.push_back(std::bit_cast<double>(bits));
  }
  const Mesh mesh = load_mesh(mesh_path).mesh;
  expect_equal(values, FmmSolver(mesh).solve(Source::point({7, {0.2, 0.3, 0.5}})).values);
}

TEST(CliGeodesic, WritesCsvForASetSource) {
  const auto mesh_path = grid_off();
  const auto out = test::temp_dir() / "d.csv";
  const auto r = test::run_command(gics_geodesic(
      "--source v:0 --source v:80 " + mesh_path.string() + " -m dijkstra -o " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh mesh = load_mesh(mesh_path).mesh;
  const DijkstraSolver solver(mesh);
  const Eigen::VectorXd both =
      solver.solve(Source::vertex(0)).values.cwiseMin(solver.solve(Source::vertex(80)).values);
  expect_equal(parse_lines(slurp(out)), both);
}

TEST(CliGeodesic, DefaultMethodIsExact) {
  const auto mesh_path = grid_off();
  const auto r = test::run_command(gics_geodesic(mesh_path.string() + " --source v:40"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines_of(r.out), kVertices);
  expect_equal(parse_lines(r.out),
               ExactSolver(load_mesh(mesh_path).mesh).solve(Source::vertex(40)).values);
}

TEST(CliGeodesic, BadSourceIsOneLine) {
  const auto r = test::run_command(gics_geodesic(grid_off().string() + " --source v:999 -m fmm"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "gics: error: source 'v:999': vertex 999 out of range (mesh has 81 vertices)\n");
  EXPECT_EQ(r.out, "");
  const auto s = test::run_command(gics_geodesic(grid_off().string() + " --source q:1 -m fmm"));
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_EQ(lines_of(s.err), 1);
  EXPECT_NE(s.err.find("v:VERTEX, f:FACE:B0,B1 or poly:FILE"), std::string::npos) << s.err;
}

TEST(CliGeodesic, BadMethodFails) {
  const auto r =
      test::run_command(gics_geodesic(grid_off().string() + " --source v:1 --method magic"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(lines_of(r.err), 1);
  EXPECT_NE(r.err.find("magic"), std::string::npos) << r.err;
}

TEST(CliGeodesic, BadOutputLeavesNothing) {
  const auto dir = test::temp_dir() / "outputs";
  std::filesystem::create_directories(dir);
  const auto r = test::run_command(
      gics_geodesic(grid_off().string() + " -s v:1 -m fmm -o " + (dir / "d.txt").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines_of(r.err), 1);
  const auto missing = test::run_command(gics_geodesic(grid_off().string() + " -s v:1 -m fmm -o " +
                                                       (dir / "none" / "d.npy").string()));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(CliGeodesic, AnOutputItCannotWriteIsRefusedBeforeTheWork) {
  // A 655k-vertex exact solve ran 13 minutes before `-o d.txt` was refused. The name is now
  // checked first: before the mesh is even read (here it does not exist).
  const auto r = test::run_command(gics_geodesic("/no/such/mesh.off -s v:1 -o d.txt"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines_of(r.err), 1);
  EXPECT_NE(r.err.find("unknown output format '.txt'"), std::string::npos) << r.err;
}

TEST(CliGeodesic, HelpNamesTheSourceSyntax) {
  const auto r = test::run_command(test::cli_path().string() + " geodesic --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"v:VERTEX", "f:FACE:B0,B1", "poly:FILE", "dijkstra", ".npy"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace gics
