// SPDX-License-Identifier: MIT
// `gics info` end to end: output on good meshes, one-line errors and exit codes on bad ones.
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace gics {
namespace {

using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

size_t count_lines(const std::string& s) {
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

TEST(CliInfo, PrintsCountsAndTopologyOfABundledMesh) {
  const auto r =
      run_command(gics("info " + (test::resources_dir() / "meshes/elephant.off").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("vertices               2775"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("faces                  5558"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("genus                  3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("problems               none"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliInfo, JsonIsMachineReadable) {
  const auto path =
      test::write_temp_file("quad.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 5 5 5\nf 1 2 3 4\n");
  const auto r = run_command(gics("info --json " + path.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 5);
  EXPECT_EQ(j["faces"], 2);
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["unreferenced_vertices"], 1);
  EXPECT_EQ(j["polygons_triangulated"], 1);
  EXPECT_DOUBLE_EQ(j["total_area"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["bounding_box"]["max"][0].get<double>(), 2.0);
  ASSERT_EQ(j["problems"].size(), 1u);
  EXPECT_EQ(j["problems"][0]["kind"], "unreferenced vertices");

  const auto repaired =
      nlohmann::json::parse(run_command(gics("info --json --repair " + path.string())).out);
  EXPECT_EQ(repaired["vertices"], 4);
  EXPECT_TRUE(repaired["problems"][0]["repaired"].get<bool>());
}

TEST(CliInfo, BadInputGivesOneLineAndExitCodeOne) {
  const auto truncated = test::write_temp_file("t.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n");
  const auto nonmanifold = test::write_temp_file(
      "nm.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n3 0 1 2\n3 1 3 2\n3 1 2 4\n");
  const std::pair<std::string, std::string> cases[] = {
      {(test::temp_dir() / "missing.off").string(), "cannot open"},
      {truncated.string(), "truncated"},
      {nonmanifold.string(), "non-manifold edge"},
      {test::write_temp_file("x.abc", "").string(), "unknown mesh format"},
  };
  for (const auto& [file, fragment] : cases) {
    const auto r = run_command(gics("info " + file));
    EXPECT_EQ(r.exit_code, 1) << file;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("gics: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(CliInfo, UsageErrorsAndHelp) {
  EXPECT_EQ(run_command(gics("info")).exit_code, 2);
  EXPECT_EQ(run_command(gics("frobnicate")).exit_code, 2);
  const auto help = run_command(gics("info --help"));
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--json"), std::string::npos);
  const auto top = run_command(gics("--help"));
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("info"), std::string::npos);
}

}  // namespace
}  // namespace gics
