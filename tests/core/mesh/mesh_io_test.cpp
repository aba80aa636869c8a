// SPDX-License-Identifier: MIT
// Reading every supported format, and refusing every kind of bad input with a message that
// names the file and the problem.
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/topology.h"
#include "gics/core/support/error.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

namespace gics {
namespace {

using test::write_temp_file;

// A unit tetrahedron, outward oriented: area 3/2 + sqrt(3)/2.
const double tetra_area = 1.5 + std::sqrt(3.0) / 2.0;

const char* tetra_off =
    "OFF\n# a comment\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

void expect_tetrahedron(const BuiltMesh& built) {
  EXPECT_EQ(built.mesh.n_vertices(), 4);
  EXPECT_EQ(built.mesh.n_faces(), 4);
  EXPECT_EQ(built.mesh.n_edges(), 6);
  EXPECT_NEAR(built.mesh.total_area(), tetra_area, 1e-6);
  const Topology t = topology(built.mesh);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.boundary_loops, 0);
}

template <class T>
void append(std::string& bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes.append(raw, sizeof(T));
}

std::string binary_ply_tetrahedron() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& p : v)
    for (const float x : p) append(s, x);
  for (const auto& t : f) {
    append(s, static_cast<std::uint8_t>(3));
    for (const int i : t) append(s, static_cast<std::int32_t>(i));
  }
  return s;
}

std::string binary_stl_tetrahedron() {
  std::string s(80, ' ');
  append(s, static_cast<std::uint32_t>(4));
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : f) {
    for (int k = 0; k < 3; ++k) append(s, 0.0f);  // normal
    for (const int i : t)
      for (const float x : v[i]) append(s, x);
    append(s, static_cast<std::uint16_t>(0));
  }
  return s;
}

/// Expects loading `contents` as `name` to throw E with a message containing every fragment.
template <class E>
void expect_refused(const std::string& name, const std::string& contents,
                    std::initializer_list<const char*> fragments) {
  const auto path = write_temp_file(name, contents);
  try {
    load_mesh(path);
    ADD_FAILURE() << name << " was accepted";
  } catch (const E& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    for (const char* fragment : fragments)
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "'" << fragment << "' not in: " << message;
  }
}

TEST(MeshIo, ReadsOff) {
  expect_tetrahedron(load_mesh(write_temp_file("t.off", tetra_off)));
}

