// SPDX-License-Identifier: MIT
// Discrete Laplace–Beltrami operators from edge lengths alone (the intrinsic metric): the
// cotangent stiffness matrix and the lumped mass matrix (Pinkall–Polthier 1993; Meyer et al.
// 2003), as the heat method (Crane et al. 2013) and the spectral descriptors use them.
#pragma once

#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace gics {

/// Triangles known only by their corners and edge lengths: an intrinsic triangulation. Two
/// faces may share more than one edge and an edge may join a vertex to itself (as intrinsic
/// Delaunay flips produce); every operator below works face by face and allows that.
struct EdgeLengthMesh {
  int n_vertices = 0;        ///< vertices, including any that no face uses
  Eigen::MatrixX3i F;        ///< #F×3 corner vertex ids, counter-clockwise
  Eigen::MatrixX3d lengths;  ///< #F×3: lengths(f, k) is the length of the edge opposite corner k
};

/// The faces of `mesh` with their Euclidean edge lengths.
EdgeLengthMesh edge_length_mesh(const Mesh& mesh);

/// Area of a triangle with side lengths a, b, c by Kahan's cancellation-free Heron formula;
/// 0 when the lengths violate the triangle inequality.
double triangle_area(double a, double b, double c);

/// Cotangents of the three corners of a triangle whose side opposite corner k has length
/// l[k]. Precondition: triangle_area(l) > 0.
Eigen::Vector3d corner_cotangents(const Eigen::Vector3d& l);

/// #V×#V cotangent stiffness matrix in the positive semi-definite convention:
/// L_ij = −½(cot α_ij + cot β_ij) for each edge ij, L_ii = −Σ_j L_ij, so xᵀLx is the Dirichlet
/// energy of the piecewise-linear x and L·1 = 0. Throws MeshError naming the face when a face
/// violates the triangle inequality or has a non-finite length.
Eigen::SparseMatrix<double> cotan_laplacian(const EdgeLengthMesh& mesh);

/// #V lumped (barycentric) mass: a third of the area of every incident face; it sums to the
/// total area. Same throws as cotan_laplacian().
Eigen::VectorXd lumped_mass(const EdgeLengthMesh& mesh);

/// #E cotangent weights ½(cot α + cot β) of the edges of `mesh`, indexed like Mesh::E() (a
/// boundary edge has its single ½cot α). Negative on an interior edge iff it is not Delaunay.
Eigen::VectorXd edge_cotan_weights(const Mesh& mesh);

}  // namespace gics
