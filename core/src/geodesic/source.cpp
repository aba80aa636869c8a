// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/source.h"

#include "gics/core/support/error.h"
#include "support/regular_file.h"
#include "support/text_lines.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace gics {
namespace {

constexpr double kSumTolerance = 1e-6;        // |b0 + b1 + b2 - 1| allowed
constexpr double kNegativeTolerance = 1e-12;  // rounding of 1 - b0 - b1 is not "negative"
constexpr double kZero = 1e-9;                // a barycentric this small puts the point on an edge

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string bary_text(const Eigen::Vector3d& b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", b[0], b[1], b[2]);
  return buf;
}

std::optional<std::string> vertex_problem(const Mesh& mesh, long long v) {
  if (v < 0 || v >= mesh.n_vertices())
    return "vertex " + std::to_string(v) + " out of range (mesh has " +
           std::to_string(mesh.n_vertices()) + " vertices)";
  if (mesh.halfedges().is_isolated(TriMesh::VertexHandle(static_cast<int>(v))))
    return "vertex " + std::to_string(v) + " is used by no face";
  return std::nullopt;
}

std::optional<std::string> point_problem(const Mesh& mesh, const SurfacePoint& p) {
  if (p.face < 0 || p.face >= mesh.n_faces())
    return "face " + std::to_string(p.face) + " out of range (mesh has " +
           std::to_string(mesh.n_faces()) + " faces)";
  const Eigen::Vector3d& b = p.bary;
  const std::string what =
      "barycentric coordinates " + bary_text(b) + " on face " + std::to_string(p.face);
  if (!b.allFinite()) return what + " are not finite";
  if (b.minCoeff() < -kNegativeTolerance) return what + " are negative";
  if (std::abs(b.sum() - 1.0) > kSumTolerance) return what + " sum to " + num(b.sum()) + ", not 1";
  return std::nullopt;
}

/// Barycentrics with rounding noise removed: clamped to [0, 1] and renormalized.
Eigen::Vector3d clean_bary(const Eigen::Vector3d& b) {
  Eigen::Vector3d c = b.cwiseMax(0.0);
  for (int k = 0; k < 3; ++k)
    if (c[k] <= kZero) c[k] = 0.0;
  return c / c.sum();
}

}  // namespace

