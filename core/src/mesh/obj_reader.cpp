// SPDX-License-Identifier: MIT
#include "gics/core/support/error.h"
#include "readers.h"
#include "support/text_lines.h"

namespace gics::detail {
PolygonSoup read_obj(const std::string& path, const std::string& text, const ReadLimits& limits) {
  TextLines lines(text, &limits.progress);
  PolygonSoup soup;
  std::vector<long long> face_lines;
  while (lines.next()) {
    const auto& t = lines.tokens();
    if (t[0] == "v") {
      std::array<double, 3> p{};
      if (t.size() < 4)
        throw FormatError(at(path, lines.line()) + "vertex has " + std::to_string(t.size() - 1) +
                          " coordinates, expected 3");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(t[k + 1], p[k]))
          throw FormatError(at(path, lines.line()) + "'" + std::string(t[k + 1].substr(0, 40)) +
                            "' is not a number");
      if (static_cast<long long>(soup.points.size()) >= limits.max_faces)
        throw FormatError(at(path, lines.line()) + "more than " + std::to_string(limits.max_faces) +
                          " vertices, the limit" + limits.raise_hint());
      soup.points.push_back(p);
    } else if (t[0] == "f") {
      std::vector<long long> polygon;
      polygon.reserve(t.size() - 1);
      for (size_t k = 1; k < t.size(); ++k) {
        const std::string_view corner = t[k].substr(0, t[k].find('/'));
        long long index = 0;
        if (!parse_integer(corner, index) || index == 0)
          throw FormatError(at(path, lines.line()) + "'" + std::string(t[k].substr(0, 40)) +
                            "' is not a vertex reference (1-based, or negative relative)");
        const auto n = static_cast<long long>(soup.points.size());
        polygon.push_back(index > 0 ? index - 1 : n + index);
        if (index < 0 && n + index < 0)
          throw FormatError(at(path, lines.line()) + "relative vertex reference " +
                            std::to_string(index) + " points before the first vertex");
      }
      if (polygon.size() < 3)
        throw FormatError(at(path, lines.line()) + "face has " + std::to_string(polygon.size()) +
                          " corners; a face needs at least 3");
      if (static_cast<long long>(soup.polygons.size()) >= limits.max_faces)
        throw FormatError(at(path, lines.line()) + "more than " + std::to_string(limits.max_faces) +
                          " faces, the limit" + limits.raise_hint());
      soup.polygons.push_back(std::move(polygon));
      face_lines.push_back(lines.line());
    }
    // Every other statement (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) carries nothing we use.
  }
  const auto n = static_cast<long long>(soup.points.size());
  for (size_t f = 0; f < soup.polygons.size(); ++f)
    for (const long long v : soup.polygons[f])
      if (v >= n)
        throw FormatError(at(path, face_lines[f]) + "face refers to vertex " +
                          std::to_string(v + 1) + " (1-based), but the file has " +
                          std::to_string(n) + " vertices");
  return soup;
}

}  // namespace gics::detail
