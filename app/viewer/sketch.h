// SPDX-License-Identifier: MIT
// Feature polylines sketched by clicks: consecutive clicked points are joined along the surface by
// the shortest path on the mesh's edge graph (Dijkstra), or by exact geodesic paths ("snap to
// geodesics"), so the result is a valid SurfacePolyline (every two consecutive points share a
// face).
#pragma once

#include "gics/core/geodesic/geodesic_path.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"

#include <optional>
#include <vector>

namespace gics::viewer {

/// The polyline through `clicks` (≥ 1 point, in order): each click, its face's corner nearest to
/// it, the edge path to the next click's nearest corner, and so on. Repeated points are dropped.
/// Fewer than two distinct points give an empty polyline.
SurfacePolyline sketch_polyline(const Mesh& mesh, const std::vector<SurfacePoint>& clicks);

/// The polyline through `clicks` snapped to geodesics: segment i (clicks[i] → clicks[i + 1]) is
/// paths[i]'s points where it is given and reachable (an exact path from clicks[i] to
/// clicks[i + 1]), else sketch_polyline()'s edge path (a path still computing). #paths must be
/// #clicks − 1 (throws InvalidArgument otherwise). Repeated points are dropped; fewer than two
/// distinct points give an empty polyline.
SurfacePolyline snapped_polyline(const Mesh& mesh, const std::vector<SurfacePoint>& clicks,
                                 const std::vector<std::optional<GeodesicPath>>& paths);

/// Vertex ids of a shortest edge path from a to b (both included; {a} when a == b).
std::vector<int> edge_path(const Mesh& mesh, int a, int b);

}  // namespace gics::viewer
