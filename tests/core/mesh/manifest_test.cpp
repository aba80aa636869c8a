// SPDX-License-Identifier: MIT
// Every mesh of the shared corpus loads, and its counts and topology match
// ../shared/data/MANIFEST.tsv (computed there by an independent parser).
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/topology.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gics {
namespace {

struct ManifestRow {
  std::string path;
  int vertices, faces, boundary_loops, components, unreferenced, genus, inconsistent_edges;
};

std::vector<ManifestRow> read_manifest() {
  std::vector<ManifestRow> rows;
  const auto dir = test::data_dir();
  if (dir.empty()) return rows;
  std::ifstream in(dir / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    ManifestRow r;
    fields >> r.path >> r.vertices >> r.faces >> r.boundary_loops >> r.components >>
        r.unreferenced >> r.genus >> r.inconsistent_edges;
    if (fields) rows.push_back(r);
  }
  return rows;
}

void PrintTo(const ManifestRow& row, std::ostream* os) {
  *os << row.path;
}

class Manifest : public ::testing::TestWithParam<ManifestRow> {};

TEST_P(Manifest, MatchesCountsAndTopology) {
  const ManifestRow& row = GetParam();
  const BuiltMesh built = load_mesh(test::data_dir() / row.path);
  const Topology t = topology(built.mesh);
  EXPECT_EQ(t.vertices, row.vertices);
  EXPECT_EQ(t.faces, row.faces);
  EXPECT_EQ(t.boundary_loops, row.boundary_loops);
  EXPECT_EQ(t.components, row.components);
  EXPECT_EQ(t.unreferenced_vertices, row.unreferenced);
  EXPECT_EQ(t.genus, row.genus);
  long long inconsistent = 0;
  for (const auto& p : built.report.problems)
    if (p.kind == ProblemKind::inconsistent_orientation) inconsistent = p.count;
  EXPECT_EQ(inconsistent, row.inconsistent_edges);
}

std::string row_name(const ::testing::TestParamInfo<ManifestRow>& info) {
  std::string name = info.param.path;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(SharedData, Manifest, ::testing::ValuesIn(read_manifest()), row_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Manifest);

TEST(ManifestFile, IsPresentOrSkipped) {
  GICS_REQUIRE_DATA();
  EXPECT_EQ(read_manifest().size(), 130u);  // the corpus as described in its README
}

}  // namespace
}  // namespace gics
