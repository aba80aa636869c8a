// SPDX-License-Identifier: MIT
// `gics eval` end to end: a shape against itself is matched perfectly, pooling two equal
// shapes changes nothing, the symmetric variant never scores below the plain one, the summary
// has its keys, descriptors are cached, and bad input fails with one line and exit code 1.
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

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

nlohmann::json summary(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}

std::string one_line(const std::string& err) {
  return err.substr(0, err.find('\n'));
}

TEST(CliEval, ShapeAgainstItselfIsPerfectForGics) {
  const fs::path out = test::temp_dir() / "self";
  const fs::path cache = test::temp_dir() / "cache";
  const std::string args = "eval --reference " + spot().string() + " --shapes " + spot().string() +
                           " -d gics:x4 --queries 40 --out " + out.string() + " --cache-dir " +
                           cache.string();
  const auto r = run_command(gics(args));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = summary(out);
  ASSERT_EQ(s["descriptors"].size(), 1u);
  const auto& d = s["descriptors"][0];
  EXPECT_EQ(d["name"], "gics:x4");
  const auto& p = d["pooled"]["plain"];
  EXPECT_EQ(p["queries"], 40);
  EXPECT_EQ(p["cmc_at_1"], 1.0);
  EXPECT_EQ(p["princeton_c0"], 1.0);
  EXPECT_EQ(p["princeton_mean_error"], 0.0);
  EXPECT_FALSE(d["pooled"].contains("symmetric"));
  EXPECT_EQ(d["shapes"]["spot"]["plain"]["cmc_at_1"], 1.0);
  for (const char* key : {"cmc_at_1", "cmc_at_10", "cmc_at_100", "eer", "tpr_at_fpr_0.01",
                          "tpr_at_fpr_0.001", "princeton_c0", "princeton_c0.05", "princeton_c0.1",
                          "princeton_c0.25", "princeton_mean_error"})
    EXPECT_TRUE(p.contains(key)) << key;
  for (const char* key : {"descriptors", "protocols", "total"})
    EXPECT_TRUE(d["time_s"].contains(key)) << key;
  for (const char* file : {"cmc", "roc", "princeton"})
    EXPECT_TRUE(fs::exists(out / p["files"][file].get<std::string>())) << file;

  // The CMC CSV has k = 1..100 and never decreases.
  std::ifstream cmc(out / p["files"]["cmc"].get<std::string>());
  std::string line;
  std::getline(cmc, line);
  EXPECT_EQ(line, "k,cmc");
  int rows = 0;
  double last = 0;
  while (std::getline(cmc, line)) {
    const double value = std::stod(line.substr(line.find(',') + 1));
    EXPECT_GE(value, last);
    last = value;
    ++rows;
  }
  EXPECT_EQ(rows, 100);

  // A second run reads every descriptor from the cache.
  EXPECT_FALSE(d["cached"]["reference"].get<bool>());
  EXPECT_TRUE(d["cached"]["shapes"]["spot"].get<bool>()) << "the reference's rows were reused";
  ASSERT_EQ(run_command(gics(args)).exit_code, 0);
  EXPECT_TRUE(summary(out)["descriptors"][0]["cached"]["reference"].get<bool>());
}

