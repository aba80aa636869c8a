// SPDX-License-Identifier: MIT
// gics::Mesh: a validated, consistently oriented OpenMesh triangle mesh with cached Eigen views
// and the per-element measures every algorithm needs. Immutable once built.
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace gics {

/// OpenMesh traits: double-precision points, nothing else stored in the mesh.
struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};

/// The halfedge structure gics works on.
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

/// Axis-aligned bounding box.
struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent() const { return max - min; }
  double diagonal() const { return extent().norm(); }
};

/// A triangle mesh with cached geometry. Build one through load_mesh() or make_mesh()
/// (mesh_io.h, mesh_build.h), which validate the input; the constructor trusts its argument.
class Mesh {
 public:
  /// Wraps an already valid OpenMesh mesh (manifold, oriented, no degenerate faces) and
  /// computes the caches. Throws MeshError when the mesh has no faces.
  explicit Mesh(TriMesh mesh);

  /// The OpenMesh halfedge structure (vertex i of V() is VertexHandle(i), likewise faces, edges).
  const TriMesh& halfedges() const { return mesh_; }

  int n_vertices() const { return static_cast<int>(V_.rows()); }
  int n_faces() const { return static_cast<int>(F_.rows()); }
  int n_edges() const { return static_cast<int>(E_.rows()); }

  /// #V×3 vertex positions.
  const Eigen::MatrixX3d& V() const { return V_; }
  /// The positions of V() packed vertex by vertex (x0 y0 z0 x1 ...), 3·#V values: for loops
  /// that gather the corners of faces.
  const Eigen::VectorXd& V_packed() const { return V_packed_; }
  /// #F×3 vertex indices of each face, all faces oriented consistently (per component, the
  /// orientation of the majority of the input faces).
  const Eigen::MatrixX3i& F() const { return F_; }
  /// #E×2 vertex indices of each edge, in OpenMesh's edge order.
  const Eigen::MatrixX2i& E() const { return E_; }
  /// #F×3 edge ids of each face: FE(f, k) joins corners k and (k+1) % 3 of F().row(f).
  const Eigen::MatrixX3i& FE() const { return FE_; }

  /// #F face areas.
  const Eigen::VectorXd& face_areas() const { return face_areas_; }
  /// #V lumped (barycentric) vertex areas: a third of the area of each incident face.
  const Eigen::VectorXd& vertex_areas() const { return vertex_areas_; }
  /// #E edge lengths, indexed like E().
  const Eigen::VectorXd& edge_lengths() const { return edge_lengths_; }

  double mean_edge_length() const { return mean_edge_length_; }
  double total_area() const { return total_area_; }
  /// 16 hex digits identifying the geometry and connectivity (FNV-1a over V and F), for
  /// caches keyed by mesh.
  std::string checksum() const;

  /// Bounding box of the referenced vertices (unreferenced ones, if kept, are ignored).
  const BoundingBox& bounding_box() const { return bbox_; }

 private:
  TriMesh mesh_;
  Eigen::MatrixX3d V_;
  Eigen::VectorXd V_packed_;
  Eigen::MatrixX3i F_;
  Eigen::MatrixX2i E_;
  Eigen::MatrixX3i FE_;
  Eigen::VectorXd face_areas_;
  Eigen::VectorXd vertex_areas_;
  Eigen::VectorXd edge_lengths_;
  double mean_edge_length_ = 0.0;
  double total_area_ = 0.0;
  BoundingBox bbox_;
};

}  // namespace gics
