// SPDX-License-Identifier: MIT
// CGAL's exact Surface_mesh_shortest_path (Xin & Wang's ICH) on a gics::Mesh: the reference the
// exact solver's tests compare against.
#pragma once

#include "gics/core/mesh.h"
#include "gics/core/source.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace gics::test {

/// CGAL's exact geodesic distances from a vertex or a surface point, #V values.
class CgalGeodesic {
 public:
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;

  explicit CgalGeodesic(const Mesh& mesh) : mesh_(mesh) {
    for (int v = 0; v < mesh.n_vertices(); ++v)
      surface_.add_vertex(Kernel::Point_3(mesh.V()(v, 0), mesh.V()(v, 1), mesh.V()(v, 2)));
    for (int f = 0; f < mesh.n_faces(); ++f) {
      const auto vi = [&](int k) {
        return SurfaceMesh::Vertex_index(static_cast<unsigned>(mesh.F()(f, k)));
      };
      if (surface_.add_face(vi(0), vi(1), vi(2)) == SurfaceMesh::null_face())
        throw std::runtime_error("CGAL rejected face " + std::to_string(f));
    }
  }

  Eigen::VectorXd from_vertex(int v) const {
    ShortestPath sp(surface_);
    sp.add_source_point(SurfaceMesh::Vertex_index(static_cast<unsigned>(v)));
    return distances(sp);
  }

  /// p's barycentrics are in Mesh::F() order; CGAL's follow the face's halfedge cycle.
  Eigen::VectorXd from_point(const SurfacePoint& p) const {
    ShortestPath sp(surface_);
    const SurfaceMesh::Face_index f(static_cast<unsigned>(p.face));
    auto h = surface_.halfedge(f);
    ShortestPath::Barycentric_coordinates b{0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k, h = surface_.next(h)) {
      // CGAL's coordinate k belongs to the source of the k-th halfedge from halfedge(f).
      const int v = static_cast<int>(surface_.source(h).idx());
      for (int j = 0; j < 3; ++j)
        if (mesh_.F()(p.face, j) == v) b[static_cast<std::size_t>(k)] = p.bary[j];
    }
    sp.add_source_point(f, b);
    return distances(sp);
  }

  /// The 3D point CGAL places for p, to check the coordinate convention.
  Eigen::Vector3d point(const SurfacePoint& p) const {
    ShortestPath sp(surface_);
    const SurfaceMesh::Face_index f(static_cast<unsigned>(p.face));
    auto h = surface_.halfedge(f);
    ShortestPath::Barycentric_coordinates b{0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k, h = surface_.next(h)) {
      const int v = static_cast<int>(surface_.source(h).idx());
      for (int j = 0; j < 3; ++j)
        if (mesh_.F()(p.face, j) == v) b[static_cast<std::size_t>(k)] = p.bary[j];
    }
    const auto q = sp.point(f, b);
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

  const Mesh& mesh_;
  SurfaceMesh surface_;
};

}  // namespace gics::test
