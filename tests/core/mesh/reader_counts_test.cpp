// SPDX-License-Identifier: MIT
// The strict PLY and binary OFF readers, and the count checks of every reader: each hostile
// header of issue #20 is refused in one line before anything is allocated, and the layouts
// real writers produce (big endian, extra elements and properties, CRLF) are read.
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/error.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <OpenMesh/Core/System/omstream.hh>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace gics {
namespace {

using test::write_temp_file;

const double tetra_area = 1.5 + std::sqrt(3.0) / 2.0;
const float kCorners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

void expect_tetrahedron(const std::filesystem::path& path) {
  const BuiltMesh built = load_mesh(path);
  EXPECT_EQ(built.mesh.n_vertices(), 4);
  EXPECT_EQ(built.mesh.n_faces(), 4);
  EXPECT_NEAR(built.mesh.total_area(), tetra_area, 1e-6);
}

/// Loads `contents` as `name` and expects a one-line FormatError naming the file and holding
/// every fragment.
void expect_refused(const std::string& name, const std::string& contents,
                    std::initializer_list<const char*> fragments, const ReadLimits& limits = {}) {
  const auto path = write_temp_file(name, contents);
  try {
    read_polygon_soup(path, limits);
    ADD_FAILURE() << name << " was accepted";
  } catch (const FormatError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    for (const char* fragment : fragments)
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "'" << fragment << "' not in: " << message;
  }
}

/// Appends `value` in the given byte order.
template <class T>
void put(std::string& bytes, T value, bool big_endian) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big))
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  bytes.append(raw, sizeof(T));
}

const char* kAsciiPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
const char* kAsciiPlyData = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

std::string ascii_ply(const std::string& header = kAsciiPlyHeader,
                      const std::string& data = kAsciiPlyData) {
  return header + data;
}

