// SPDX-License-Identifier: MIT
// Validation and repair steps on triangle soups, used by build_mesh().
#pragma once

#include "gics/core/mesh/mesh_build.h"

#include <array>
#include <string>
#include <vector>

namespace gics::detail {

using Triangle = std::array<int, 3>;

/// Triangles of a soup plus, for each, the input polygon it came from (for messages).
struct TriangleSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<Triangle> triangles;
  std::vector<long long> polygon_of;  // #triangles
};

/// Throws MeshError on a non-finite coordinate, a polygon of fewer than 3 corners or an index
/// out of range.
void check_points_and_indices(const PolygonSoup& soup, const std::string& prefix);

/// Number of vertices whose coordinates equal those of a lower-numbered vertex; fills
/// `representative` (#points) with the lowest-numbered vertex at the same coordinates.
long long find_duplicate_vertices(const std::vector<std::array<double, 3>>& points,
                                  std::vector<int>& representative);

/// Fan triangulation; returns the number of polygons with more than 3 corners.
long long triangulate(const PolygonSoup& soup, TriangleSoup& out);

/// Throws MeshError on a triangle that repeats a vertex or has (near) zero area, on two
/// triangles with the same three vertices, on an edge with more than two faces, and on a
/// vertex whose faces form more than one fan.
void check_triangles(const TriangleSoup& soup, double degenerate_tolerance,
                     const std::string& prefix);

/// Result of orient_consistently().
struct Orientation {
  long long inconsistent_edges = 0;  // interior edges whose two faces run the same way, before
  long long faces_flipped = 0;
};

/// Flips triangles so that each connected component is consistently oriented, keeping the
/// majority orientation of each component. Throws MeshError on a non-orientable component.
/// Precondition: check_triangles() passed.
Orientation orient_consistently(TriangleSoup& soup, const std::string& prefix);

}  // namespace gics::detail
