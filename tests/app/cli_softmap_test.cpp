// SPDX-License-Identifier: MIT
// `gics softmap` end to end: a row-stochastic float32 .npy of the right shape.
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/array_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

namespace gics {
namespace {

using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

std::filesystem::path off_file(const Mesh& m, const std::string& name) {
  return test::write_temp_mesh(name, m);
}

TEST(CliSoftmap, WritesARowStochasticMatrix) {
  const auto a = off_file(procedural::torus(2.0, 0.8, 24, 10), "a.off");
  const auto b = off_file(procedural::torus(2.0, 0.7, 20, 12), "b.off");
  for (const std::string compat : {"gics", "wks"}) {
    const auto out = test::temp_dir() / ("map_" + compat + ".npy");
    const auto r = run_command(gics("softmap " + a.string() + " " + b.string() + " --compat " +
                                    compat + " -n 30 --landmark 0:0 --out " + out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("Sinkhorn"), std::string::npos) << r.out;
    const MatrixXfRowMajor P = read_npy_f4_matrix(out);
    ASSERT_EQ(P.rows(), 240);
    ASSERT_EQ(P.cols(), 240);
    EXPECT_GE(P.minCoeff(), 0.0f);
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      EXPECT_NEAR(P.row(i).cast<double>().sum(), 1.0, 1e-5) << compat << " row " << i;
  }
}

TEST(CliSoftmap, RefusesLargeMeshesAndBadOptions) {
  const auto a = off_file(procedural::icosphere(1.0, 2), "s.off");
  const auto out = (test::temp_dir() / "m.npy").string();
  const auto big = run_command(
      gics("softmap " + a.string() + " " + a.string() + " --max-vertices 100 -o " + out));
  EXPECT_EQ(big.exit_code, 1);
  EXPECT_NE(big.err.find("decimate"), std::string::npos) << big.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(
      run_command(gics("softmap " + a.string() + " " + a.string() + " --compat hks -o " + out))
          .exit_code,
      1);
  EXPECT_EQ(
      run_command(gics("softmap " + a.string() + " " + a.string() + " --landmark 0-1 -o " + out))
          .exit_code,
      1);
  EXPECT_EQ(run_command(gics("softmap " + a.string() + " " + a.string() + " -o map.csv")).exit_code,
            1);
}

}  // namespace
}  // namespace gics