std::vector<int> touching_faces(const Mesh& mesh, const SurfacePoint& p) {
  const TriMesh& m = mesh.halfedges();
  const Eigen::Vector3d b = clean_bary(p.bary);
  std::vector<int> corners;
  for (int k = 0; k < 3; ++k)
    if (b[k] > 0.0) corners.push_back(mesh.F()(p.face, k));
  std::vector<int> faces;
  if (corners.size() == 1) {
    for (const auto fh : m.vf_range(TriMesh::VertexHandle(corners[0]))) faces.push_back(fh.idx());
  } else {
    faces.push_back(p.face);
    if (corners.size() == 2)
      for (const auto heh : m.fh_range(TriMesh::FaceHandle(p.face))) {
        const int from = m.from_vertex_handle(heh).idx(), to = m.to_vertex_handle(heh).idx();
        const bool on_edge =
            (from == corners[0] && to == corners[1]) || (from == corners[1] && to == corners[0]);
        const auto other = m.opposite_face_handle(heh);
        if (on_edge && other.is_valid()) faces.push_back(other.idx());
      }
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

Eigen::Vector3d bary_in_face(const Mesh& mesh, const SurfacePoint& p, int face) {
  const Eigen::Vector3d b = clean_bary(p.bary);
  if (face == p.face) return b;
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (b[k] == 0.0) continue;
    int j = 0;
    while (j < 3 && mesh.F()(face, j) != mesh.F()(p.face, k)) ++j;
    GICS_CHECK(j < 3, "surface point re-expressed in a face that does not contain it");
    out[j] = b[k];
  }
  return out;
}

namespace {

/// A face containing both points (preferring p's own face, then q's), or -1.
int common_face(const Mesh& mesh, const SurfacePoint& p, const SurfacePoint& q) {
  const std::vector<int> fp = touching_faces(mesh, p), fq = touching_faces(mesh, q);
  const auto has = [](const std::vector<int>& v, int f) {
    return std::binary_search(v.begin(), v.end(), f);
  };
  if (has(fq, p.face)) return p.face;
  if (has(fp, q.face)) return q.face;
  for (const int f : fp)
    if (has(fq, f)) return f;
  return -1;
}

std::string share_no_face(std::size_t i) {
  return "polyline point " + std::to_string(i) + " and " + std::to_string(i + 1) +
         " share no face: the segment would leave the surface";
}

std::optional<std::string> element_problem(const Mesh& mesh, const SourceElement& element) {
  if (const int* v = std::get_if<int>(&element)) return vertex_problem(mesh, *v);
  if (const auto* p = std::get_if<SurfacePoint>(&element)) return point_problem(mesh, *p);
  const auto& line = std::get<SurfacePolyline>(element);
  if (line.points.size() < 2)
    return "polyline has " + std::to_string(line.points.size()) + " point" +
           (line.points.size() == 1 ? "" : "s") + " (at least 2 needed)";
  for (std::size_t i = 0; i < line.points.size(); ++i)
    if (auto problem = point_problem(mesh, line.points[i]))
      return "polyline point " + std::to_string(i) + ": " + *problem;
  for (std::size_t i = 0; i + 1 < line.points.size(); ++i)
    if (common_face(mesh, line.points[i], line.points[i + 1]) < 0) return share_no_face(i);
  return std::nullopt;
}

double point_segment_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (x - (a + t * ab)).norm();
}

[[noreturn]] void bad_syntax(std::string_view spec) {
  throw InvalidArgument("bad source '" + std::string(spec) +
                        "': expected v:VERTEX, f:FACE:B0,B1 or poly:FILE");
}

std::string joined(const std::vector<std::string_view>& tokens) {
  std::string s;
  for (const auto t : tokens) s += (s.empty() ? "" : " ") + std::string(t);
  return s;
}

SurfacePolyline read_polyline(const std::string& path, const Mesh& mesh) {
  check_polyline_file(path);
  const std::string text = detail::read_file(path);
  detail::TextLines lines(text);
  SurfacePolyline line;
  std::vector<long long> line_numbers;
  while (lines.next()) {
    const auto& t = lines.tokens();
    const std::string where = path + ":" + std::to_string(lines.line()) + ": ";
    long long face = 0, v = 0;
    SurfacePoint p;
    if (t.size() == 1 && t[0].starts_with("v:") && detail::parse_integer(t[0].substr(2), v)) {
      if (auto problem = vertex_problem(mesh, v)) throw InvalidArgument(where + *problem);
      p = vertex_point(mesh, static_cast<int>(v));
    } else if (t.size() == 3 && detail::parse_integer(t[0], face) &&
               detail::parse_double(t[1], p.bary[0]) && detail::parse_double(t[2], p.bary[1])) {
      p.face = face < 0 || face >= mesh.n_faces() ? -1 : static_cast<int>(face);
      p.bary[2] = 1.0 - p.bary[0] - p.bary[1];
      if (p.face < 0)
        throw InvalidArgument(where + "face " + std::to_string(face) + " out of range (mesh has " +
                              std::to_string(mesh.n_faces()) + " faces)");
      if (auto problem = point_problem(mesh, p)) throw InvalidArgument(where + *problem);
    } else {
      throw InvalidArgument(where + "expected 'FACE B0 B1' or 'v:VERTEX', got '" + joined(t) + "'");
    }
    if (!line.points.empty() && common_face(mesh, line.points.back(), p) < 0)
      throw InvalidArgument(where + share_no_face(line.points.size() - 1));
    line.points.push_back(p);
  }
  if (line.points.size() < 2)
    throw InvalidArgument(path + ": polyline has " + std::to_string(line.points.size()) + " point" +
                          (line.points.size() == 1 ? "" : "s") + " (at least 2 needed)");
  return line;
}

}  // namespace

void check_polyline_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    throw IoError(path.string() + ": cannot open the polyline file: " +
                  (ec ? ec.message() : std::string("no such file")));
  if (std::filesystem::is_directory(status))
    throw IoError(path.string() + ": is a directory, not a polyline file");
  if (!std::filesystem::is_regular_file(status))
    throw IoError(path.string() + ": not a regular file (a device or pipe); polylines are read " +
                  "from files");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxPolylineFileBytes)
    throw IoError(path.string() + ": " + std::to_string(bytes >> 20) + " MiB, above the limit of " +
                  std::to_string(kMaxPolylineFileBytes >> 20) + " MiB for a polyline file");
}

void validate(const Source& source, const Mesh& mesh) {
  if (source.elements.empty())
    throw InvalidArgument("source is empty (no vertex, point or polyline)");
  for (std::size_t i = 0; i < source.elements.size(); ++i)
    if (auto problem = element_problem(mesh, source.elements[i]))
      throw InvalidArgument("source element " + std::to_string(i) + ": " + *problem);
}

Eigen::Vector3d position(const Mesh& mesh, const SurfacePoint& p) {
  const auto& F = mesh.F();
  const auto& V = mesh.V();
  return p.bary[0] * V.row(F(p.face, 0)).transpose() + p.bary[1] * V.row(F(p.face, 1)).transpose() +
         p.bary[2] * V.row(F(p.face, 2)).transpose();
}

