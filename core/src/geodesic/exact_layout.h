// SPDX-License-Identifier: MIT
// What the exact solver precomputes per mesh (exact_solver.cpp) and what an ExactField keeps of
// one solve (exact_field.cpp): the planar layout of each face seen from each of its halfedges.
#pragma once

#include "gics/core/geodesic/exact_solver.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace gics::detail {

/// A halfedge and the planar layout of its face seen from it: from = (0, 0), to = (length, 0),
/// the face (if any) on the side y > 0 with its third corner, the apex, at (cx, cy).
struct Halfedge {
  int from = -1, to = -1, next = -1, prev = -1, opposite = -1;
  int apex = -1;  ///< -1 for a boundary halfedge (no face)
  double length = 0.0, cx = 0.0, cy = 0.0;
};

/// The per-mesh precomputation of ExactSolver.
struct ExactLayout {
  ExactOptions options;
  std::vector<Halfedge> halfedges;
  std::vector<int> out_offsets, out_halfedges;  ///< outgoing halfedges of each vertex (CSR)
  /// The halfedge of each face leaving its corner 0 (Mesh::F() order); its next leaves corner 1.
  std::vector<int> face_halfedge;
  std::vector<int> face_of;         ///< the face of each halfedge; -1 on the boundary
  std::vector<char> pseudo;         ///< saddle or boundary vertex with angle > π
  std::vector<char> boundary;       ///< vertex on the boundary
  std::vector<double> total_angle;  ///< sum of the corner angles at each vertex
  /// Angular position of each halfedge around its from-vertex, counter-clockwise: 0 at the
  /// first edge after the boundary gap for boundary vertices, at an arbitrary edge otherwise.
  std::vector<double> position;
  double bucket_width = 1.0;  ///< of the propagation's queue: a quarter of the mean edge length

  const Halfedge& he(int h) const { return halfedges[static_cast<std::size_t>(h)]; }
};

/// A window kept for evaluation inside the face of its halfedge, in that halfedge's frame: a
/// point window has its pseudo-source at (sx, sy), sy < 0, and distance sigma + |S − X|; a line
/// window has unit ray direction (sx, sy), sy > 0, and distance sigma + sx·x + sy·y. Rays cross
/// the edge within [b0, b1].
struct FieldWindow {
  double b0 = 0.0, b1 = 0.0, sx = 0.0, sy = 0.0, sigma = 0.0;
  bool line = false;
};

/// A piece of the source inside one face (a == b for a point), barycentrics in F() order.
struct FacePiece {
  int face = -1;
  Eigen::Vector3d a, b;
};

/// Everything ExactField::distance_at reads.
struct ExactFieldData {
  std::shared_ptr<const ExactLayout> layout;
  Eigen::VectorXd vertex_distance;  ///< #V, +infinity beyond max_radius
  std::vector<int> window_offsets;  ///< windows of halfedge h: [offsets[h], offsets[h + 1])
  std::vector<FieldWindow> windows;
  std::vector<FacePiece> pieces;  ///< sorted by face
};

/// The faces a piece lies in (its own, and the face across an edge that holds both its ends),
/// with the piece's barycentrics in each.
std::vector<FacePiece> faces_holding(const ExactLayout& layout, const FacePiece& piece);

/// The 2D position, in the frame of halfedge h of face f, of the point with barycentrics b
/// (F() order); h must be face_halfedge[f] advanced by `k` nexts.
inline Eigen::Vector2d in_frame(const Halfedge& h, int k, const Eigen::Vector3d& b) {
  const double by = b[(k + 1) % 3], bz = b[(k + 2) % 3];
  return {by * h.length + bz * h.cx, bz * h.cy};
}

}  // namespace gics::detail