TEST(MeshIo, ReadsOffWithCountsOnHeaderLineAndColours) {
  expect_tetrahedron(load_mesh(
      write_temp_file("t.off",
                      "COFF 4 4 6\n0 0 0 255 0 0 255\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n0 0 1 1 1 1 1\n"
                      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")));
}

TEST(MeshIo, ReadsObjWithTexturesNormalsAndRelativeIndices) {
  expect_tetrahedron(load_mesh(write_temp_file(
      "t.obj",
      "# tetrahedron\no tet\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n"
      "f 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf -4 -1 -2\nusemtl x\ns off\nf 2/1 3/1 4/1\n")));
}

TEST(MeshIo, ReadsAsciiPly) {
  expect_tetrahedron(load_mesh(
      write_temp_file("t.ply",
                      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float "
                      "y\nproperty float z\n"
                      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")));
}

TEST(MeshIo, ReadsBinaryPly) {
  expect_tetrahedron(load_mesh(write_temp_file("t.ply", binary_ply_tetrahedron())));
}

// An ASCII STL tetrahedron whose fourth corner is written as `apex` (three coordinates).
std::string ascii_stl_tetrahedron(const char* apex = "0 0 1") {
  std::string stl = "solid t\n";
  const char* corners[4] = {"0 0 0", "1 0 0", "0 1 0", apex};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : f) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (const int i : t) stl += std::string("vertex ") + corners[i] + "\n";
    stl += "endloop\nendfacet\n";
  }
  return stl + "endsolid t\n";
}

TEST(MeshIo, ReadsAsciiStlAndMergesItsCorners) {
  expect_tetrahedron(load_mesh(write_temp_file("t.stl", ascii_stl_tetrahedron())));
}

TEST(MeshIo, ReadsBinaryStl) {
  expect_tetrahedron(load_mesh(write_temp_file("t.stl", binary_stl_tetrahedron())));
}

TEST(MeshIo, ExtensionIsCaseInsensitive) {
  expect_tetrahedron(load_mesh(write_temp_file("t.OFF", tetra_off)));
}

TEST(MeshIo, TriangulatesPolygons) {
  // A unit cube of six quads: 12 triangles, area 6.
  const auto built = load_mesh(
      write_temp_file("cube.obj",
                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
  EXPECT_EQ(built.mesh.n_faces(), 12);
  EXPECT_EQ(built.report.polygons_triangulated, 6);
  EXPECT_NEAR(built.mesh.total_area(), 6.0, 1e-12);
  EXPECT_EQ(topology(built.mesh).genus, 0);
}

TEST(MeshIo, RefusesMissingFile) {
  EXPECT_THROW(load_mesh(test::temp_dir() / "absent.off"), IoError);
  try {
    load_mesh(test::temp_dir() / "absent.off");
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(MeshIo, RefusesDirectory) {
  const auto dir = test::temp_dir() / "folder.off";
  std::filesystem::create_directories(dir);
  EXPECT_THROW(load_mesh(dir), IoError);
}

TEST(MeshIo, RefusesUnknownFormat) {
  expect_refused<IoError>("mesh.xyz", tetra_off, {"unknown mesh format", ".xyz"});
}

TEST(MeshIo, RefusesEmptyFile) {
  expect_refused<FormatError>("e.off", "", {"empty"});
}

TEST(MeshIo, RefusesWrongMagic) {
  expect_refused<FormatError>("g.off", "garbage\n1 2 3\n", {":1:", "not an OFF file"});
  expect_refused<FormatError>("g.ply", "garbage\n", {"not a PLY file"});
}

TEST(MeshIo, RefusesTruncatedOff) {
  expect_refused<FormatError>(
      "t.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n",
      {"truncated", "declares 4 vertices and 4 faces", "after 4 vertices and 2 faces"});
  expect_refused<FormatError>("t2.off", "OFF\n4 4 6\n0 0 0\n1 0",
                              {":4:", "vertex 1 has 2 coordinates"});
  expect_refused<FormatError>("t3.off", "OFF\n", {"truncated"});
}

TEST(MeshIo, RefusesMalformedNumbers) {
  expect_refused<FormatError>("m.off", "OFF\n4 4 6\n0 0 0\n1 abc 0\n0 1 0\n0 0 1\n",
                              {":4:", "'abc' is not a number"});
  expect_refused<FormatError>("m.obj", "v 0 0 0\nv 1 0 0.5.5\nv 0 1 0\nf 1 2 3\n",
                              {":2:", "'0.5.5' is not a number"});
  expect_refused<FormatError>("h.off", "OFF\nfour 4 6\n", {":2:", "malformed OFF header"});
  expect_refused<FormatError>("f.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
                              {":6:", "declares 3 corners but lists 2"});
}

TEST(MeshIo, RefusesTruncatedPly) {
  expect_refused<FormatError>("t.ply",
                              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
                              "float y\nproperty float z\n"
                              "element face 4\nproperty list uchar int "
                              "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n",
                              {"truncated", "declares 4 vertices and 4 faces"});
  const std::string binary = binary_ply_tetrahedron();
  expect_refused<FormatError>("tb.ply", binary.substr(0, binary.size() - 7),
                              {"truncated", "bytes"});
  expect_refused<FormatError>("th.ply", "ply\nformat ascii 1.0\nelement vertex 4\n",
                              {"no end_header"});
}

TEST(MeshIo, RefusesAsciiStlCoordinatesThatAreNotFiniteNumbers) {
  // "vertex 0 NaN 0" and "vertex 0 1 nan" were accepted ("problems none"): OpenMesh reads a
  // failed number as 0.
  for (const char* bad : {"0 NaN 0", "0 1 nan", "0 inf 1", "0 1 x"})
    expect_refused<FormatError>("n.stl", ascii_stl_tetrahedron(bad),
                                {"n.stl:", "is not a finite number"});
}

TEST(MeshIo, RefusesTruncatedStl) {
  const std::string binary = binary_stl_tetrahedron();
  expect_refused<FormatError>("t.stl", binary.substr(0, binary.size() - 20),
                              {"truncated", "declares 4 triangles"});
  expect_refused<FormatError>("a.stl", "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n",
                              {"truncated", "endsolid"});
  expect_refused<FormatError>("s.stl", binary.substr(0, 40), {"truncated", "84 bytes"});
}

TEST(MeshIo, RefusesNonFiniteCoordinates) {
  expect_refused<MeshError>("n.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
                            {"vertex 1", "non-finite"});
  expect_refused<MeshError>("i.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n",
                            {"vertex 1", "non-finite"});
}

TEST(MeshIo, RefusesFaceIndexOutOfRange) {
  expect_refused<FormatError>("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                              {":6:", "refers to vertex 3", "3 vertices"});
  expect_refused<FormatError>("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
                              {":4:", "vertex 4 (1-based)", "3 vertices"});
  expect_refused<FormatError>("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", {":4:", "'0'"});
  expect_refused<FormatError>("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
                              {":4:", "before the first vertex"});
}

TEST(MeshIo, RefusesMeshWithoutFaces) {
  expect_refused<MeshError>("nf.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", {"no faces"});
  expect_refused<MeshError>("nf.obj", "v 0 0 0\n", {"no faces"});
}

}  // namespace
}  // namespace gics
