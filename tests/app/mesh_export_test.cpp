// SPDX-License-Identifier: MIT
// app::mesh_export: a coloured mesh reads back (header, positions, colours through the
// colormap at the range's ends, the values, the faces), polylines as OBJ and PLY.
#include "gics/app/mesh_export.h"

#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"
#include "gics/render/colormap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

namespace gics {
namespace {

template <typename T>
T take(const std::string& bytes, std::size_t& at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

TEST(MeshExport, AColoredPlyCarriesTheColoursAsDrawnAndTheValues) {
  const Mesh plane = procedural::plane_patch(1.0, 1.0, 3, 3);
  const int n = plane.n_vertices();
  std::vector<float> values(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) values[static_cast<std::size_t>(v)] = static_cast<float>(v);
  values[1] = std::numeric_limits<float>::infinity();  // unreached: the base colour
  render::ScalarStyle style;
  style.colormap = render::Colormap::viridis;
  style.min = 2.0f;
  style.max = 10.0f;
  const render::Rgb base{0.5f, 0.25f, 1.0f};
  const std::string ply = app::colored_mesh_ply(plane, values, style, base, "a\ntest");
  const std::size_t end = ply.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = ply.substr(0, end);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\ncomment a test\n", 0), 0u);
  EXPECT_NE(header.find("element vertex " + std::to_string(n)), std::string::npos);
  EXPECT_NE(header.find("property float value"), std::string::npos);
  EXPECT_NE(header.find("element face " + std::to_string(plane.n_faces())), std::string::npos);
  std::size_t at = end + std::strlen("end_header\n");
  const auto byte = [](float c) { return static_cast<int>(std::lround(c * 255.0f)); };
  for (int v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(take<float>(ply, at), static_cast<float>(plane.V()(v, k)));
    const int r = take<std::uint8_t>(ply, at), g = take<std::uint8_t>(ply, at),
              b = take<std::uint8_t>(ply, at);
    const float value = take<float>(ply, at);
    if (v == 1) {
      EXPECT_TRUE(std::isinf(value));
      EXPECT_EQ(r, byte(base[0]));
      EXPECT_EQ(b, byte(base[2]));
      continue;
    }
    EXPECT_EQ(value, static_cast<float>(v));
    // clamped to the range's ends: below min the first colour, above max the last
    const float t = std::clamp((value - style.min) / (style.max - style.min), 0.0f, 1.0f);
    const render::Rgb c = render::colormap_color(style.colormap, t);
    EXPECT_EQ(r, byte(c[0])) << v;
    EXPECT_EQ(g, byte(c[1])) << v;
    EXPECT_EQ(b, byte(c[2])) << v;
  }
  for (int f = 0; f < plane.n_faces(); ++f) {
    ASSERT_EQ(take<std::uint8_t>(ply, at), 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(take<std::int32_t>(ply, at), plane.F()(f, k));
  }
  EXPECT_EQ(at, ply.size());  // nothing more, nothing less
  values.pop_back();
  EXPECT_THROW(app::colored_mesh_ply(plane, values, style, base, ""), InvalidArgument);
}

TEST(MeshExport, PolylinesAsObjLinesAndPlyEdges) {
  std::vector<app::Polyline> curves(2);
  curves[0].points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  curves[0].closed = true;
  curves[1].points = {{0, 0, 2}, {0.125, 0, 2}};
  const std::string obj = app::polylines_obj(curves, "two curves");
  EXPECT_EQ(obj.rfind("# two curves\n", 0), 0u);
  EXPECT_NE(obj.find("v 0.125 0 2\n"), std::string::npos);
  EXPECT_NE(obj.find("l 1 2 3 1\n"), std::string::npos);  // closed: back to its first
  EXPECT_NE(obj.find("l 4 5\n"), std::string::npos);
  const std::string ply = app::polylines_ply(curves, "two curves");
  EXPECT_NE(ply.find("element vertex 5\n"), std::string::npos);
  EXPECT_NE(ply.find("element edge 4\n"), std::string::npos);  // 3 around the loop, 1 open
  EXPECT_NE(ply.find("\n2 0\n"), std::string::npos);
  EXPECT_NE(ply.find("\n3 4\n"), std::string::npos);
}

}  // namespace
}  // namespace gics
