// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <sys/stat.h>

namespace gics {
namespace {

// 4 × 4 cells on [0, 4]²: vertex (i, j) is j·5 + i at (i, j, 0); 25 vertices, 32 faces.
const Mesh& grid() {
  static const Mesh mesh = procedural::plane_patch(4.0, 4.0, 4, 4);
  return mesh;
}

int vid(int i, int j) {
  return j * 5 + i;
}

/// A face containing all the given vertices.
int face_with(const Mesh& mesh, std::initializer_list<int> vertices) {
  for (int f = 0; f < mesh.n_faces(); ++f) {
    bool all = true;
    for (const int v : vertices) all = all && (mesh.F().row(f).array() == v).any();
    if (all) return f;
  }
  return -1;
}

/// Barycentrics on face f of the point with the given weights on vertices.
SurfacePoint point_on(const Mesh& mesh, int f, std::map<int, double> weights) {
  SurfacePoint p;
  p.face = f;
  for (int k = 0; k < 3; ++k)
    p.bary[k] = weights.count(mesh.F()(f, k)) ? weights[mesh.F()(f, k)] : 0.0;
  return p;
}

std::string error_of(const Source& source) {
  try {
    validate(source, grid());
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

std::string parse_error(const std::string& spec) {
  try {
    parse_source(spec, grid());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Source, FixtureSizes) {
  ASSERT_EQ(grid().n_vertices(), 25);
  ASSERT_EQ(grid().n_faces(), 32);
}

TEST(Source, ParsesVertexAndFacePoint) {
  const Source v = parse_source("v:12", grid());
  ASSERT_EQ(v.elements.size(), 1u);
  EXPECT_EQ(std::get<int>(v.elements[0]), 12);

  const Source f = parse_source("f:7:0.2,0.3", grid());
  const auto& p = std::get<SurfacePoint>(f.elements[0]);
  EXPECT_EQ(p.face, 7);
  EXPECT_DOUBLE_EQ(p.bary[0], 0.2);
  EXPECT_DOUBLE_EQ(p.bary[1], 0.3);
  EXPECT_NEAR(p.bary[2], 0.5, 1e-15);
}

TEST(Source, BadSyntaxQuotesTheSpec) {
  for (const std::string spec :
       {"x:1", "v:", "v:1.5", "v:abc", "f:3", "f:3:0.2", "f:3:0.2;0.3", "poly:", ""}) {
    const std::string msg = parse_error(spec);
    EXPECT_NE(msg.find("'" + spec + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("v:VERTEX, f:FACE:B0,B1 or poly:FILE"), std::string::npos) << msg;
  }
}

TEST(Source, OutOfRangeIds) {
  EXPECT_EQ(parse_error("v:9000"),
            "source 'v:9000': vertex 9000 out of range (mesh has 25 vertices)");
  EXPECT_EQ(parse_error("v:-1"), "source 'v:-1': vertex -1 out of range (mesh has 25 vertices)");
  EXPECT_EQ(parse_error("f:32:0.2,0.3"),
            "source 'f:32:0.2,0.3': face 32 out of range (mesh has 32 faces)");
  Source s{{SourceElement(3), SourceElement(4), SourceElement(9000)}};
  EXPECT_EQ(error_of(s), "source element 2: vertex 9000 out of range (mesh has 25 vertices)");
  EXPECT_EQ(error_of(Source::point({40, {1, 0, 0}})),
            "source element 0: face 40 out of range (mesh has 32 faces)");
}

TEST(Source, BadBarycentrics) {
  EXPECT_NE(parse_error("f:3:0.7,0.6").find("are negative"), std::string::npos);
  EXPECT_NE(error_of(Source::point({3, {0.5, 0.5, 0.5}})).find("sum to 1.5, not 1"),
            std::string::npos);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(Source::point({3, {nan, 0.5, 0.5}})).find("not finite"), std::string::npos);
  EXPECT_NE(error_of(Source::point({3, {-0.1, 0.6, 0.5}})).find("source element 0: "),
            std::string::npos);
  // Within the stated tolerance of 1e-6 a sum is accepted.
  EXPECT_EQ(error_of(Source::point({3, {0.2, 0.3, 0.5 + 5e-7}})), "");
  EXPECT_EQ(error_of(Source{}), "source is empty (no vertex, point or polyline)");
}

TEST(Source, PolylineValidation) {
  SurfacePolyline one;
  one.points.push_back(vertex_point(grid(), 0));
  EXPECT_NE(error_of(Source::polyline(one)).find("at least 2"), std::string::npos);

  SurfacePolyline apart;
  for (const int v : {vid(0, 0), vid(1, 0), vid(3, 3)})
    apart.points.push_back(vertex_point(grid(), v));
  EXPECT_EQ(error_of(Source::polyline(apart)),
            "source element 0: polyline point 1 and 2 share no face: the segment would leave the "
            "surface");

  // Two points on the same interior edge, given in the two different faces of that edge.
  const int a = vid(1, 1), b = vid(2, 1);
  std::vector<int> sides;
  for (int f = 0; f < grid().n_faces(); ++f)
    if ((grid().F().row(f).array() == a).any() && (grid().F().row(f).array() == b).any())
      sides.push_back(f);
  ASSERT_EQ(sides.size(), 2u);
  const int f1 = sides[0], f2 = sides[1];
  SurfacePolyline edge;
  edge.points = {point_on(grid(), f1, {{a, 0.9}, {b, 0.1}}),
                 point_on(grid(), f2, {{a, 0.2}, {b, 0.8}})};
  EXPECT_EQ(error_of(Source::polyline(edge)), "");
}

TEST(Source, PolylineFile) {
  const auto path = test::write_temp_file(
      "line.txt",
      "# a feature line\n"
      "v:0\n"
      "\n"
      "v:1   # along the bottom edge\n" +
          std::to_string(face_with(grid(), {vid(1, 0), vid(2, 1)})) + " 0.3 0.3\n");
  const Source s = parse_source("poly:" + path.string(), grid());
  EXPECT_EQ(std::get<SurfacePolyline>(s.elements[0]).points.size(), 3u);

  const auto bad = test::write_temp_file("bad.txt", "v:0\nv:1\n3 0.2\n");
  EXPECT_EQ(parse_error("poly:" + bad.string()),
            bad.string() + ":3: expected 'FACE B0 B1' or 'v:VERTEX', got '3 0.2'");
  const auto range = test::write_temp_file("range.txt", "v:0\n\nv:77\n");
  EXPECT_EQ(parse_error("poly:" + range.string()),
            range.string() + ":3: vertex 77 out of range (mesh has 25 vertices)");
  const auto jump = test::write_temp_file("jump.txt", "v:0\nv:24\n");
  EXPECT_EQ(parse_error("poly:" + jump.string()),
            jump.string() +
                ":2: polyline point 0 and 1 share no face: the segment would leave the surface");
  const auto single = test::write_temp_file("single.txt", "# only\nv:3\n");
  EXPECT_NE(parse_error("poly:" + single.string()).find("at least 2"), std::string::npos);

  const std::string missing = (test::temp_dir() / "missing.txt").string();
  try {
    parse_source("poly:" + missing, grid());
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(Source, PolylineFilesThatAreNotFilesOrTooLargeAreRefusedUnread) {
  // A sparse file past the limit: refused by its size, before a byte of it is read.
  const auto big = test::temp_dir() / "big.poly";
  std::ofstream(big) << "v:0\nv:1\n";
  std::filesystem::resize_file(big, kMaxPolylineFileBytes + 1);
  const std::string message = parse_error("poly:" + big.string());
  EXPECT_NE(message.find("64 MiB"), std::string::npos) << message;
  const auto fifo = test::temp_dir() / "pipe.poly";  // read, it would block forever
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ASSERT_THROW(check_polyline_file(fifo), IoError);
  EXPECT_NE(parse_error("poly:" + fifo.string()).find("not a regular file"), std::string::npos);
  EXPECT_THROW(check_polyline_file(test::temp_dir()), IoError);
  EXPECT_THROW(check_polyline_file(test::temp_dir() / "missing.poly"), IoError);
}

TEST(Source, VertexPointAndPosition) {
  for (int v = 0; v < grid().n_vertices(); ++v) {
    const SurfacePoint p = vertex_point(grid(), v);
    EXPECT_EQ(p.bary.sum(), 1.0);
    EXPECT_EQ((position(grid(), p) - grid().V().row(v).transpose()).norm(), 0.0);
  }
  EXPECT_THROW(vertex_point(grid(), 25), InvalidArgument);
}

TEST(Source, SegmentsCutPerFace) {
  Source s;
  s.elements.emplace_back(vid(2, 2));
  SurfacePolyline line;
  for (const int v : {vid(0, 0), vid(1, 1), vid(2, 1)})
    line.points.push_back(vertex_point(grid(), v));
  s.elements.emplace_back(line);
  const auto pieces = source_segments(grid(), s);
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_EQ(pieces[0].a_bary, pieces[0].b_bary);
  const Eigen::Vector3d ends[2][2] = {{{0, 0, 0}, {1, 1, 0}}, {{1, 1, 0}, {2, 1, 0}}};
  for (int i = 0; i < 2; ++i) {
    const auto& piece = pieces[1 + i];
    EXPECT_NEAR((position(grid(), {piece.face, piece.a_bary}) - ends[i][0]).norm(), 0.0, 1e-14);
    EXPECT_NEAR((position(grid(), {piece.face, piece.b_bary}) - ends[i][1]).norm(), 0.0, 1e-14);
  }
}

std::map<int, double> seeds_of(const Source& s) {
  std::map<int, double> out;
  for (const auto& [v, d] : seed_distances(grid(), s)) {
    EXPECT_FALSE(out.count(v)) << "vertex " << v << " seeded twice";
    out[v] = d;
  }
  return out;
}

TEST(Source, SeedsOfAVertexAreItsOneRingEdges) {
  const int c = vid(2, 2);
  const auto seeds = seeds_of(Source::vertex(c));
  EXPECT_EQ(seeds.size(), 7u);  // the vertex and its six neighbours
  for (const auto& [v, d] : seeds)
    EXPECT_NEAR(d, (grid().V().row(v) - grid().V().row(c)).norm(), 1e-14);
  EXPECT_EQ(seeds.at(c), 0.0);
}

TEST(Source, SeedsOfAPointAreEuclidean) {
  const int f = face_with(grid(), {vid(1, 1), vid(2, 1), vid(2, 2)});
  const SurfacePoint p{f, {0.2, 0.3, 0.5}};
  const Eigen::Vector3d x = position(grid(), p);
  const auto seeds = seeds_of(Source::point(p));
  ASSERT_EQ(seeds.size(), 3u);
  for (const auto& [v, d] : seeds)
    EXPECT_NEAR(d, (grid().V().row(v).transpose() - x).norm(), 1e-14);
}

TEST(Source, SeedsOfASegmentAreDistancesToIt) {
  // Along the interior edge from (1,1) to (2,1): both faces of the edge are seeded.
  SurfacePolyline line;
  line.points = {vertex_point(grid(), vid(1, 1)), vertex_point(grid(), vid(2, 1))};
  const auto seeds = seeds_of(Source::polyline(line));
  EXPECT_EQ(seeds.size(), 4u);
  for (const auto& [v, d] : seeds) {
    const Eigen::Vector3d x = grid().V().row(v);
    const double t = std::clamp(x.x() - 1.0, 0.0, 1.0);
    EXPECT_NEAR(d, (x - Eigen::Vector3d(1.0 + t, 1.0, 0.0)).norm(), 1e-14);
  }
  // A set source takes the minimum per vertex.
  Source both = Source::polyline(line);
  both.elements.emplace_back(vid(2, 2));
  const auto mins = seeds_of(both);
  EXPECT_EQ(mins.at(vid(2, 1)), 0.0);
  EXPECT_EQ(mins.at(vid(2, 2)), 0.0);
}

}  // namespace
}  // namespace gics
