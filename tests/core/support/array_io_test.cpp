// SPDX-License-Identifier: MIT
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace gics {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Everything in the folder but `keep`: leftovers of a write.
int other_files(const std::filesystem::path& folder, const std::string& keep = "") {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().filename() != keep) ++n;
  return n;
}

Eigen::VectorXd sample() {
  Eigen::VectorXd v(5);
  v << 0.0, 1.0 / 3.0, 1e-300, 12345.678901234567, std::numeric_limits<double>::infinity();
  return v;
}

/// Parses an .npy v1.0 file the way numpy.load does and returns its float64 data.
Eigen::VectorXd read_npy(const std::string& bytes, std::string& header) {
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(bytes[6], '\x01');
  EXPECT_EQ(bytes[7], '\x00');
  const std::size_t length =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  header = bytes.substr(10, length);
  EXPECT_EQ((10 + length) % 64, 0u) << "data must start 64-byte aligned";
  EXPECT_EQ(header.back(), '\n');
  const std::size_t n = (bytes.size() - 10 - length) / 8;
  EXPECT_EQ(bytes.size(), 10 + length + 8 * n);
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits = 0;
    for (int b = 7; b >= 0; --b)
      bits = (bits << 8) | static_cast<unsigned char>(bytes[10 + length + 8 * i + b]);
    v[static_cast<Eigen::Index>(i)] = std::bit_cast<double>(bits);
  }
  return v;
}

TEST(ArrayIo, NpyReadsBack) {
  const auto path = test::temp_dir() / "d.npy";
  write_vector(path, sample());
  std::string header;
  const Eigen::VectorXd back = read_npy(slurp(path), header);
  EXPECT_EQ(header.rfind("{'descr': '<f8', 'fortran_order': False, 'shape': (5,), }", 0), 0u)
      << header;
  EXPECT_EQ(header.find_first_not_of(' ', header.find('}') + 1), header.size() - 1)
      << "spaces, then newline";
  ASSERT_EQ(back.size(), 5);
  EXPECT_EQ(back, sample());  // bit for bit, infinity included
}

TEST(ArrayIo, NpyVectorReaderTakesFloat64AndFloat32Columns) {
  const auto dir = test::temp_dir();
  write_vector(dir / "d.npy", sample());
  EXPECT_EQ(read_npy_vector(dir / "d.npy"), sample());  // bit for bit, infinity included
  MatrixXfRowMajor column(3, 1);
  column << 1.5f, -2.0f, 0.25f;
  write_file_atomically(dir / "c.npy", [&](std::ostream& out) { write_npy_matrix(out, column); });
  EXPECT_EQ(read_npy_vector(dir / "c.npy"), Eigen::Vector3d(1.5, -2.0, 0.25));
  MatrixXfRowMajor wide(2, 3);
  wide.setZero();
  write_file_atomically(dir / "w.npy", [&](std::ostream& out) { write_npy_matrix(out, wide); });
  EXPECT_THROW(read_npy_vector(dir / "w.npy"), FormatError);
  const std::string bytes = slurp(dir / "d.npy");
  const auto cut = test::write_temp_file("cut.npy", bytes.substr(0, bytes.size() - 3));
  EXPECT_THROW(read_npy_vector(cut), FormatError);
}

TEST(ArrayIo, NpyHeaderAlignedForAnyLength) {
  for (const Eigen::Index n : {0, 1, 99, 100000}) {
    std::ostringstream out;
    write_npy(out, Eigen::VectorXd::Zero(n));
    std::string header;
    EXPECT_EQ(read_npy(out.str(), header).size(), n);
    EXPECT_NE(header.find("'shape': (" + std::to_string(n) + ",)"), std::string::npos);
  }
}

