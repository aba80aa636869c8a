// SPDX-License-Identifier: MIT
// Crest lines (Yoshizawa, Belyaev, Seidel 2005, "Fast and robust detection of crest lines on
// meshes"): ridges, where k_max > |k_min| is maximal along its own principal direction, and
// valleys, where k_min < −|k_max| is minimal along its direction; traced as polylines on the
// surface through the zero crossings of the extremality coefficients (curvature.h).
#pragma once

#include "gics/core/applications/curvature.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>

#include <string_view>
#include <vector>

namespace gics {

enum class CrestType { ridge, valley };

std::string_view to_string(CrestType type);
/// "ridge" or "valley"; throws InvalidArgument otherwise.
CrestType parse_crest_type(std::string_view name);

struct CrestLineOptions {
  bool ridges = true;   ///< trace ridges (convex crests)
  bool valleys = true;  ///< trace valleys (concave crests)
  /// Minimum strength of a kept line: the integral of |k| (k_max on ridges, k_min on valleys)
  /// along it. Dimensionless, so the same value suits a mesh at any scale.
  double threshold = 1.0;
  double min_length = 0.0;        ///< minimum length in mesh units; 0: min_length_edges · h
  double min_length_edges = 5.0;  ///< the default minimum length in mean edge lengths h
  CurvatureOptions curvature = {.smoothing = 1};  ///< for the crest_lines(mesh) overload
};

/// One crest line: consecutive points lie on a common face, as SurfacePolyline requires.
struct CrestLine {
  CrestType type = CrestType::ridge;
  std::vector<SurfacePoint> points;        ///< on mesh edges (or face centres at junctions)
  std::vector<Eigen::Vector3d> positions;  ///< the points in space, same count
  double strength = 0.0;                   ///< ∫ |k| ds
  double length = 0.0;                     ///< in mesh units
  bool closed = false;                     ///< the last point repeats the first

  SurfacePolyline polyline() const { return {points}; }
  /// The line as a geodesic source (for its signature).
  Source source() const { return Source::polyline(polyline()); }
};

/// Ridges first, then valleys; each group by decreasing strength.
struct CrestLines {
  std::vector<CrestLine> lines;
  int count(CrestType type) const;
};

/// Detection from given curvatures. Per edge (i, j), with d_j's sign aligned to d_i, a zero
/// crossing of e is kept when e decreases along the direction (a maximum of the crest's
/// curvature) and the crest dominates (k_max > |k_min| on ridges) at the interpolated point. A
/// face with two crossings gets the segment joining them; one with three joins each to its
/// centre. Segments are chained into lines, broken at junctions, then filtered by strength and
/// length. Throws InvalidArgument on a negative threshold or length.
CrestLines crest_lines(const Mesh& mesh, const Curvature& curvature,
                       const CrestLineOptions& options = {});

/// principal_curvatures(mesh, options.curvature), then the above.
CrestLines crest_lines(const Mesh& mesh, const CrestLineOptions& options = {});

}  // namespace gics