/// A binary PLY tetrahedron with double coordinates, a colour per vertex, an edge element
/// between vertices and faces, and uint corner indices.
std::string binary_ply(bool big_endian) {
  std::string s = std::string("ply\nformat ") +
                  (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment made by a test\nelement vertex 4\nproperty double x\n"
                  "property double y\nproperty double z\nproperty uchar red\nelement edge 1\n"
                  "property int vertex1\nproperty int vertex2\nelement face 4\n"
                  "property list uchar uint vertex_indices\nproperty list uchar float texcoord\n"
                  "end_header\n";
  for (const auto& p : kCorners) {
    for (const float x : p) put(s, static_cast<double>(x), big_endian);
    put(s, static_cast<std::uint8_t>(200), big_endian);
  }
  put(s, std::int32_t{0}, big_endian);
  put(s, std::int32_t{1}, big_endian);
  for (const auto& f : kFaces) {
    put(s, static_cast<std::uint8_t>(3), big_endian);
    for (const int i : f) put(s, static_cast<std::uint32_t>(i), big_endian);
    put(s, static_cast<std::uint8_t>(2), big_endian);
    put(s, 0.5f, big_endian);
    put(s, 0.25f, big_endian);
  }
  return s;
}

/// A binary OFF tetrahedron in the given byte order; `faces` overrides the declared count.
std::string binary_off(bool big_endian, std::int32_t faces = 4) {
  std::string s = "OFF BINARY\n";
  put(s, std::int32_t{4}, big_endian);
  put(s, faces, big_endian);
  put(s, std::int32_t{6}, big_endian);
  for (const auto& p : kCorners)
    for (const float x : p) put(s, x, big_endian);
  for (const auto& f : kFaces) {
    put(s, std::int32_t{3}, big_endian);
    for (const int i : f) put(s, std::int32_t{i}, big_endian);
    put(s, std::int32_t{0}, big_endian);
  }
  return s;
}

TEST(PlyReader, ReadsBothByteOrdersWithExtraElementsAndProperties) {
  expect_tetrahedron(write_temp_file("le.ply", binary_ply(false)));
  expect_tetrahedron(write_temp_file("be.ply", binary_ply(true)));
}

TEST(PlyReader, ReadsCrlfHeadersAndDataSpreadOverLines) {
  std::string header = kAsciiPlyHeader;
  for (size_t i = header.find('\n'); i != std::string::npos; i = header.find('\n', i + 2))
    header.replace(i, 1, "\r\n");
  expect_tetrahedron(write_temp_file("crlf.ply", ascii_ply(header)));
  // ASCII PLY data is a sequence of numbers; line breaks are not significant.
  expect_tetrahedron(write_temp_file("wrapped.ply", ascii_ply(kAsciiPlyHeader,
                                                              "0 0 0 1 0 0\n0 1 0 0 0 1 3 0 2 "
                                                              "1\n3 0 1 3 3 0 3 2 3 1 2 3\n")));
}

TEST(PlyReader, RefusesAHugeVertexCountWithoutOverflowOrAllocation) {
  // Was a signed overflow (12 × count) in the truncation check, then 20 s and 2.4 GB.
  std::string header = kAsciiPlyHeader;
  header.replace(header.find("vertex 4"), 8, "vertex 9223372036854775807");
  expect_refused("huge.ply", ascii_ply(header), {"limit", "9223372036854775807"});
  expect_refused("huge.ply", ascii_ply(header), {"truncated", "more than 2^63"},
                 ReadLimits{std::numeric_limits<long long>::max()});
  std::string binary = binary_ply(false);
  binary.replace(binary.find("face 4"), 6, "face 2000000");
  expect_refused("huge-binary.ply", binary, {"truncated", "2000000 faces", "need at least"});
}

TEST(PlyReader, RefusesHeaderTyposThatMadeOpenMeshLoopForever) {
  std::string header = kAsciiPlyHeader;
  header.replace(header.find("format ascii 1.0"), 16, "format ascii x");
  expect_refused("format.ply", ascii_ply(header), {":2:", "malformed format line"});
  header = kAsciiPlyHeader;
  header.replace(header.find("end_header"), 10, "end_headers");
  expect_refused("end.ply", ascii_ply(header), {":9:", "unknown PLY header keyword 'end_headers'"});
  header = kAsciiPlyHeader;
  header.replace(header.find("format"), 6, "fromat");
  expect_refused("keyword.ply", ascii_ply(header), {":2:", "expected the format line"});
}

TEST(PlyReader, RefusesANegativeCornerCountAtOnce) {
  // "-1 0 1 2" took 31 s and 4 GB through OpenMesh.
  expect_refused("neg.ply",
                 ascii_ply(kAsciiPlyHeader,
                           "0 0 0\n1 0 0\n0 1 0\n0 0 1\n-1 0 1 2\n3 0 1 3\n"
                           "3 0 3 2\n3 1 2 3\n"),
                 {":14:", "face 0 has -1 corners"});
  std::string binary = binary_ply(false);
  binary[binary.size() - 22] = static_cast<char>(250);  // the last face claims 250 corners
  expect_refused("many.ply", binary, {"byte", "face 3", "250 items"});
}

TEST(PlyReader, RefusesASecondFaceElement) {
  // Was accepted with only the second element's faces.
  std::string header = kAsciiPlyHeader;
  header.insert(header.find("end_header"),
                "element face 1\nproperty list uchar int vertex_indices\n");
  expect_refused("second.ply", ascii_ply(header, std::string(kAsciiPlyData) + "3 0 1 2\n"),
                 {":9:", "a second 'face' element (the first is at line 7)"});
}

TEST(PlyReader, RefusesOutOfRangeIndicesAndTruncatedData) {
  expect_refused("range.ply",
                 ascii_ply(kAsciiPlyHeader,
                           "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 4\n3 0 3 2\n3 1 2 3\n"),
                 {":15:", "face 1 refers to vertex 4", "valid ids 0..3"});
  expect_refused("short.ply", ascii_ply(kAsciiPlyHeader, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n"),
                 {"truncated"});
  const std::string binary = binary_ply(true);
  expect_refused("short-binary.ply", binary.substr(0, binary.size() - 3), {"truncated", "byte"});
}

TEST(OffBinaryReader, ReadsBothByteOrders) {
  expect_tetrahedron(write_temp_file("be.off", binary_off(true)));
  expect_tetrahedron(write_temp_file("le.off", binary_off(false)));
}

TEST(OffBinaryReader, RefusesCountsTheBytesCannotHold) {
  // 59 bytes declaring 2^31 - 1 faces would have needed about 51 GB.
  expect_refused("huge.off", binary_off(true, 2147483647).substr(0, 59),
                 {"truncated", "2147483647 faces", "bytes after the header line"});
  // "OFF BINARY" alone read uninitialised memory.
  expect_refused("alone.off", "OFF BINARY\n", {"truncated", "12 bytes"});
  expect_refused("alone2.off", "OFF BINARY", {"truncated", "12 bytes"});
  std::string corners = binary_off(true);
  corners[11 + 12 + 48 + 3] = 100;  // the first face claims 100 corners
  expect_refused("corners.off", corners, {"face 0 declares 100 corners"});
}

TEST(AsciiOffReader, RefusesCountsTheBytesCannotHoldWithoutReservingThem) {
  expect_refused("huge.off", "OFF\n4 20000000 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n",
                 {"truncated", "20000000 faces", "after 4 vertices and 1 faces"});
  expect_refused("limit.off", "OFF\n4 2000000000 0\n0 0 0\n", {":2:", "limit of 100000000"});
  // A corner count of 2^63 - 1 overflowed the check of the corners listed (found by fuzzing).
  expect_refused("corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n9223372036854775807 0 1 2\n",
                 {":6:", "declares 9223372036854775807 corners but lists 3"});
}

TEST(ReadLimits, EveryReaderRefusesMoreFacesThanTheCeiling) {
  ReadLimits three{3};
  three.limit_option = "--max-faces";
  const char* hint = "(raise it with --max-faces)";
  expect_refused("l.ply", ascii_ply(), {"limit of 3", hint}, three);
  const std::string off =
      "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  expect_refused("l.off", off, {"limit of 3", hint}, three);
  expect_refused("lb.off", binary_off(true), {"limit of 3", hint}, three);
  expect_refused("l.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
                 {"the limit (raise it with --max-faces)"}, three);
  std::string stl(80, ' ');
  put(stl, std::uint32_t{4}, false);
  stl.append(4 * 50, '\0');
  expect_refused("l.stl", stl, {"4 triangles", "limit of 3", hint}, three);
}

TEST(ReadLimits, RefusalsNameNoOptionTheCallerDoesNotHave) {
  // The viewer has no --max-faces: without a limit_option the message names none (it named
  // the CLI's option everywhere before).
  const ReadLimits three{3};
  const std::string off =
      "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"n.off", off}, {"n.ply", ascii_ply()}, {"nb.off", binary_off(true)}}) {
    try {
      const std::filesystem::path path = test::write_temp_file(name, text);
      (void)read_polygon_soup(path, three);
      ADD_FAILURE() << name << " was read";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find("--max-faces"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("limit of 3"), std::string::npos) << e.what();
    }
  }
}

/// An ASCII STL tetrahedron, one facet per 7 lines after the "solid" line.
std::string ascii_stl() {
  std::string stl = "solid t\n";
  for (const auto& f : kFaces) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (const int i : f)
      stl += "vertex " + std::to_string(kCorners[i][0]) + " " + std::to_string(kCorners[i][1]) +
             " " + std::to_string(kCorners[i][2]) + "\n";
    stl += "endloop\nendfacet\n";
  }
  return stl + "endsolid t\n";
}

