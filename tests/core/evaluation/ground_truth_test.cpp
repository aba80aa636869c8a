// SPDX-License-Identifier: MIT
// Ground truth: identity maps, .vts files (1-based) and their errors naming file:line,
// pairing of direct and symmetric maps, subsampling; and the shared corpus's wolf files.
#include "gics/core/evaluation/ground_truth.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <string>

namespace gics {
namespace {

using test::write_temp_file;

/// Runs f and returns the message of the exception E it must throw.
template <typename E, typename F>
std::string message_of(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception thrown";
  return {};
}

TEST(GroundTruth, IdentityPairsEveryVertexWithItself) {
  const Correspondence c = identity_correspondence(5, 5);
  ASSERT_EQ(c.size(), 5u);
  for (int v = 0; v < 5; ++v) {
    EXPECT_EQ(c.reference[static_cast<size_t>(v)], v);
    EXPECT_EQ(c.target[static_cast<size_t>(v)], v);
  }
  EXPECT_FALSE(c.has_symmetry());
  EXPECT_THROW(identity_correspondence(5, 6), InvalidArgument);
}

TEST(GroundTruth, VtsIsOneBasedWithCommentsAndBlankLines) {
  const auto path = write_temp_file("a.vts", "3\n1\n\n# comment\n  10  \n");
  EXPECT_EQ(read_vts(path, 10), (std::vector<int>{2, 0, 9}));
}

TEST(GroundTruth, BadVtsFilesNameFileAndLine) {
  const auto zero = write_temp_file("zero.vts", "1\n0\n");
  EXPECT_NE(message_of<FormatError>([&] { read_vts(zero, 10); }).find("zero.vts:2:"),
            std::string::npos);
  const auto big = write_temp_file("big.vts", "1\n2\n11\n");
  EXPECT_NE(message_of<FormatError>([&] { read_vts(big, 10); }).find("big.vts:3:"),
            std::string::npos);
  const auto text = write_temp_file("text.vts", "1.5\n");
  EXPECT_NE(message_of<FormatError>([&] { read_vts(text, 10); }).find("text.vts:1:"),
            std::string::npos);
  const auto two = write_temp_file("two.vts", "1\n2 3\n");
  EXPECT_NE(message_of<FormatError>([&] { read_vts(two, 10); }).find("two.vts:2:"),
            std::string::npos);
  const auto empty = write_temp_file("empty.vts", "\n# nothing\n");
  EXPECT_THROW(read_vts(empty, 10), FormatError);
  EXPECT_NE(message_of<IoError>([&] {
              read_vts(test::temp_dir() / "missing.vts", 10);
            }).find("missing.vts"),
            std::string::npos);
}

TEST(GroundTruth, LineKOfOneFileMatchesLineKOfTheOther) {
  const auto a = write_temp_file("A.vts", "1\n2\n3\n");
  const auto b = write_temp_file("B.vts", "7\n8\n9\n");
  const auto s = write_temp_file("B.sym.vts", "9\n8\n7\n");
  const Correspondence c = read_vts_correspondence(a, 3, b, 9, s);
  EXPECT_EQ(c.reference, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(c.target, (std::vector<int>{6, 7, 8}));
  EXPECT_EQ(c.symmetric, (std::vector<int>{8, 7, 6}));
  const auto short_file = write_temp_file("C.vts", "1\n2\n");
  EXPECT_THROW(read_vts_correspondence(a, 3, short_file, 9), FormatError);
}

TEST(GroundTruth, SymmetryFromASelfMapAndSubsampling) {
  Correspondence c = identity_correspondence(10, 10);
  std::vector<int> mirror(10);
  for (int v = 0; v < 10; ++v) mirror[static_cast<size_t>(v)] = 9 - v;
  set_symmetry(c, mirror);
  EXPECT_EQ(c.symmetric[2], 7);
  const Correspondence sub = subsample(c, 5);
  EXPECT_EQ(sub.reference, (std::vector<int>{0, 2, 4, 6, 8}));
  EXPECT_EQ(sub.symmetric, (std::vector<int>{9, 7, 5, 3, 1}));
  EXPECT_EQ(subsample(c, 0).size(), 10u);
  mirror[3] = 10;
  EXPECT_THROW(set_symmetry(c, mirror), InvalidArgument);
}

TEST(GroundTruth, ReadsTheWolfFilesOfTheCorpus) {
  GICS_REQUIRE_DATA();
  const auto dir = test::data_dir() / "tosca_5k_bcicp" / "vtx_5k" / "corres";
  const Correspondence c = read_vts_correspondence(dir / "wolf0.vts", 4344, dir / "wolf1.vts", 4344,
                                                   dir / "wolf1.sym.vts");
  EXPECT_EQ(c.size(), 5000u);
  EXPECT_TRUE(c.has_symmetry());
}

}  // namespace
}  // namespace gics