SurfacePoint vertex_point(const Mesh& mesh, int v) {
  if (auto problem = vertex_problem(mesh, v)) throw InvalidArgument(*problem);
  const int face = (*mesh.halfedges().vf_range(TriMesh::VertexHandle(v)).begin()).idx();
  SurfacePoint p;
  p.face = face;
  p.bary.setZero();
  for (int k = 0; k < 3; ++k)
    if (mesh.F()(face, k) == v) p.bary[k] = 1.0;
  GICS_CHECK(p.bary.sum() == 1.0, "vertex_point: face does not contain its vertex");
  return p;
}

std::vector<SourceSegment> source_segments(const Mesh& mesh, const Source& source) {
  std::vector<SourceSegment> pieces;
  for (const SourceElement& element : source.elements) {
    if (const int* v = std::get_if<int>(&element)) {
      const SurfacePoint p = vertex_point(mesh, *v);
      pieces.push_back({p.face, p.bary, p.bary});
    } else if (const auto* p = std::get_if<SurfacePoint>(&element)) {
      const Eigen::Vector3d b = clean_bary(p->bary);
      pieces.push_back({p->face, b, b});
    } else {
      const auto& points = std::get<SurfacePolyline>(element).points;
      for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        const int face = common_face(mesh, points[i], points[i + 1]);
        GICS_CHECK(face >= 0, "source_segments: polyline not validated");
        pieces.push_back(
            {face, bary_in_face(mesh, points[i], face), bary_in_face(mesh, points[i + 1], face)});
      }
    }
  }
  return pieces;
}

std::vector<std::pair<int, double>> seed_distances(const Mesh& mesh, const Source& source) {
  std::vector<std::pair<int, double>> seeds;
  for (const SourceSegment& piece : source_segments(mesh, source)) {
    const SurfacePoint pa{piece.face, piece.a_bary}, pb{piece.face, piece.b_bary};
    const Eigen::Vector3d a = position(mesh, pa), b = position(mesh, pb);
    // The piece lies in every face containing both ends (both faces of an edge it runs along,
    // the one-ring of a vertex); distances inside each are exact.
    const std::vector<int> fa = touching_faces(mesh, pa), fb = touching_faces(mesh, pb);
    std::vector<int> faces;
    std::set_intersection(fa.begin(), fa.end(), fb.begin(), fb.end(), std::back_inserter(faces));
    for (const int f : faces)
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F()(f, k);
        seeds.emplace_back(v, point_segment_distance(mesh.V().row(v).transpose(), a, b));
      }
  }
  std::sort(seeds.begin(), seeds.end());  // by vertex, then distance: the first is the minimum
  seeds.erase(std::unique(seeds.begin(), seeds.end(),
                          [](const auto& x, const auto& y) { return x.first == y.first; }),
              seeds.end());
  return seeds;
}

Source parse_source(std::string_view spec, const Mesh& mesh) {
  const std::string quoted = "source '" + std::string(spec) + "': ";
  Source source;
  if (spec.starts_with("v:")) {
    long long v = 0;
    if (!detail::parse_integer(spec.substr(2), v)) bad_syntax(spec);
    if (auto problem = vertex_problem(mesh, v)) throw InvalidArgument(quoted + *problem);
    source.elements.emplace_back(static_cast<int>(v));
  } else if (spec.starts_with("f:")) {
    const std::string_view rest = spec.substr(2);
    const std::size_t colon = rest.find(':');
    if (colon == std::string_view::npos) bad_syntax(spec);
    const std::string_view coords = rest.substr(colon + 1);
    const std::size_t comma = coords.find(',');
    long long face = 0;
    SurfacePoint p;
    if (comma == std::string_view::npos || !detail::parse_integer(rest.substr(0, colon), face) ||
        !detail::parse_double(coords.substr(0, comma), p.bary[0]) ||
        !detail::parse_double(coords.substr(comma + 1), p.bary[1]))
      bad_syntax(spec);
    if (face < 0 || face >= mesh.n_faces())
      throw InvalidArgument(quoted + "face " + std::to_string(face) + " out of range (mesh has " +
                            std::to_string(mesh.n_faces()) + " faces)");
    p.face = static_cast<int>(face);
    p.bary[2] = 1.0 - p.bary[0] - p.bary[1];
    if (auto problem = point_problem(mesh, p)) throw InvalidArgument(quoted + *problem);
    source.elements.emplace_back(p);
  } else if (spec.starts_with("poly:") && spec.size() > 5) {
    source.elements.emplace_back(read_polyline(std::string(spec.substr(5)), mesh));
  } else {
    bad_syntax(spec);
  }
  validate(source, mesh);
  return source;
}

}  // namespace gics
