// SPDX-License-Identifier: MIT
// Intrinsic Delaunay triangulation by edge flips on the intrinsic metric (Bobenko–Springborn
// 2007; Fisher et al. 2006; Sharp, Soliman, Crane 2019 "Navigating intrinsic triangulations").
// The vertices and the surface metric stay those of the mesh; only the edges change, and each
// face is known by its three edge lengths. Its cotangent Laplacian has non-negative weights,
// which the heat method needs on poor triangulations (METHOD.md, Geodesics).
#pragma once

#include "gics/core/geodesic/laplacian.h"
#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>

namespace gics {

struct IntrinsicDelaunayOptions {
  /// An interior edge is flipped while ½(cot α + cot β) < −tolerance (α, β the angles opposite
  /// it); the tolerance keeps co-circular quads from flipping back and forth.
  double tolerance = 1e-12;
};

/// The result of intrinsic_delaunay(). Face f of `triangles` keeps index f of the mesh's face
/// list only when no flip touched it; vertex ids are the mesh's.
struct IntrinsicTriangulation {
  EdgeLengthMesh triangles;      ///< #F faces with their intrinsic edge lengths
  Eigen::MatrixX2i edges;        ///< #E×2 endpoints of each intrinsic edge (may repeat a pair)
  Eigen::VectorXd edge_lengths;  ///< #E intrinsic lengths
  Eigen::VectorXd
      edge_weights;  ///< #E cotangent weights ½(cot α + cot β) (one term on the boundary)
  Eigen::Matrix<bool, Eigen::Dynamic, 1> boundary;  ///< #E: the edge lies on the mesh boundary
  long long flips = 0;                              ///< edge flips performed
};

/// Flips interior edges of `mesh`'s triangulation, using edge lengths only, until every interior
/// edge satisfies the Delaunay condition α + β ≤ π. Vertex, face and edge counts are preserved;
/// boundary edges never flip. Throws MeshError when a face of the mesh is degenerate and
/// InternalError if flipping fails to terminate (it provably terminates).
IntrinsicTriangulation intrinsic_delaunay(const Mesh& mesh,
                                          const IntrinsicDelaunayOptions& options = {});

}  // namespace gics
