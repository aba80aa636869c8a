// SPDX-License-Identifier: MIT
// `gics info --json` on every mesh of the shared corpus agrees with MANIFEST.tsv (about 10 s:
// one process per mesh; manifest_test checks the same facts through the library).
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace gics {
namespace {

TEST(CliInfoManifest, EveryMeshMatchesTheManifest) {
  GICS_REQUIRE_DATA();
  std::ifstream in(test::data_dir() / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // header
  int checked = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string path;
    int vertices, faces, boundary_loops, components, unreferenced, genus, inconsistent;
    fields >> path >> vertices >> faces >> boundary_loops >> components >> unreferenced >> genus >>
        inconsistent;
    const auto r = test::run_command(test::cli_path().string() + " info --json " +
                                     (test::data_dir() / path).string());
    ASSERT_EQ(r.exit_code, 0) << path << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["vertices"], vertices) << path;
    EXPECT_EQ(j["faces"], faces) << path;
    EXPECT_EQ(j["boundary_loops"], boundary_loops) << path;
    EXPECT_EQ(j["components"], components) << path;
    EXPECT_EQ(j["unreferenced_vertices"], unreferenced) << path;
    EXPECT_EQ(j["genus"], genus) << path;
    long long reported = 0;
    for (const auto& p : j["problems"])
      if (p["kind"] == "inconsistently oriented edges") reported = p["count"];
    EXPECT_EQ(reported, inconsistent) << path;
    ++checked;
  }
  EXPECT_EQ(checked, 130);
}

}  // namespace
}  // namespace gics
