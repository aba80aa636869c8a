// SPDX-License-Identifier: MIT
// Level sets of per-vertex scalar fields (geodesic isocontours), METHOD.md "Length l(r)".
// The field is linear inside each face; a vertex exactly on the level (d = r) counts as above
// it (d > r), and a face whose level set collapses onto one vertex contributes nothing, so no
// double or zero-length segment arises at a vertex. Faces with a non-finite value (unreached
// vertices) contribute nothing.
#pragma once

#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace gics {

/// One connected piece of a level set: closed loop, or open curve ending on the boundary
/// (or where the field stops being finite).
struct IsoCurve {
  std::vector<Eigen::Vector3d> points;  ///< in order; a closed loop does not repeat its first point
  /// From isocontours(): for each point, the mesh element it lies on: edge e (0 ≤ e < #E), or
  /// vertex v as #E + v (a corner exactly on the level). Empty for curves built otherwise.
  std::vector<int> on;
  bool closed = false;
  double length() const;
};

/// The level set of one radius.
struct Isocontours {
  double radius = 0.0;
  std::vector<IsoCurve> curves;
  double length = 0.0;  ///< total length, the sum over faces of the segment lengths
  int components() const { return static_cast<int>(curves.size()); }
};

/// The level set {field = radius} as chained polylines. `field` has #V values.
/// Throws InvalidArgument when field has the wrong size or the radius is not finite.
Isocontours isocontours(const Mesh& mesh, const Eigen::VectorXd& field, double radius);

/// Total length and (optionally) number of components of the level sets at many radii, in
/// one sweep over the faces: O(V + F + crossings). `radii` must be sorted ascending.
struct LevelSetMeasures {
  Eigen::VectorXd lengths;     ///< one per radius
  Eigen::VectorXi components;  ///< one per radius; empty unless requested
};
LevelSetMeasures level_set_measures(const Mesh& mesh, const Eigen::VectorXd& field,
                                    std::span<const double> radii, bool count_components);

}  // namespace gics