TEST(ArrayIo, CsvRoundTripsEveryDouble) {
  const auto path = test::temp_dir() / "d.csv";
  write_vector(path, sample());
  std::istringstream in(slurp(path));
  std::string line;
  for (Eigen::Index i = 0; i < 5; ++i) {
    ASSERT_TRUE(std::getline(in, line));
    if (std::isinf(sample()[i]))
      EXPECT_EQ(line, "inf");
    else
      EXPECT_EQ(std::stod(line), sample()[i]) << line;
  }
  EXPECT_FALSE(std::getline(in, line));
  EXPECT_EQ(format_value(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_value(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(ArrayIo, ReadVectorTakesWhatWriteVectorWritesAndNumpyText) {
  const auto dir = test::temp_dir();
  for (const char* name : {"r.csv", "r.npy"}) {
    write_vector(dir / name, sample());
    const Eigen::VectorXd back = read_vector(dir / name);
    ASSERT_EQ(back.size(), sample().size()) << name;
    for (Eigen::Index i = 0; i < back.size(); ++i)
      EXPECT_TRUE(back[i] == sample()[i] || (std::isnan(back[i]) && std::isnan(sample()[i])))
          << name << " " << i;
  }
  // numpy.savetxt's form: '%.18e' a line, a '#' header, a blank line at the end
  {
    std::ofstream out(dir / "r.txt");
    out << "# values\n1.000000000000000000e+00\n-2.5e-3\n\n";
  }
  const Eigen::VectorXd txt = read_vector(dir / "r.txt");
  ASSERT_EQ(txt.size(), 2);
  EXPECT_EQ(txt[0], 1.0);
  EXPECT_EQ(txt[1], -2.5e-3);
}

TEST(ArrayIo, ReadVectorNamesTheLineThatIsNotANumber) {
  const auto dir = test::temp_dir();
  {
    std::ofstream out(dir / "bad.csv");
    out << "1\n2\n3,4\n";
  }
  try {
    read_vector(dir / "bad.csv");
    FAIL() << "a line of two values was read";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: expected one number a line"),
              std::string::npos)
        << e.what();
  }
  { std::ofstream out(dir / "empty.csv"); }
  EXPECT_THROW(read_vector(dir / "empty.csv"), FormatError);
  EXPECT_THROW(read_vector(dir / "values.json"), InvalidArgument);
  EXPECT_THROW(read_vector(dir / "missing.csv"), IoError);
}

TEST(ArrayIo, UnknownExtensionIsRefused) {
  const auto dir = test::temp_dir();
  EXPECT_THROW(write_vector(dir / "d.txt", sample()), InvalidArgument);
  EXPECT_THROW(write_vector(dir / "d", sample()), InvalidArgument);
  EXPECT_EQ(other_files(dir), 0);
}

TEST(ArrayIo, MissingFolderLeavesNothing) {
  const auto dir = test::temp_dir();
  try {
    write_vector(dir / "no" / "such" / "d.npy", sample());
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("d.npy"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
  EXPECT_EQ(other_files(dir), 0);
}

/// A .npy 1.0 header claiming `shape` for '<f4' data, followed by `data` bytes.
std::string npy_claiming(const std::string& shape, std::size_t data) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header.push_back('\n');
  std::string bytes = "\x93NUMPY";
  bytes.push_back('\x01');
  bytes.push_back('\x00');
  bytes.push_back(static_cast<char>(header.size() & 0xffu));
  bytes.push_back(static_cast<char>(header.size() >> 8));
  return bytes + header + std::string(data, '\0');
}

TEST(ArrayIo, AShapeWhoseByteCountOverflowsIsAFormatError) {
  // 2^62 x 4 floats: 2^66 bytes, which wraps to 0 in 64 bits and once passed the size check.
  for (const std::string& shape : {std::string("(4611686018427387904, 4)"),
                                   std::string("(9223372036854775807, 9223372036854775807)"),
                                   std::string("(4611686018427387904, 0)")}) {
    const auto path = test::write_temp_file("huge.npy", npy_claiming(shape, 0));
    if (shape.ends_with(" 0)")) {  // zero items: a valid empty matrix, whatever the rows
      EXPECT_EQ(read_npy_f4_matrix(path).size(), 0);
      continue;
    }
    try {
      read_npy_f4_matrix(path);
      FAIL() << shape << ": no FormatError";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("overflows"), std::string::npos) << e.what();
    }
  }
  const auto vector =
      test::write_temp_file("huge_vector.npy", npy_claiming("(4611686018427387904,)", 16));
  EXPECT_THROW(read_npy_vector(vector), FormatError);
}

TEST(ArrayIo, ARowCountTheDataCannotHoldIsAFormatError) {
  const auto path = test::write_temp_file("short.npy", npy_claiming("(1000000, 4)", 64));
  try {
    read_npy_f4_matrix(path);
    FAIL() << "no FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("16000000"), std::string::npos) << e.what();
  }
}

TEST(ArrayIo, OnlyRegularFilesAreRead) {
  // A folder once threw std::ios_base::failure from inside the stream (exit 3 in the CLI).
  EXPECT_THROW(read_npy_f4_matrix(test::temp_dir()), IoError);
}

}  // namespace
}  // namespace gics