TEST(StlReader, RefusesWhatOpenMeshReadWrongly) {
  expect_tetrahedron(write_temp_file("t.stl", ascii_stl()));
  // OpenMesh reads numbers, not keywords: each of these was accepted with vertices dropped.
  std::string typo = ascii_stl();
  typo.replace(typo.find("vertex"), 6, "vertx");
  expect_refused("typo.stl", typo, {":4:", "expected 'vertex', found 'vertx'"});
  std::string four = ascii_stl();
  four.insert(four.find("endloop"), "vertex 0.5 0.5 0.5\n");
  expect_refused("four.stl", four, {":7:", "more than 3 vertices"});
  std::string loopless = ascii_stl();
  loopless.erase(loopless.find("outer loop\n"), 11);
  expect_refused("loopless.stl", loopless, {":3:", "expected 'outer loop', found 'vertex'"});
}

TEST(OpenMeshLog, NeverReachesStderr) {
  // OpenMesh printed its own diagnostics ("Unexpected end of file while reading.") before our
  // message; once a reader has gone through OpenMesh, its streams are captured.
  testing::internal::CaptureStderr();
  expect_tetrahedron(write_temp_file("t.stl", ascii_stl()));
  omerr() << "a diagnostic" << std::endl;
  omlog() << "a log line" << std::endl;
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace gics
