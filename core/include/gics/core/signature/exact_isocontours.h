// SPDX-License-Identifier: MIT
// Isocontours drawn on the exact level set of an exact geodesic field (issue 4: "isocontours
// drawn exactly"), as opposed to the piecewise-linear level set of the vertex values that the
// signature measures (METHOD.md, "Length l(r)").
#pragma once

#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/signature/isocontour.h"

namespace gics {

/// The level set {d = radius} of an exact field with its points on the exact level set. The
/// curves are those of isocontours(mesh, field.vertices().values, radius) — same faces, same
/// edges, same chaining and closedness — with
/// - each edge crossing moved to where the exact distance along that edge equals the radius
///   (a bracketed root: the corners' values straddle it), and
/// - each face's piece replaced by `subdivisions` segments whose inner points are where the exact
///   level set crosses the perpendicular to the chord through its evenly spaced points, inside
///   the face.
/// Inside a face the exact level set is a union of circular arcs (and straight pieces for a
/// polyline source), so the curve converges to it as `subdivisions` grows. Where the exact set
/// has another shape than the linear one inside a face, a perpendicular may not meet it and the
/// chord point is kept; `unplaced` counts them. That happens where the exact set crosses an edge
/// whose two ends lie on the same side of the level (a circle around a corner cutting the
/// opposite edge, near the source on coarse meshes; an edge nearly tangent to the level) and
/// where the level meets the cut locus (there the distance inside a face can exceed all three
/// corners'): 4 of 200 points at r = 0.187 on a 10 × 10 plane grid of spacing 0.2, 3 of 270 at
/// half the largest distance on elephant.off, none on most levels. `length` is the
/// length of the curves drawn. Throws InvalidArgument when subdivisions < 1.
struct ExactIsocontours {
  Isocontours contours;
  int unplaced = 0;
};
ExactIsocontours exact_isocontours(const Mesh& mesh, const ExactField& field, double radius,
                                   int subdivisions = 8);

}  // namespace gics