TEST(CliEval, PoolingEqualShapesAndSymmetricVariant) {
  // Two copies of one shape pool to that shape's curves; a .vts ground truth whose symmetric
  // map is a shifted list can only add hits.
  const fs::path dir = test::temp_dir() / "vts";
  fs::create_directories(dir / "corres");
  fs::copy_file(spot(), dir / "a.obj");
  fs::copy_file(spot(), dir / "b.obj");
  for (const char* shape : {"a", "b"}) {
    std::ofstream vts(dir / "corres" / (std::string(shape) + ".vts"));
    std::ofstream sym(dir / "corres" / (std::string(shape) + ".sym.vts"));
    for (int k = 1; k <= 2930; k += 97) {
      vts << k << '\n';
      sym << (k % 2930) + 1 << '\n';
    }
  }
  const fs::path out = test::temp_dir() / "pooled";
  const auto r =
      run_command(gics("eval --reference " + (dir / "a.obj").string() + " --shapes " +
                       (dir / "a.obj").string() + " " + (dir / "b.obj").string() +
                       " --gt vts --symmetric -d gics:x2 --no-cache --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = summary(out);
  const auto& d = s["descriptors"][0];
  for (const char* variant : {"plain", "symmetric"}) {
    const auto& pooled = d["pooled"][variant];
    const auto& one = d["shapes"]["b"][variant];
    EXPECT_EQ(pooled["queries"], 2 * one["queries"].get<int>());
    for (const char* key : {"cmc_at_1", "cmc_at_10", "eer", "tpr_at_fpr_0.01", "princeton_c0.05",
                            "princeton_mean_error"})
      EXPECT_NEAR(pooled[key].get<double>(), one[key].get<double>(), 1e-12)
          << variant << " " << key;
  }
  EXPECT_EQ(d["pooled"]["plain"]["cmc_at_1"], 1.0);
  for (const char* key : {"cmc_at_1", "cmc_at_10", "princeton_c0", "princeton_c0.05"})
    EXPECT_GE(d["pooled"]["symmetric"][key].get<double>(), d["pooled"]["plain"][key].get<double>())
        << key;
}

TEST(CliEval, BadInputIsOneLineAndExitCodeOne) {
  const fs::path dir = test::temp_dir() / "bad";
  fs::create_directories(dir);
  fs::copy_file(spot(), dir / "a.obj");
  std::ofstream(dir / "a.vts") << "1\n2\nthree\n";
  const std::string base = "eval --reference " + (dir / "a.obj").string() + " --shapes " +
                           (dir / "a.obj").string() + " --out " + (dir / "out").string() + " ";
  const auto bad_vts = run_command(gics(base + "--gt vts --gt-dir " + dir.string() + " -d hog"));
  EXPECT_EQ(bad_vts.exit_code, 1);
  EXPECT_NE(bad_vts.err.find("a.vts:3"), std::string::npos) << bad_vts.err;
  EXPECT_EQ(bad_vts.err.find('\n'), bad_vts.err.size() - 1) << "one line: " << bad_vts.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));

  const auto missing = run_command(gics(base + "--gt vts -d hog"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("corres"), std::string::npos) << missing.err;

  const auto unknown = run_command(gics(base + "-d sift"));
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(one_line(unknown.err).find("unknown descriptor 'sift'"), std::string::npos);

  const auto sym = run_command(gics(base + "--symmetric -d hog"));
  EXPECT_EQ(sym.exit_code, 1);
  EXPECT_NE(sym.err.find("--symmetric needs --gt vts"), std::string::npos) << sym.err;

  const fs::path bob = test::resources_dir() / "meshes" / "bob.obj";
  const auto counts = run_command(gics("eval --reference " + spot().string() + " --shapes " +
                                       bob.string() + " -d hog --out " + (dir / "out").string()));
  EXPECT_EQ(counts.exit_code, 1);
  EXPECT_NE(counts.err.find("--gt identity"), std::string::npos) << counts.err;

  EXPECT_EQ(run_command(gics(base + "-d hog --gt sampled")).exit_code, 1);
  EXPECT_EQ(run_command(gics(base + "-d hog -d hog")).exit_code, 1);
  EXPECT_EQ(run_command(gics(base + "-d hog --method geodesic")).exit_code, 1);
}

TEST(CliEval, PlotDrawsOneChartPerProtocolOrSaysHowTo) {
  const fs::path out = test::temp_dir() / "plot";
  const auto r =
      run_command(gics("eval --reference " + spot().string() + " --shapes " + spot().string() +
                       " -d hog --queries 10 --no-cache --plot --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path script = fs::path(GICS_SOURCE_DIR) / "scripts" / "plot-eval";
  if (run_command(script.string() + " --check").exit_code != 0) {
    EXPECT_NE(r.err.find("to plot later"), std::string::npos) << r.err;
    GTEST_SKIP() << "python3-matplotlib absent: only the hint was checked";
  }
  for (const char* chart : {"cmc", "roc", "princeton"})
    for (const char* ext : {".png", ".svg"})
      EXPECT_TRUE(fs::exists(out / "plots" / (std::string(chart) + ext))) << chart << ext;
}

TEST(CliEval, HelpNamesTheProtocols) {
  const auto r = run_command(gics("eval --help"));
  ASSERT_EQ(r.exit_code, 0);
  for (const char* word : {"--reference", "--shapes", "--gt", "--gt-dir", "--symmetric",
                           "--descriptor", "--method", "--queries", "--out", "--plot"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
}

}  // namespace
}  // namespace gics
