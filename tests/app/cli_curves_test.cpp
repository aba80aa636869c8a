// SPDX-License-Identifier: MIT
// `gics crest-lines` and `gics match-curves` end to end.
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh_io.h"
#include "point_sets.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <fstream>
#include <map>
#include <sstream>

namespace gics {
namespace {

using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

const std::filesystem::path elephant = test::resources_dir() / "meshes" / "elephant.off";

Eigen::Matrix3d rotation() {
  return Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
}
const Eigen::Vector3d shift(10.0, -4.0, 2.5);

/// The elephant rigidly moved (same vertex and face order), as OFF.
std::filesystem::path moved_elephant() {
  const Mesh m = load_mesh(elephant).mesh;
  std::ostringstream off;
  off.precision(17);
  off << "OFF\n" << m.n_vertices() << ' ' << m.n_faces() << " 0\n";
  for (int i = 0; i < m.n_vertices(); ++i) {
    const Eigen::Vector3d p = rotation() * m.V().row(i).transpose() + shift;
    off << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for (int f = 0; f < m.n_faces(); ++f)
    off << "3 " << m.F()(f, 0) << ' ' << m.F()(f, 1) << ' ' << m.F()(f, 2) << '\n';
  return test::write_temp_file("moved.off", off.str());
}

/// The curve positions of a crest-lines folder, read back from its .poly files.
std::map<std::string, std::vector<Eigen::Vector3d>> curve_points(const std::filesystem::path& dir,
                                                                 const Mesh& mesh) {
  std::map<std::string, std::vector<Eigen::Vector3d>> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".poly") continue;
    const Source s = parse_source("poly:" + e.path().string(), mesh);
    for (const auto& p : std::get<SurfacePolyline>(s.elements[0]).points)
      out[e.path().filename().string()].push_back(position(mesh, p));
  }
  return out;
}

using test::mean_closest;

TEST(CliCrestLines, WritesPolylinesThatReadBackAsSources) {
  const auto dir = test::temp_dir() / "crest";
  const auto r = run_command(gics("crest-lines " + elephant.string() + " --out " + dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "crest_lines.json");
  const auto index = nlohmann::json::parse(in);
  ASSERT_GE(index.size(), 5u);
  for (const auto& c : index) {
    EXPECT_TRUE(std::filesystem::exists(dir / c["file"].get<std::string>()));
    EXPECT_GE(c["strength"].get<double>(), 1.0);  // the default threshold
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "crest_lines.obj"));
  const auto s = run_command(gics("signature " + elephant.string() + " -s poly:" +
                                  (dir / index[0]["file"].get<std::string>()).string() + " -n 20"));
  EXPECT_EQ(s.exit_code, 0) << s.err;
  // Only ridges, and a stricter threshold keeps fewer curves.
  const auto ridges = test::temp_dir() / "ridges";
  ASSERT_EQ(run_command(gics("crest-lines " + elephant.string() +
                             " --type ridge --threshold 5 --out " + ridges.string()))
                .exit_code,
            0);
  std::ifstream rin(ridges / "crest_lines.json");
  const auto rindex = nlohmann::json::parse(rin);
  EXPECT_LT(rindex.size(), index.size());
  for (const auto& c : rindex) EXPECT_EQ(c["type"], "ridge");
  EXPECT_EQ(run_command(
                gics("crest-lines " + elephant.string() + " --type crest --out " + ridges.string()))
                .exit_code,
            1);
}

TEST(CliMatchCurves, EachCurveRanksItsMovedCopyFirst) {
  const auto moved = moved_elephant();
  const auto da = test::temp_dir() / "a", db = test::temp_dir() / "b";
  ASSERT_EQ(
      run_command(gics("crest-lines " + elephant.string() + " --out " + da.string())).exit_code, 0);
  ASSERT_EQ(run_command(gics("crest-lines " + moved.string() + " --out " + db.string())).exit_code,
            0);
  // Each curve's own copy, found in space: B's curve closest to A's curve moved.
  const Mesh ma = load_mesh(elephant).mesh, mb = load_mesh(moved).mesh;
  const auto pa = curve_points(da, ma), pb = curve_points(db, mb);
  ASSERT_EQ(pa.size(), pb.size());
  std::map<std::string, std::string> copy;
  for (const auto& [name, points] : pa) {
    std::vector<Eigen::Vector3d> m;
    for (const auto& p : points) m.push_back(rotation() * p + shift);
    double best = 1e300;
    for (const auto& [other, q] : pb)
      if (const double d = mean_closest(m, q); d < best) best = d, copy[name] = other;
    ASSERT_LT(best, 1e-6 * ma.bounding_box().diagonal()) << name;
  }
  const auto r = run_command(gics("match-curves " + elephant.string() + " " + da.string() + " " +
                                  moved.string() + " " + db.string() + " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), pa.size());
  for (const auto& row : j) {
    const std::string a = row["curve"];
    ASSERT_EQ(row["ranking"].size(), pb.size());
    EXPECT_EQ(row["ranking"][0]["curve"], copy[a]) << a;
    EXPECT_LT(row["ranking"][0]["distance"].get<double>(), 1e-6) << a;
  }
  // CSV: a header and #A × #B rows.
  const auto csv = run_command(gics("match-curves " + elephant.string() + " " + da.string() + " " +
                                    moved.string() + " " + db.string()));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')), "curve_a,rank,curve_b,distance");
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'),
            static_cast<long>(1 + pa.size() * pb.size()));
  EXPECT_EQ(run_command(gics("match-curves " + elephant.string() + " " +
                             (test::temp_dir() / "none").string() + " " + moved.string() + " " +
                             db.string()))
                .exit_code,
            1);
}

}  // namespace
}  // namespace gics
