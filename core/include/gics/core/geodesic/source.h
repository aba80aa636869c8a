// SPDX-License-Identifier: MIT
// Sources of geodesic distance fields: vertices, surface points, polylines on the surface and
// any set of them (METHOD.md, "Source Ω").
#pragma once

#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace gics {

/// A point on the surface: a face and barycentric coordinates w.r.t. the face's corners in
/// Mesh::F() order (non-negative, summing to 1).
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d bary = Eigen::Vector3d(1.0, 0.0, 0.0);
};

/// A polyline on the surface: consecutive points lie on a common face (or edge) and are joined
/// by the straight segment inside it. At least two points.
struct SurfacePolyline {
  std::vector<SurfacePoint> points;
};

/// One element of a source.
using SourceElement = std::variant<int /* vertex id */, SurfacePoint, SurfacePolyline>;

/// A source: the union of its elements (a single vertex, a point, a polyline, or a set).
struct Source {
  std::vector<SourceElement> elements;

  static Source vertex(int v) { return Source{{SourceElement(v)}}; }
  static Source point(SurfacePoint p) { return Source{{SourceElement(std::move(p))}}; }
  static Source polyline(SurfacePolyline l) { return Source{{SourceElement(std::move(l))}}; }
};

/// Throws InvalidArgument naming the element when the source is empty, a vertex or face id is
/// out of range, barycentrics are negative, non-finite or do not sum to 1 (±1e-6), or two
/// consecutive polyline points share no face (the segment would leave the surface).
void validate(const Source& source, const Mesh& mesh);

/// Position in space of a surface point.
Eigen::Vector3d position(const Mesh& mesh, const SurfacePoint& p);

/// The surface point of vertex v (a face of its one-ring with a unit barycentric).
SurfacePoint vertex_point(const Mesh& mesh, int v);

/// Every face that contains the point, sorted: its own face, the neighbour across the edge it
/// lies on, or the one-ring of the vertex it sits at (barycentrics up to 1e-9 count as 0).
std::vector<int> touching_faces(const Mesh& mesh, const SurfacePoint& p);

/// The barycentrics of p with respect to `face`, which must be one of touching_faces(p).
Eigen::Vector3d bary_in_face(const Mesh& mesh, const SurfacePoint& p, int face);

/// A straight piece of a source inside one face: from a to b (a == b for an isolated point).
struct SourceSegment {
  int face = -1;
  Eigen::Vector3d a_bary, b_bary;
};

/// The source cut into pieces inside single faces; vertices become zero-length pieces.
/// Precondition: validate() passed.
std::vector<SourceSegment> source_segments(const Mesh& mesh, const Source& source);

/// Exact geodesic distances from the source to the corners of every face the source touches,
/// measured inside that face (straight lines in the face plane): the seeds that front
/// propagation methods start from. Pairs (vertex, distance), one per vertex, minimum taken.
std::vector<std::pair<int, double>> seed_distances(const Mesh& mesh, const Source& source);

/// The largest polyline file read: 64 MiB, about two million points, far beyond any curve on a
/// mesh; a larger file is refused before it is read.
inline constexpr std::uintmax_t kMaxPolylineFileBytes = std::uintmax_t{64} << 20;

/// Throws IoError unless `path` is a regular file (not a folder, device or FIFO such as
/// /dev/zero) of at most kMaxPolylineFileBytes; reads nothing. parse_source() calls it.
void check_polyline_file(const std::filesystem::path& path);

/// Parses the CLI syntax of DESIGN.md §4: "v:123", "f:77:0.2,0.3" (b0, b1; b2 = 1 - b0 - b1)
/// or "poly:FILE" (one "face b0 b1" or "v:i" point a line, '#' comments). Validates against
/// the mesh. Throws InvalidArgument (bad syntax, bad ids) or IoError (unreadable file, or one
/// check_polyline_file() refuses).
Source parse_source(std::string_view spec, const Mesh& mesh);

}  // namespace gics
