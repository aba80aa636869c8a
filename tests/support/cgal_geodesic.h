// SPDX-License-Identifier: MIT
// CGAL's exact Surface_mesh_shortest_path (Xin & Wang's ICH) on a gics::Mesh: the reference the
// exact solver's tests compare against.
#pragma once

#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"

#include "cgal_mesh.h"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace gics::test {

/// CGAL's exact geodesic distances from a vertex or a surface point, #V values.
class CgalGeodesic {
 public:
  using Kernel = cgal::Kernel;
  using SurfaceMesh = cgal::SurfaceMesh;
  using ShortestPath = cgal::ShortestPath;

  explicit CgalGeodesic(const Mesh& mesh) : mesh_(mesh), surface_(cgal::to_surface_mesh(mesh)) {}

  Eigen::VectorXd from_vertex(int v) const {
    ShortestPath sp(surface_);
    sp.add_source_point(SurfaceMesh::Vertex_index(static_cast<unsigned>(v)));
    return distances(sp);
  }

  /// p's barycentrics are in Mesh::F() order; CGAL's follow the face's halfedge cycle.
  Eigen::VectorXd from_point(const SurfacePoint& p) const {
    ShortestPath sp(surface_);
    sp.add_source_point(SurfaceMesh::Face_index(static_cast<unsigned>(p.face)), cgal_bary(p));
    return distances(sp);
  }

  /// Distances from vertex v to surface points (not only vertices).
  std::vector<double> from_vertex_at(int v, const std::vector<SurfacePoint>& points) const {
    ShortestPath sp(surface_);
    sp.add_source_point(SurfaceMesh::Vertex_index(static_cast<unsigned>(v)));
    sp.build_sequence_tree();
    std::vector<double> d;
    for (const SurfacePoint& p : points)
      d.push_back(sp.shortest_distance_to_source_points(
                        SurfaceMesh::Face_index(static_cast<unsigned>(p.face)), cgal_bary(p))
                      .first);
    return d;
  }

  /// The 3D point CGAL places for p, to check the coordinate convention.
  Eigen::Vector3d point(const SurfacePoint& p) const {
    ShortestPath sp(surface_);
    const auto q = sp.point(SurfaceMesh::Face_index(static_cast<unsigned>(p.face)), cgal_bary(p));
    return {CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())};
  }

 private:
  Eigen::VectorXd distances(ShortestPath& sp) const {
    sp.build_sequence_tree();
    Eigen::VectorXd d(mesh_.n_vertices());
    for (int v = 0; v < mesh_.n_vertices(); ++v)
      d[v] =
          sp.shortest_distance_to_source_points(SurfaceMesh::Vertex_index(static_cast<unsigned>(v)))
              .first;
    return d;
  }

  /// p's barycentrics in CGAL's order: coordinate k belongs to the source of the k-th halfedge
  /// from halfedge(f).
  ShortestPath::Barycentric_coordinates cgal_bary(const SurfacePoint& p) const {
    const SurfaceMesh::Face_index f(static_cast<unsigned>(p.face));
    auto h = surface_.halfedge(f);
    ShortestPath::Barycentric_coordinates b{0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k, h = surface_.next(h)) {
      const int v = static_cast<int>(surface_.source(h).idx());
      for (int j = 0; j < 3; ++j)
        if (mesh_.F()(p.face, j) == v) b[static_cast<std::size_t>(k)] = p.bary[j];
    }
    return b;
  }

  const Mesh& mesh_;
  SurfaceMesh surface_;
};

}  // namespace gics::test
